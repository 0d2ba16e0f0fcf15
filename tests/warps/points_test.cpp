#include "warpkit/warps/points.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "error_of.h"
#include "support/jacobian_checks.h"
#include "warpkit/core/errors.h"

namespace warpkit {
namespace {

constexpr double kTol = 1e-12;  // closed forms on unit-size data

double smooth(double x) { return x < 1 ? (1 - x * x) * (1 - x * x) : 0.0; }

PointsOptions with_radius(std::vector<double> r) {
  PointsOptions o;
  o.radius = std::move(r);
  return o;
}

TEST(PointsTest, closest_mode_translates_by_F_times_the_move) {
  const PointDeformer d({Vec3(0, 0, 0), Vec3(2, 0, 0)}, {Vec3(0, 0, 0.5), Vec3(2, 0, 0)},
                        with_radius({1.0}));
  const Vec3 p(0.3, 0.2, 0);
  EXPECT_LT((d.apply_point(p) - (p + smooth(p.norm()) * Vec3(0, 0, 0.5))).norm(), kTol);
  EXPECT_EQ(d.apply_point(Vec3(5, 5, 5)), Vec3(5, 5, 5));
}

TEST(PointsTest, closest_mode_ignores_a_farther_point_with_a_larger_radius) {
  const PointDeformer d({Vec3(0, 0, 0), Vec3(1, 0, 0)}, {Vec3(0, 0, 1), Vec3(1, 0, 1)},
                        with_radius({0.1, 10.0}));
  EXPECT_EQ(d.apply_point(Vec3(0.3, 0, 0)), Vec3(0.3, 0, 0));
  PointsOptions blend = with_radius({0.1, 10.0});
  blend.mode = PointsMode::blend;
  const PointDeformer b({Vec3(0, 0, 0), Vec3(1, 0, 0)}, {Vec3(0, 0, 1), Vec3(1, 0, 1)}, blend);
  EXPECT_LT((b.apply_point(Vec3(0.3, 0, 0)) - Vec3(0.3, 0, smooth(0.07))).norm(), kTol);
}

TEST(PointsTest, closest_mode_ties_go_to_the_lowest_index) {
  std::vector<Vec3> r, w;
  for (int i = 0; i < 8; ++i) {  // 8 points on a circle, all equidistant from the centre
    const double a = 2 * M_PI * (7 - i) / 8.0;
    r.emplace_back(std::cos(a), std::sin(a), 0);
    w.push_back(r.back() + Vec3(0, 0, 0.1 * (i + 1)));
  }
  const PointDeformer d(r, w, with_radius({2.0}));
  const Vec3 q = d.apply_point(Vec3(0, 0, 0));
  EXPECT_NEAR(q.z(), smooth(0.5) * 0.1, kTol);  // index 0 moved by 0.1
}

TEST(PointsTest, closest_mode_matches_brute_force_nearest) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> c(-1, 1);
  std::vector<Vec3> r, w;
  for (int i = 0; i < 300; ++i) {
    r.emplace_back(c(rng), c(rng), c(rng));
    w.push_back(r.back() + 0.1 * Vec3(c(rng), c(rng), c(rng)));
  }
  const PointDeformer d(r, w, with_radius({0.4}));
  for (int q = 0; q < 200; ++q) {
    const Vec3 p(c(rng), c(rng), c(rng));
    std::size_t best = 0;
    for (std::size_t j = 1; j < r.size(); ++j)
      if ((p - r[j]).norm() < (p - r[best]).norm()) best = j;
    const Vec3 expected = p + smooth((p - r[best]).norm() / 0.4) * (w[best] - r[best]);
    EXPECT_LT((d.apply_point(p) - expected).norm(), kTol) << "query " << q;
  }
}

TEST(PointsTest, blend_mode_uses_the_biased_rule) {
  PointsOptions o = with_radius({1.0});
  o.mode = PointsMode::blend;
  o.localization = 2;
  const PointDeformer d({Vec3(0, 0, 0), Vec3(1, 0, 0)}, {Vec3(0, 0, 0.2), Vec3(1, 0.3, 0)}, o);
  const Vec3 p(0.4, 0, 0);
  const Vec3 d0 = smooth(0.4) * Vec3(0, 0, 0.2), d1 = smooth(0.6) * Vec3(0, 0.3, 0);
  const double w0 = d0.squaredNorm(), w1 = d1.squaredNorm();
  EXPECT_LT((d.apply_point(p) - (p + (w0 * d0 + w1 * d1) / (w0 + w1))).norm(), kTol);
}

TEST(PointsTest, per_point_scale_and_tangent_rotation) {
  PointsOptions o = with_radius({1.0});
  o.scale = {2.0};
  o.reference_tangents = {Vec3(2, 0, 0)};
  o.deformed_tangents = {Vec3(0, 3, 0)};
  const PointDeformer d({Vec3(0, 0, 0)}, {Vec3(0, 0, 0)}, o);
  const Vec3 p(0.3, 0, 0);
  const double f = smooth(0.3), phi = f * M_PI / 2;
  const Vec3 expected = (1 + f) * 0.3 * Vec3(std::cos(phi), std::sin(phi), 0);
  EXPECT_LT((d.apply_point(p) - expected).norm(), kTol);
}

TEST(PointsTest, set_deformed_keeps_the_binding) {
  PointDeformer d({Vec3(0, 0, 0)}, {Vec3(0, 0, 0)}, with_radius({1.0}));
  const Vec3 p(0.5, 0, 0);
  const PointsBinding b = d.bind(ConstPointsView(p.data(), 1, 3));
  d.set_deformed({Vec3(0, 1, 0)});
  Vec3 q;
  d.deform(b, PointsView(q.data(), 1, 3));
  EXPECT_LT((q - (p + smooth(0.5) * Vec3(0, 1, 0))).norm(), kTol);
}

using test::error_of;

TEST(PointsTest, invalid_input_gives_clear_errors) {
  const std::vector<Vec3> one = {Vec3(0, 0, 0)}, two = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  EXPECT_EQ(error_of([&] { PointDeformer({}, {}); }),
            "<points>: reference: a points deformer needs at least one point");
  EXPECT_EQ(error_of([&] { PointDeformer(two, one); }),
            "<points>: deformed: expected 2 points (as reference), got 1");
  EXPECT_EQ(error_of([&] {
              PointDeformer(two, two, with_radius({1, 2, 3}));
            }),
            "<points>: radius: expected one value or 2 (one per point), got 3");
  EXPECT_EQ(error_of([&] {
              PointDeformer(two, two, with_radius({1, 0}));
            }),
            "<points>: radius[1]: must be > 0, got 0");
  PointsOptions o;
  o.rotation = -0.1;
  EXPECT_EQ(error_of([&] { PointDeformer(one, one, o); }),
            "<points>: rotation: must be in [0, 1], got -0.1");
  o = {};
  o.reference_tangents = {Vec3(1, 0, 0)};
  EXPECT_EQ(error_of([&] { PointDeformer(one, one, o); }),
            "<points>: deformed_tangents: reference_tangents and deformed_tangents must be given "
            "together");
  o.deformed_tangents = {Vec3(0, 0, 0)};
  EXPECT_EQ(error_of([&] { PointDeformer(one, one, o); }),
            "<points>: deformed_tangents[0]: a tangent must be finite and non-zero");
}

TEST(PointsJacobianTest, matches_differences_in_both_modes_with_and_without_tangents) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> c(-1, 1);
  std::vector<Vec3> ref, def, tr, tw;
  for (int j = 0; j < 6; ++j) {
    ref.emplace_back(c(rng), c(rng), c(rng));
    def.push_back(ref.back() + 0.2 * Vec3(c(rng), c(rng), c(rng)));
    tr.emplace_back(c(rng), c(rng), c(rng));
    tw.emplace_back(c(rng), c(rng), c(rng));
  }
  std::vector<Vec3> pts;
  for (const Vec3& q : ref)
    for (int i = 0; i < 25; ++i) pts.push_back(q + 0.6 * Vec3(c(rng), c(rng), c(rng)));
  for (PointsMode mode : {PointsMode::closest, PointsMode::blend})
    for (bool tangents : {false, true})
      for (Falloff falloff : {Falloff::smooth, Falloff::smoothstep, Falloff::wyvill})
        for (double rotation : {0.0, 0.5, 1.0}) {
          PointsOptions o;
          o.radius = {0.5, 0.7, 0.6, 0.8, 0.55, 0.65};
          o.scale = {1.5};
          o.mode = mode;
          o.falloff = falloff;
          o.rotation = rotation;
          o.localization = 1.7;
          if (tangents) {
            o.reference_tangents = tr;
            o.deformed_tangents = tw;
          }
          const PointDeformer d(ref, def, o);
          const std::string label = std::string(mode == PointsMode::closest ? "closest" : "blend") +
                                    (tangents ? " tangents " : " ") + falloff_name(falloff) +
                                    " rotation " + std::to_string(rotation);
          EXPECT_GE(test::expect_jacobians_match(d, pts, label), static_cast<int>(pts.size()) / 2)
              << label;
        }
}

}  // namespace
}  // namespace warpkit
