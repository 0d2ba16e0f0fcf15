#include "warpkit/surfaces/bspline_surface.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <functional>
#include <random>

#include "error_of.h"
#include "support/nurbs_sphere.h"
#include "warpkit/core/errors.h"
#include "warpkit/surfaces/closest_point.h"

namespace warpkit {
namespace {

constexpr double kEvalTol = 1e-12;  // two evaluation algorithms, unit-size data

// Cox–de Boor basis N_{i,p}(u) (The NURBS Book eq. 2.5), the right end closed.
double basis(const std::vector<double>& U, int i, int p, double u) {
  if (p == 0) {
    const double last = U.back();
    if (u == last)
      return (U[static_cast<std::size_t>(i)] < u && U[static_cast<std::size_t>(i) + 1] == last)
                 ? 1.0
                 : 0.0;
    return (U[static_cast<std::size_t>(i)] <= u && u < U[static_cast<std::size_t>(i) + 1]) ? 1.0
                                                                                           : 0.0;
  }
  double r = 0;
  const double a = U[static_cast<std::size_t>(i + p)] - U[static_cast<std::size_t>(i)];
  const double b = U[static_cast<std::size_t>(i + p + 1)] - U[static_cast<std::size_t>(i + 1)];
  if (a > 0) r += (u - U[static_cast<std::size_t>(i)]) / a * basis(U, i, p - 1, u);
  if (b > 0) r += (U[static_cast<std::size_t>(i + p + 1)] - u) / b * basis(U, i + 1, p - 1, u);
  return r;
}

Vec3 by_basis(const Surface& s, double u, double v) {
  Vec3 num = Vec3::Zero();
  double den = 0;
  for (std::size_t i = 0; i < s.count_u(); ++i)
    for (std::size_t j = 0; j < s.count_v(); ++j) {
      const double w = s.weights().empty() ? 1.0 : s.weights()[i * s.count_v() + j];
      const double b = basis(s.knots_u(), static_cast<int>(i), s.degree_u(), u) *
                       basis(s.knots_v(), static_cast<int>(j), s.degree_v(), v) * w;
      num += b * s.points()[i * s.count_v() + j];
      den += b;
    }
  return num / den;
}

Surface random_surface(std::mt19937& rng, bool rational) {
  std::uniform_real_distribution<double> c(-0.2, 0.2), w(0.5, 2);
  const std::size_t nu = 5, nv = 4;
  std::vector<Vec3> pts;
  std::vector<double> weights;
  for (std::size_t i = 0; i < nu; ++i)
    for (std::size_t j = 0; j < nv; ++j) {
      pts.emplace_back(i * 0.5 + c(rng), j * 0.5 + c(rng), 3 * c(rng));
      weights.push_back(w(rng));
    }
  return Surface::bspline(3, 2, nu, nv, pts, {0, 0, 0, 0, 0.4, 1, 1, 1, 1}, {},
                          rational ? weights : std::vector<double>{});
}

TEST(BSplineSurfaceTest, patches_match_the_basis_function_sum) {
  std::mt19937 rng(1);
  for (bool rational : {false, true}) {
    const Surface s = random_surface(rng, rational);
    EXPECT_EQ(s.patches().size(), 4u);  // 2 spans in u × 2 in v
    for (int i = 0; i <= 10; ++i)
      for (int j = 0; j <= 10; ++j) {
        const double u = i / 10.0, v = j / 10.0;
        EXPECT_LT((s.point(u, v) - by_basis(s, u, v)).norm(), kEvalTol)
            << "rational " << rational << " at " << i << "," << j;
      }
  }
}

TEST(BSplineSurfaceTest, partials_and_normal_match_central_differences) {
  std::mt19937 rng(2);
  const double h = 1e-5;
  for (bool rational : {false, true}) {
    const Surface s = random_surface(rng, rational);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        const double u = (i + 0.37) / 6.0, v = (j + 0.41) / 6.0;
        Vec3 d[3][3];
        s.derivatives(u, v, d);
        const Vec3 fu = (s.point(u + h, v) - s.point(u - h, v)) / (2 * h);
        const Vec3 fv = (s.point(u, v + h) - s.point(u, v - h)) / (2 * h);
        const Vec3 fuu = (s.point(u + h, v) - 2 * s.point(u, v) + s.point(u - h, v)) / (h * h);
        const Vec3 fuv = (s.point(u + h, v + h) - s.point(u + h, v - h) - s.point(u - h, v + h) +
                          s.point(u - h, v - h)) /
                         (4 * h * h);
        EXPECT_LT((d[1][0] - fu).norm(), 1e-7 * (1 + fu.norm())) << i << "," << j;
        EXPECT_LT((d[0][1] - fv).norm(), 1e-7 * (1 + fv.norm())) << i << "," << j;
        EXPECT_LT((d[2][0] - fuu).norm(), 1e-3 * (1 + fuu.norm()))
            << i << "," << j;  // h² rounding ~1e-6
        EXPECT_LT((d[1][1] - fuv).norm(), 1e-3 * (1 + fuv.norm())) << i << "," << j;
        EXPECT_LT((s.normal(u, v) - fu.cross(fv).normalized()).norm(), 1e-7) << i << "," << j;
      }
  }
}

// Brute force: 60 × 60 samples per patch, then Newton-free local refinement by a 3 × 3
// pattern search shrinking to 1e-13: independent of the tree's subdivision and Newton.
double brute_force_distance(const Surface& s, const Vec3& p) {
  double best = INFINITY;
  for (const BezierPatch& q : s.patches()) {
    const int n = 60;
    double bs = 0, bt = 0, bd = INFINITY;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const double d =
            (patch_point(q, static_cast<double>(i) / n, static_cast<double>(j) / n) - p).norm();
        if (d < bd) {
          bd = d;
          bs = static_cast<double>(i) / n;
          bt = static_cast<double>(j) / n;
        }
      }
    for (double step = 1.0 / n; step > 1e-13; step *= 0.5) {
      bool improved = true;
      while (improved) {
        improved = false;
        for (int a = -1; a <= 1; ++a)
          for (int b = -1; b <= 1; ++b) {
            const double s2 = std::clamp(bs + a * step, 0.0, 1.0),
                         t2 = std::clamp(bt + b * step, 0.0, 1.0);
            const double d = (patch_point(q, s2, t2) - p).norm();
            if (d < bd - 1e-16) {
              bd = d;
              bs = s2;
              bt = t2;
              improved = true;
            }
          }
      }
    }
    best = std::min(best, bd);
  }
  return best;
}

