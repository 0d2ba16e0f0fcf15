#pragma once
// The batch loops the global warps share: the vectorised ones of global_simd.h where the build
// has them, else the per-point formulas in a parallel loop (the scalar path, also the oracle
// of the tests).

#include <algorithm>

#include "global_simd.h"
#include "warpkit/core/types.h"
#include "warpkit/warps/axis_frame.h"

namespace warpkit::simd {

inline GlobalParams params(Kind kind, int a, int b, int c, const Vec3& origin, double rate, const AxisRange& range) {
  GlobalParams g;
  g.kind = kind;
  g.a = a;
  g.b = b;
  g.c = c;
  for (int e = 0; e < 3; ++e) g.origin[e] = origin[e];
  g.rate = rate;
  g.lo = range.lo;
  g.hi = range.hi;
  return g;
}

template <class Map>
void apply_batch(const Map& map, const GlobalParams& g, ConstPointsView in, PointsView out) {
  const Eigen::Index n = in.rows();
  if (vector_path()) return apply(g, in.data(), out.data(), static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static) if (n > 4096)
  for (Eigen::Index i = 0; i < n; ++i) out.row(i) = map.apply(in.row(i).transpose()).transpose();
}

template <class Map>
void apply_batch(const Map& map, const GlobalParams& g, ConstPointsViewF in, PointsViewF out) {
  const Eigen::Index n = in.rows();
  if (vector_path()) return apply(g, in.data(), out.data(), static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static) if (n > 4096)
  for (Eigen::Index i = 0; i < n; ++i)
    out.row(i) = map.apply(in.row(i).transpose().template cast<double>()).transpose().template cast<float>();
}

template <class Map>
void jacobian_batch(const Map& map, const GlobalParams& g, ConstPointsView in, Mat3* jacobians) {
  const Eigen::Index n = in.rows();
  if (vector_path()) return jacobian(g, in.data(), jacobians->data(), static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static) if (n > 4096)
  for (Eigen::Index i = 0; i < n; ++i) jacobians[i] = map.jacobian(in.row(i).transpose());
}

}  // namespace warpkit::simd
