#pragma once
/// \file timing.h
/// Wall-clock timing of a rig's bind and deform stages on given points, the library side of
/// `warpkit bench RIG IN` (no file I/O is timed). Timing lives here, outside the hot loops.

#include <cstddef>

#include "warpkit/core/rig.h"

namespace warpkit {

/// Medians over the repeats, milliseconds.
struct DeformTiming {
  double bind_ms = 0;    ///< bind(rig, points): every bound stage bound once, on its input
  double deform_ms = 0;  ///< deform(rig, binding, out) through a reused binding: nothing rebound
  double total_ms = 0;   ///< median of bind + deform per repeat
  std::size_t vertices = 0;
  int repeat = 0;
};

/// Binds the rig to `points` `repeat` times (each a fresh binding), and re-deforms the points
/// `repeat` times through one binding made before the first repeat, as a frame loop does
/// (core/rig.h); the two calls are timed separately. \throw Error if a deform rebinds a stage.
/// \pre repeat ≥ 1. \throw std::invalid_argument when repeat < 1.
DeformTiming time_deform(const Rig& rig, ConstPointsView points, int repeat,
                         const RunOptions& run = {});

/// Times rig.apply on float32 points (`warpkit bench --float32`): the float overload of
/// Warp::apply, from `points` into a buffer allocated once; deform_ms and total_ms are its
/// median, bind_ms is 0 (a bound stage binds inside apply, so its bind is in deform_ms).
/// \pre repeat ≥ 1. \throw std::invalid_argument when repeat < 1.
DeformTiming time_apply_float32(const Rig& rig, ConstPointsViewF points, int repeat);

}  // namespace warpkit
