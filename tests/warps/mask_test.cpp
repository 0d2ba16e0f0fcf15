// Procedural masks (warps/mask.h): each against its formula written out here, its gradient
// against Richardson-extrapolated central differences of the mask, invert, and the
// constructors' errors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "error_of.h"
#include "warpkit/warps/mask.h"

namespace warpkit {
namespace {

/// The masks against their formulas: the same arithmetic in another order, a few ulps.
constexpr double kFormulaTolerance = 1e-14;
/// Gradients against differences with step 1e-3 and two Richardson steps: truncation O(h⁶)
/// of derivatives of size ≲ 1e2 on unit-size masks, rounding ~1e-13/h.
constexpr double kGradientTolerance = 1e-8;

double smooth(double x) { return x >= 1 ? 0.0 : (1 - x * x) * (1 - x * x); }
double smoothstep(double x) { return x >= 1 ? 0.0 : 1 - 3 * x * x + 2 * x * x * x; }

double weight_at(const Mask& m, const Vec3& p) {
  double w = 0;
  m.weights(ConstPointsView(p.data(), 1, 3), &w, nullptr);
  return w;
}

Vec3 gradient_at(const Mask& m, const Vec3& p) {
  double w = 0;
  Vec3 g;
  m.weights(ConstPointsView(p.data(), 1, 3), &w, &g);
  return g;
}

Vec3 richardson_gradient(const Mask& m, const Vec3& p, double h = 1e-3) {
  Vec3 g;
  for (int a = 0; a < 3; ++a) {
    double d[3];
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = (h / (1 << k)) * Vec3::Unit(a);
      d[k] = (weight_at(m, p + e) - weight_at(m, p - e)) / (2 * h / (1 << k));
    }
    const double r1 = (4 * d[1] - d[0]) / 3, r1b = (4 * d[2] - d[1]) / 3;
    g[a] = (16 * r1b - r1) / 15;
  }
  return g;
}

std::vector<Vec3> random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
  return p;
}

TEST(MaskTest, sphere_is_the_falloff_of_the_scaled_distance) {
  const SphereMask m({Vec3(0.1, -0.2, 0.3), 1.3, {}});
  for (const Vec3& p : random_points(200, 1)) {
    const double x = (p - Vec3(0.1, -0.2, 0.3)).norm() / 1.3;
    EXPECT_NEAR(weight_at(m, p), smooth(x), kFormulaTolerance) << p.transpose();
  }
  EXPECT_EQ(weight_at(m, Vec3(0.1, -0.2, 0.3)), 1.0);
  EXPECT_EQ(gradient_at(m, Vec3(0.1, -0.2, 0.3)), Vec3::Zero());
}

TEST(MaskTest, box_is_one_inside_and_falls_off_with_the_distance_outside) {
  const BoxMask m({Vec3(-0.5, -0.2, 0), Vec3(0.4, 0.6, 0.3), 0.7, {Falloff::smoothstep, false}});
  for (const Vec3& p : random_points(200, 2)) {
    Vec3 v;
    for (int a = 0; a < 3; ++a)
      v[a] = std::max({Vec3(-0.5, -0.2, 0)[a] - p[a], 0.0, p[a] - Vec3(0.4, 0.6, 0.3)[a]});
    const double d = v.norm();
    EXPECT_NEAR(weight_at(m, p), d == 0 ? 1.0 : smoothstep(d / 0.7), kFormulaTolerance)
        << p.transpose();
  }
  EXPECT_EQ(weight_at(m, Vec3(0, 0, 0.1)), 1.0);
}

TEST(MaskTest, gradient_rises_from_zero_at_the_start_to_one_at_the_end) {
  const Vec3 axis = Vec3(1, 2, 2) / 3;
  const GradientMask m({axis, {-0.5, 0.7}, {}});
  for (const Vec3& p : random_points(200, 3)) {
    const double x = std::clamp((p.dot(axis) + 0.5) / 1.2, 0.0, 1.0);
    EXPECT_NEAR(weight_at(m, p), smooth(1 - x), kFormulaTolerance) << p.transpose();
  }
  EXPECT_EQ(weight_at(m, -0.5 * axis), 0.0);
  EXPECT_EQ(weight_at(m, 0.7 * axis), 1.0);
  EXPECT_EQ(weight_at(m, 2 * axis), 1.0);
  EXPECT_EQ(weight_at(m, -2 * axis), 0.0);
}

