#pragma once
/// \file run_options.h
/// What a long operation (bind, deform, refine, polygonise, render) is told besides its inputs:
/// where to report progress and a flag that cancels it. Operations check the flag between
/// blocks of work (a few thousand points at a time) and stop with Cancelled; nothing they were
/// to write is written.

#include <atomic>

#include "warpkit/core/errors.h"
#include "warpkit/core/progress.h"

namespace warpkit {

struct RunOptions {
  Progress progress;                          ///< fraction done and stage name (progress.h)
  const std::atomic<bool>* cancel = nullptr;  ///< set *cancel = true (any thread) to stop

  bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
  /// \throw Cancelled when the flag is set.
  void check_cancel() const {
    if (cancelled()) throw Cancelled();
  }
  void report(double fraction, const char* stage) const {
    warpkit::report(progress, fraction, stage);
  }
};

}  // namespace warpkit
