#pragma once
// A one-line progress indicator on stderr ("warpkit: binding  42%  ETA 3s"), for the operations
// that take more than half a second. Silent with --quiet or when stderr is not a terminal, so
// scripts and logs never see it.

#include <chrono>
#include <string>

#include "commands.h"
#include "warpkit/core/progress.h"

namespace warpkit::cli {

class ProgressPrinter {
 public:
  /// Enabled unless global.quiet or stderr is not a terminal (isatty).
  explicit ProgressPrinter(const GlobalOptions& global);
  /// Clears the line if anything was shown.
  ~ProgressPrinter();
  ProgressPrinter(const ProgressPrinter&) = delete;
  ProgressPrinter& operator=(const ProgressPrinter&) = delete;

  bool enabled() const { return enabled_; }
  /// A Progress that updates this printer (empty when disabled, so the library skips the calls).
  Progress callback();
  /// Shows `stage` at once, without a percentage: for long steps that report no fractions.
  void stage(const std::string& text);
  /// Clears the line (the next output starts on a clean line).
  void clear();

 private:
  void update(double fraction, const char* stage);

  bool enabled_ = false;
  bool shown_ = false;
  int last_percent_ = -1;
  std::string last_stage_;
  std::chrono::steady_clock::time_point start_, stage_start_;
};

}  // namespace warpkit::cli
