#pragma once
/// \file timing.h
/// Wall-clock timing of a rig's bind and deform stages on given points, the library side of
/// `warpkit bench RIG IN` (no file I/O is timed). Timing lives here, outside the hot loops.

#include <cstddef>

#include "warpkit/core/rig.h"

namespace warpkit {

/// Medians over the repeats, milliseconds.
struct DeformTiming {
  double bind_ms = 0;    ///< Σ over the rig's bound deformers (BoundDeformer::bind)
  double deform_ms = 0;  ///< Σ of BoundDeformer::deform plus apply of every other stage
  double total_ms = 0;   ///< median of bind + deform per repeat
  std::size_t vertices = 0;
  int repeat = 0;
};

/// Runs the rig's stages in order on a copy of `points`, `repeat` times, timing each
/// bound deformer's bind and deform separately and every other warp's apply as deform.
/// \pre repeat ≥ 1. \throw std::invalid_argument when repeat < 1.
DeformTiming time_deform(const Rig& rig, ConstPointsView points, int repeat);

}  // namespace warpkit
