#pragma once
// Independent checks shared by the warp tests: finite-difference Jacobians, the cofactor rule for
// normals, inverse round trips. Everything here uses only Warp::apply, never the warp's own Jacobian.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "warpkit/core/warp.h"

namespace warpkit::test {

/// Central differences cost O(h²) truncation + O(ε/h) rounding; h = 1e-5 gives ~1e-10 error for
/// warps with O(1) second derivatives, so 1e-7 relative leaves a wide safety margin.
constexpr double kFiniteDifferenceTolerance = 1e-7;
constexpr double kFiniteDifferenceStep = 1e-5;

/// Deterministic points in the box [lo, hi]³.
inline PointMatrix random_points(std::size_t n, double lo, double hi, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  PointMatrix p(static_cast<Eigen::Index>(n), 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    for (int a = 0; a < 3; ++a) p(i, a) = u(rng);
  return p;
}

inline ConstPointsView view(const PointMatrix& p) { return ConstPointsView(p.data(), p.rows(), 3); }

inline Mat3 finite_difference_jacobian(const Warp& warp, const Vec3& p, double h = kFiniteDifferenceStep) {
  Mat3 j;
  for (int a = 0; a < 3; ++a) {
    Vec3 e = Vec3::Zero();
    e[a] = h;
    j.col(a) = (warp.apply_point(p + e) - warp.apply_point(p - e)) / (2 * h);
  }
  return j;
}

/// Compares warp.jacobian with finite differences at every point.
inline void expect_jacobian_matches_differences(const Warp& warp, const PointMatrix& points) {
  std::vector<Mat3> j(static_cast<std::size_t>(points.rows()));
  warp.jacobian(view(points), j.data());
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Vec3 p = points.row(i).transpose();
    const Mat3 fd = finite_difference_jacobian(warp, p);
    const double scale = 1.0 + fd.norm();
    EXPECT_LE((j[static_cast<std::size_t>(i)] - fd).norm(), kFiniteDifferenceTolerance * scale)
        << "point " << i << " = " << p.transpose() << "\nanalytic\n" << j[static_cast<std::size_t>(i)] << "\nfd\n" << fd;
  }
}

/// A round trip through the closed-form inverse is exact up to rounding: 1e-12 relative.
constexpr double kRoundTripTolerance = 1e-12;

inline void expect_inverse_round_trip(const Warp& warp, const PointMatrix& points) {
  PointMatrix mapped(points.rows(), 3), back(points.rows(), 3);
  warp.apply(view(points), PointsView(mapped.data(), mapped.rows(), 3));
  std::vector<std::uint8_t> ok(static_cast<std::size_t>(points.rows()));
  warp.inverse(view(mapped), PointsView(back.data(), back.rows(), 3), ok.data());
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    ASSERT_TRUE(ok[static_cast<std::size_t>(i)]) << "no preimage for point " << i << " = " << points.row(i);
    const double scale = 1.0 + points.row(i).norm();
    EXPECT_LE((back.row(i) - points.row(i)).norm(), kRoundTripTolerance * scale) << "point " << i;
  }
}

/// The normal of a surface element spanned by tangents t1, t2 at p maps to (D(p+h t1) − D(p−h t1)) ×
/// (D(p+h t2) − D(p−h t2)) ∝ cof(J)·(t1 × t2); checks that direction against the warp's cofactor rule.
inline void expect_normals_match_differences(const Warp& warp, const PointMatrix& points) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Vec3 p = points.row(i).transpose();
    const Vec3 t1 = Vec3(g(rng), g(rng), g(rng)).normalized();
    const Vec3 t2 = t1.cross(Vec3(g(rng), g(rng), g(rng))).normalized();
    const double h = kFiniteDifferenceStep;
    const Vec3 m1 = warp.apply_point(p + h * t1) - warp.apply_point(p - h * t1);
    const Vec3 m2 = warp.apply_point(p + h * t2) - warp.apply_point(p - h * t2);
    const Vec3 expected = m1.cross(m2).normalized();
    const Mat3 j = warp.jacobian_point(p);
    const Vec3 n = (j.determinant() * j.inverse().transpose() * t1.cross(t2)).normalized();
    EXPECT_LE((n - expected).norm(), kFiniteDifferenceTolerance * 10) << "point " << i;
  }
}

}  // namespace warpkit::test
