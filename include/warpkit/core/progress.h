#pragma once
/// \file progress.h
/// How long operations report progress. The library never prints: a function that may take more
/// than about a second (big meshes, polygonisation, refinement, rendering) takes an optional
/// Progress callback and calls it; the CLI turns the calls into a progress line on stderr
/// (off with --quiet or when stderr is not a terminal).

#include <functional>

namespace warpkit {

/// Called with the fraction done, in [0, 1] and non-decreasing within one operation, and a short
/// constant name of the current stage ("binding", "polygonising", "rendering"); the pointer is
/// valid only during the call. Called from the thread that started the operation, never from
/// inside a parallel loop. An empty Progress is never called. The callback must not throw.
using Progress = std::function<void(double fraction, const char* stage)>;

/// Calls `progress` if it is set.
inline void report(const Progress& progress, double fraction, const char* stage) {
  if (progress) progress(fraction, stage);
}

}  // namespace warpkit
