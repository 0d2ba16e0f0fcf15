#pragma once
/// \file falloff.h
/// The falloff ("modulating function") f of the local warps: F = f(|p − R_p| / r).
/// Each is C¹ and monotone on [0, 1] with f(0) = 1, f(1) = f'(0) = f'(1) = 0, and f = 0 for
/// x ≥ 1. \cite singh1998wires, \cite wyvill1997warping (the `wyvill` polynomial).

#include <string>

namespace warpkit {

enum class Falloff {
  smooth,      ///< (1 − x²)², the default
  smoothstep,  ///< 1 − 3x² + 2x³
  wyvill,      ///< 1 − (22/9)x² + (17/9)x⁴ − (4/9)x⁶
};

/// f(x) for x ≥ 0 (negative x is treated as |x|); 0 for x ≥ 1.
inline double falloff(Falloff kind, double x) {
  if (x < 0) x = -x;
  if (!(x < 1)) return 0.0;
  const double x2 = x * x;
  switch (kind) {
    case Falloff::smooth:
      return (1 - x2) * (1 - x2);
    case Falloff::smoothstep:
      return 1 - 3 * x2 + 2 * x2 * x;
    case Falloff::wyvill:
      return 1 + x2 * (-22.0 / 9.0 + x2 * (17.0 / 9.0 - x2 * (4.0 / 9.0)));
  }
  return 0.0;
}

/// df/dx for x ≥ 0; 0 for x ≥ 1.
inline double falloff_derivative(Falloff kind, double x) {
  const double sign = x < 0 ? -1.0 : 1.0;
  if (x < 0) x = -x;
  if (!(x < 1)) return 0.0;
  const double x2 = x * x;
  switch (kind) {
    case Falloff::smooth:
      return sign * (-4 * x * (1 - x2));
    case Falloff::smoothstep:
      return sign * (-6 * x + 6 * x2);
    case Falloff::wyvill:
      return sign * (x * (-44.0 / 9.0 + x2 * (68.0 / 9.0 - x2 * (24.0 / 9.0))));
  }
  return 0.0;
}

/// The rig name of a falloff ("smooth", "smoothstep", "wyvill").
inline const char* falloff_name(Falloff kind) {
  switch (kind) {
    case Falloff::smooth:
      return "smooth";
    case Falloff::smoothstep:
      return "smoothstep";
    case Falloff::wyvill:
      return "wyvill";
  }
  return "smooth";
}

}  // namespace warpkit