TEST(SurfaceClosestPointTest, matches_brute_force) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> c(-0.5, 2.5);
  for (bool rational : {false, true}) {
    const Surface s = random_surface(rng, rational);
    const SurfaceTree tree(s);
    for (int q = 0; q < 40; ++q) {
      const Vec3 p(c(rng), c(rng) * 0.8, (c(rng) - 1) * 0.6);
      const auto r = tree.closest_point(p);
      ASSERT_TRUE(r);
      const double b = brute_force_distance(s, p);
      EXPECT_LE(r->distance, b + 1e-10) << "rational " << rational << " query " << q;
      EXPECT_NEAR(r->distance, b, 1e-9) << "rational " << rational << " query " << q;
      EXPECT_LT((s.point(r->u, r->v) - r->point).norm(), 1e-12) << "query " << q;
    }
  }
}

TEST(SurfaceClosestPointTest, ties_take_smallest_u_then_v) {
  // Quarter cylinder of radius 1 about the v axis (rational in u): from a point on the axis every
  // u is at distance 1, so u* = 0; v* is the orthogonal foot.
  const double w = std::sqrt(0.5);
  std::vector<Vec3> pts;
  std::vector<double> weights;
  const Vec3 arc[3] = {Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  const double aw[3] = {1, w, 1};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) {
      pts.push_back(arc[i] + Vec3(0, 0, j));
      weights.push_back(aw[i]);
    }
  const Surface s = Surface::bspline(2, 1, 3, 2, pts, {}, {}, weights);
  const auto r = SurfaceTree(s).closest_point(Vec3(0, 0, 0.3));
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->distance, 1.0, 1e-12);
  EXPECT_EQ(r->u, 0.0);
  EXPECT_NEAR(r->v, 0.3, 1e-12);
}

// Issue 9 §6: closest points converge as on curves. The scaled stationarity residual
// max(|(S − p)·Ŝ_u|, |(S − p)·Ŝ_v|) / (|S − p| + scale) of an interior minimum is ~1e-16 after
// Newton on the condition itself; 1e-14 leaves room for the rational quotient's rounding.
constexpr double kStationarityTolerance = 1e-14;
// Where the minimum is well conditioned (|p − S| well below the radii of curvature) the
// parameters come out to rounding: 1e-13 of a patch's width.
constexpr double kParameterTolerance = 1e-13;

double stationarity_residual(const Surface& s, const SurfacePoint& r, const Vec3& p) {
  Vec3 d[3][3];
  s.derivatives(r.u, r.v, d);
  const Vec3 v = r.point - p;
  return std::max(std::abs(v.dot(d[1][0].normalized())), std::abs(v.dot(d[0][1].normalized()))) /
         (v.norm() + s.scale());
}

