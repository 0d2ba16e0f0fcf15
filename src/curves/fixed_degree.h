#pragma once
/// \file fixed_degree.h (internal)
/// The one dispatch of the curve loops written for a degree fixed at compile time (Bézier
/// derivatives and points in bspline.cpp, the closest-point solve in bernstein.h): degrees 1–3,
/// every curve of the demos and benchmarks, get loops of fixed length; the same operations in
/// the same order as the run-time degree's, so the same bits.

#include <type_traits>

namespace warpkit {

/// f(std::integral_constant<int, P>) with P = degree for degrees 1–3, P = 0 (the run-time degree)
/// otherwise.
template <class F>
decltype(auto) with_degree(int degree, const F& f) {
  switch (degree) {
    case 1:
      return f(std::integral_constant<int, 1>{});
    case 2:
      return f(std::integral_constant<int, 2>{});
    case 3:
      return f(std::integral_constant<int, 3>{});
    default:
      return f(std::integral_constant<int, 0>{});
  }
}

}  // namespace warpkit
