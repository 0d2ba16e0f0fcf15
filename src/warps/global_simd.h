#pragma once
// The vectorised batch loops of the global warps (twist, taper, bend, shear): private to the
// library, plain C++ types only (no SIMD library type crosses this header). global_simd.cpp
// compiles them once per instruction set with Highway's foreach_target and picks one at run
// time; without Highway and SLEEF (the WebAssembly build) `vector_path()` is false and the
// warps' own scalar loops run.

#include <cstddef>

namespace warpkit::simd {

enum class Kind { twist, taper, bend, shear };

/// One global warp's parameters, as its batch loop reads them.
struct GlobalParams {
  Kind kind = Kind::shear;
  int a = 2, b = 0, c = 1;  ///< twist, taper: axis a, others (b, c); bend: a = axis (Barr's y),
                            ///< b = toward (Barr's z), c = third; shear: a = axis, b = direction
  double origin[3] = {0, 0, 0};
  double rate = 0.0;
  double lo = 0.0, hi = 0.0;  ///< the axis range
};

/// Whether the vectorised loops are compiled in and the selected target is not "scalar".
bool vector_path();

/// out = D(in) for n points (x y z contiguous); in and out may be the same buffer.
void apply(const GlobalParams& params, const double* in, double* out, std::size_t n);
/// As apply, float32 points in and out, in float32 arithmetic with the twist's and bend's
/// angles in float64 (global_simd.cpp says where it keeps float64 arithmetic instead).
void apply(const GlobalParams& params, const float* in, float* out, std::size_t n);
/// jacobians: n column-major 3×3 matrices (Mat3's layout), 9 doubles each.
void jacobian(const GlobalParams& params, const double* in, double* jacobians, std::size_t n);

}  // namespace warpkit::simd
