#include "progress_printer.h"

#include <unistd.h>

#include <cstdio>

namespace warpkit::cli {

namespace {
/// Fractions are shown only once an operation has run this long: short ones stay silent.
constexpr std::chrono::milliseconds kShowAfter{500};
/// The ETA is shown from this fraction on (earlier estimates jump around).
constexpr double kEtaFrom = 0.05;
}  // namespace

ProgressPrinter::ProgressPrinter(const GlobalOptions& global)
    : enabled_(!global.quiet && isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

ProgressPrinter::~ProgressPrinter() { clear(); }

Progress ProgressPrinter::callback() {
  if (!enabled_) return {};
  start_ = stage_start_ = std::chrono::steady_clock::now();
  return [this](double fraction, const char* stage) { update(fraction, stage); };
}

void ProgressPrinter::stage(const std::string& text) {
  if (!enabled_) return;
  std::fprintf(stderr, "\r\033[Kwarpkit: %s...", text.c_str());
  std::fflush(stderr);
  shown_ = true;
  last_stage_ = text;
  last_percent_ = -1;
}

void ProgressPrinter::update(double fraction, const char* stage) {
  const auto now = std::chrono::steady_clock::now();
  if (last_stage_ != stage) stage_start_ = now;
  if (now - start_ < kShowAfter) {
    last_stage_ = stage;
    return;
  }
  const int percent = static_cast<int>(fraction * 100.0 + 0.5);
  if (percent == last_percent_ && last_stage_ == stage) return;
  last_percent_ = percent;
  last_stage_ = stage;
  // ETA of the whole operation from the fraction done since this stage began.
  const double elapsed = std::chrono::duration<double>(now - stage_start_).count();
  char eta[32] = "";
  if (fraction >= kEtaFrom && fraction < 1)
    std::snprintf(eta, sizeof eta, "  ETA %.0fs", elapsed * (1 - fraction) / fraction + 0.5);
  std::fprintf(stderr, "\r\033[Kwarpkit: %s %3d%%%s", stage, percent, eta);
  std::fflush(stderr);
  shown_ = true;
}

void ProgressPrinter::clear() {
  if (!shown_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  shown_ = false;
  last_percent_ = -1;
  last_stage_.clear();
}

}  // namespace warpkit::cli
