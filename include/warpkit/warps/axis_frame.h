#pragma once
/// \file axis_frame.h
/// The local frame shared by the global warps: an axis, an origin and an optional range along
/// the axis. Points are warped in local coordinates q = p − origin; a = q[axis] and
/// â = clamp(a, lo, hi).

#include <algorithm>
#include <limits>

#include "warpkit/core/types.h"

namespace warpkit {

/// The range [lo, hi] along the warp axis in which the warp's parameter varies; unbounded by default.
struct AxisRange {
  double lo = -std::numeric_limits<double>::infinity();  ///< model units
  double hi = std::numeric_limits<double>::infinity();   ///< model units

  double clamp(double a) const { return std::min(std::max(a, lo), hi); }
  /// Inside or on the ends: where the warp's derivative along the axis is taken from inside.
  bool contains(double a) const { return a >= lo && a <= hi; }
};

/// Indices of the coordinates a global warp works on: `a` along the axis, (b, c) the other two
/// in cyclic order (axis z → (x, y), x → (y, z), y → (z, x)).
struct AxisIndices {
  int a, b, c;
  explicit AxisIndices(Axis axis)
      : a(static_cast<int>(axis)), b((static_cast<int>(axis) + 1) % 3), c((static_cast<int>(axis) + 2) % 3) {}
};

/// Preconditions shared by the global warps.
/// \throw std::invalid_argument if rate is not finite or range.lo > range.hi (or NaN).
void check_axis_options(const char* type, double rate, const AxisRange& range);

/// "x"/"y"/"z" for messages and docs.
inline const char* axis_name(Axis axis) {
  static const char* names[] = {"x", "y", "z"};
  return names[static_cast<int>(axis)];
}

}  // namespace warpkit
