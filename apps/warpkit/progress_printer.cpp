#include "progress_printer.h"

#include <unistd.h>

#include <cstdio>

namespace warpkit::cli {

namespace {
/// Fractions are shown only once an operation has run this long: short ones stay silent.
constexpr std::chrono::milliseconds kShowAfter{700};
}  // namespace

ProgressPrinter::ProgressPrinter(const GlobalOptions& global)
    : enabled_(!global.quiet && isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

ProgressPrinter::~ProgressPrinter() { clear(); }

Progress ProgressPrinter::callback() {
  if (!enabled_) return {};
  start_ = std::chrono::steady_clock::now();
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
  if (std::chrono::steady_clock::now() - start_ < kShowAfter) return;
  const int percent = static_cast<int>(fraction * 100.0 + 0.5);
  if (percent == last_percent_ && last_stage_ == stage) return;
  last_percent_ = percent;
  last_stage_ = stage;
  std::fprintf(stderr, "\r\033[Kwarpkit: %s %3d%%", stage, percent);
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