TEST(MaskTest, curve_is_the_falloff_of_the_distance_to_the_curve) {
  // A straight segment from (0, 0, −1) to (0, 0, 1): the distance is closed-form.
  const CurveMask m({Curve::polyline({Vec3(0, 0, -1), Vec3(0, 0, 1)}), 0.9, {}});
  for (const Vec3& p : random_points(200, 4)) {
    const Vec3 q(0, 0, std::clamp(p.z(), -1.0, 1.0));
    EXPECT_NEAR(weight_at(m, p), smooth((p - q).norm() / 0.9), 1e-12) << p.transpose();
  }
}

TEST(MaskTest, invert_gives_one_minus_the_weight) {
  const SphereMask plain({Vec3::Zero(), 1.0, {Falloff::wyvill, false}});
  const SphereMask inverted({Vec3::Zero(), 1.0, {Falloff::wyvill, true}});
  for (const Vec3& p : random_points(50, 5)) {
    EXPECT_EQ(weight_at(inverted, p), 1.0 - weight_at(plain, p));
    EXPECT_EQ(gradient_at(inverted, p), -gradient_at(plain, p));
  }
}

TEST(MaskTest, gradients_match_differences) {
  const Curve bezier = Curve::bezier({Vec3(-1, -1, 0), Vec3(0, 1, 0.5), Vec3(1, -0.5, 0)});
  const std::vector<std::shared_ptr<Mask>> masks = {
      std::make_shared<SphereMask>(SphereMask::Options{Vec3(0.2, 0, 0), 1.4, {}}),
      std::make_shared<BoxMask>(BoxMask::Options{Vec3(-0.3, -0.3, -0.3), Vec3(0.2, 0.4, 0.1), 0.9,
                                                 {Falloff::wyvill, false}}),
      std::make_shared<GradientMask>(GradientMask::Options{Vec3(0, 0.6, 0.8), {-1, 1}, {}}),
      std::make_shared<CurveMask>(CurveMask::Options{bezier, 1.1, {Falloff::smoothstep, true}}),
  };
  for (const auto& m : masks) {
    int checked = 0;
    for (const Vec3& p : random_points(100, 6)) {
      // Only stencils inside the falloff (0 < w < 1 at every probe): across a border the
      // second derivative jumps (the masks are C¹ only).
      bool inside = true;
      for (int a = 0; a < 3; ++a)
        for (double sign : {-1.0, 1.0}) {
          const double w = weight_at(*m, p + sign * 1e-3 * Vec3::Unit(a));
          inside &= w > 0 && w < 1;
        }
      if (!inside) continue;
      const Vec3 g = gradient_at(*m, p), d = richardson_gradient(*m, p);
      ++checked;
      EXPECT_LE((g - d).norm(), kGradientTolerance * std::max(1.0, g.norm()))
          << m->type() << " at " << p.transpose();
    }
    EXPECT_GE(checked, 20) << m->type();
  }
}

TEST(MaskTest, constructors_reject_bad_values) {
  using test::error_of;
  EXPECT_EQ(error_of([] { SphereMask({Vec3::Zero(), 0.0, {}}); }),
            "<mask>: radius: must be > 0, got 0");
  EXPECT_EQ(error_of([] { BoxMask({Vec3::Zero(), Vec3(1, -1, 1), 1.0, {}}); }),
            "<mask>: max: must be ≥ min in every coordinate, got -1 < 0 in y");
  EXPECT_EQ(error_of([] { BoxMask({Vec3::Zero(), Vec3::Ones(), -2.0, {}}); }),
            "<mask>: margin: must be > 0, got -2");
  EXPECT_EQ(error_of([] { GradientMask({Vec3(1, 1, 0), {0, 1}, {}}); }),
            "<mask>: axis: must be a unit vector, got length 1.4142135623730951");
  EXPECT_EQ(error_of([] { GradientMask({Vec3::UnitX(), {0.5, 0.5}, {}}); }),
            "<mask>: range: must be two different numbers, got 0.5 twice");
  EXPECT_EQ(error_of([] { CurveMask({Curve::polyline({Vec3::Zero(), Vec3::UnitX()}), -1.0, {}}); }),
            "<mask>: radius: must be > 0, got -1");
}

}  // namespace
}  // namespace warpkit