TEST(SurfaceClosestPointTest, stationarity_residual_and_parameters_converge) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uv(0.1, 0.9), offset(-0.05, 0.05);
  for (bool rational : {false, true}) {
    std::mt19937 surface_rng(4);
    // Gentle: z of the control points within ±0.2, radii of curvature ≥ ~0.3 ≫ |offset|.
    std::uniform_real_distribution<double> c(-0.2, 0.2), w(0.5, 2);
    std::vector<Vec3> pts;
    std::vector<double> weights;
    for (std::size_t i = 0; i < 5; ++i)
      for (std::size_t j = 0; j < 4; ++j) {
        pts.emplace_back(i * 0.5, j * 0.5, c(surface_rng));
        weights.push_back(w(surface_rng));
      }
    const Surface s = Surface::bspline(3, 2, 5, 4, pts, {0, 0, 0, 0, 0.4, 1, 1, 1, 1}, {},
                                       rational ? weights : std::vector<double>{});
    const SurfaceTree tree(s);
    for (int q = 0; q < 200; ++q) {
      const double u0 = uv(rng), v0 = uv(rng);
      const Vec3 p = s.point(u0, v0) + offset(rng) * s.normal(u0, v0);
      const auto r = tree.closest_point(p);
      ASSERT_TRUE(r);
      EXPECT_LE(stationarity_residual(s, *r, p), kStationarityTolerance)
          << "rational " << rational << " query " << q;
      const BezierPatch& patch = s.patches()[r->patch];
      EXPECT_LE(std::abs(r->u - u0) / (patch.u1 - patch.u0), kParameterTolerance)
          << "rational " << rational << " query " << q;
      EXPECT_LE(std::abs(r->v - v0) / (patch.v1 - patch.v0), kParameterTolerance)
          << "rational " << rational << " query " << q;
    }
  }
}

TEST(SurfaceClosestPointTest, sphere_closest_points_are_the_radial_projection) {
  // Before the stationarity polish these were off by up to ~1e-9 (positions ~7e-10 of the box).
  const Vec3 c(0.3, -0.2, 0.1);
  const Surface s = test::nurbs_sphere(c, 1.0);
  const SurfaceTree tree(s);
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> rho(0.6, 1.5);
  for (int q = 0; q < 300; ++q) {
    const Vec3 dir = Vec3(g(rng), g(rng), g(rng)).normalized();
    if (std::abs(dir.z()) > 0.99) continue;  // the poles: S_v = 0, residual undefined
    const Vec3 p = c + rho(rng) * dir;
    const auto r = tree.closest_point(p);
    ASSERT_TRUE(r);
    EXPECT_LE((r->point - (c + dir)).norm(), kParameterTolerance * s.scale()) << "query " << q;
    EXPECT_LE(stationarity_residual(s, *r, p), kStationarityTolerance) << "query " << q;
  }
}

using test::error_of;

TEST(BSplineSurfaceTest, invalid_input_gives_clear_errors) {
  const std::vector<Vec3> four(4, Vec3::Zero());
  EXPECT_EQ(error_of([&] { Surface::bspline(3, 3, 2, 2, four); }),
            "<surface>: size: degree (3, 3) needs at least 4 x 4 points, got 2 x 2");
  EXPECT_EQ(error_of([&] { Surface::bspline(1, 1, 2, 3, four); }),
            "<surface>: points: expected 6 points (size 2 x 3), got 4");
  EXPECT_EQ(error_of([&] {
              Surface::bspline(1, 1, 2, 2, four, {0, 0, 1});
            }),
            "<surface>: knots_u: expected 4 values (points + degree + 1), got 3");
  EXPECT_EQ(error_of([&] {
              Surface::bspline(1, 1, 2, 2, four, {}, {0, 1, 0, 1});
            }),
            "<surface>: knots_v[2]: must be non-decreasing, got 0 after 1");
  EXPECT_EQ(error_of([&] {
              Surface::bspline(1, 1, 2, 2, four, {}, {}, {1, 1, 0, 1});
            }),
            "<surface>: weights[2]: must be finite and > 0, got 0");
  EXPECT_EQ(error_of([&] { Surface::bspline(16, 1, 17, 2, std::vector<Vec3>(34, Vec3::Zero())); }),
            "<surface>: degree: must be between 1 and 15, got 16");
  const Surface a = Surface::bspline(1, 1, 2, 2, four);
  EXPECT_EQ(error_of([&] { check_same_structure(a, Surface::bezier(2, 2, four)); }),
            "<surface>: deformed is a bezier_surface but reference is a bspline_surface");
  EXPECT_EQ(error_of([&] {
              check_same_structure(
                  a, Surface::bspline(1, 1, 2, 3, std::vector<Vec3>(6, Vec3::Zero())));
            }),
            "<surface>: deformed has size 2 x 3 but reference has size 2 x 2");
}

}  // namespace
}  // namespace warpkit
