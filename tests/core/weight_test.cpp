// Weighted stages (core/weight.h, issue 14 §2): D'(p) = p + w(p)(D(p) − p) and
// J' = I + w(J − I) + (D − p)∇wᵀ, checked against closed forms (w ≡ 0, w ≡ 1, a box mask's ramp
// on a shear), Richardson differences of the weighted rig, per-vertex weights against the
// formula on the unweighted stage, continuity at mask borders, the inverse, rebinding and errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "support/jacobian_checks.h"
#include "support/rig_checks.h"
#include "warpkit/core/errors.h"
#include "warpkit/core/rig.h"
#include "warpkit/io/rig.h"

namespace warpkit {
namespace {

using test::same_bits;
using test::view_of;

/// Rounding of one weighted stage against the formula evaluated separately: a few ulps of
/// coordinates of size ~1.
constexpr double kFormulaTolerance = 1e-14;
/// The inverse's Newton stops at 1e-12·(1 + |y|) (core/warp.h InverseOptions); the round trip
/// of points of size ~1 through a map with |J⁻¹| ≲ 3 then agrees to ~3e-12.
constexpr double kInverseTolerance = 1e-10;

Rig rig_of(const std::string& deformers) {
  return parse_rig("{\"deformers\": [" + deformers + "]}", "rig.json");
}

PointMatrix random_points(int n, double half_width, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-half_width, half_width);
  PointMatrix p(n, 3);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) p(i, a) = u(rng);
  return p;
}

struct Deformed {
  PointMatrix points;
  std::vector<Mat3> jacobians;
};

Deformed run(const Rig& rig, const PointMatrix& p, VertexWeights weights = {}) {
  RigBinding b = bind(rig, view_of(p), std::move(weights));
  Deformed d{PointMatrix(p.rows(), 3), std::vector<Mat3>(static_cast<std::size_t>(p.rows()))};
  deform(rig, b, PointsView(d.points.data(), p.rows(), 3), d.jacobians.data());
  return d;
}

const std::string kTwist = R"({"type": "twist", "axis": "z", "rate": 0.8)";
const std::string kWires =
    R"({"type": "wires", "wires": [{"reference": {"type": "bezier", "points": [[-1, 0, 0], [0, 0, 0], [1, 0, 0]]},
        "deformed": {"type": "bezier", "points": [[-1, 0, 0], [0, 0.6, 0.3], [1, 0, 0]]}, "radius": 0.9}])";

std::string with(const std::string& stage, const std::string& weight) {
  return stage + (weight.empty() ? "" : ", \"weight\": " + weight) + "}";
}

/// Whether the oracle's stencil around p crosses one of the mask's borders (w = 1 inside a box,
/// w = 0 beyond the falloff, the clamped ends of a gradient): the masks are C¹ only, and
/// differences across a jump of the second derivative are off by O(h).
bool crosses_a_border(const Mask& mask, const Vec3& p) {
  const PointMatrix probes = test::richardson_probes(p, test::kRichardsonStep);
  std::vector<double> w(18);
  mask.weights(ConstPointsView(probes.data(), 18, 3), w.data(), nullptr);
  const auto [lo, hi] = std::minmax_element(w.begin(), w.end());
  return (*lo == 0) != (*hi == 0) || (*lo == 1) != (*hi == 1);
}

double smooth(double x) { return x >= 1 ? 0.0 : (1 - x * x) * (1 - x * x); }  // (1 − x²)²

TEST(WeightTest, zero_weight_returns_every_point_exactly) {
  const PointMatrix p = random_points(300, 1.2, 1);
  for (const std::string& stage : {kTwist, kWires}) {
    const Deformed d = run(rig_of(with(stage, "0")), p);
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      ASSERT_TRUE(same_bits(d.points.row(i).data(), p.row(i).data(), 3)) << "point " << i;
      ASSERT_EQ(d.jacobians[static_cast<std::size_t>(i)], Mat3::Identity()) << "point " << i;
    }
  }
}

TEST(WeightTest, unit_weight_is_the_unweighted_stage_bit_for_bit) {
  const PointMatrix p = random_points(300, 1.2, 2);
  // The constant 1, and a mask that is exactly 1 on every point: an inverted sphere far away
  // (w = 1 − f(x) with f = 0, ∇w = 0).
  const std::string far_inverted = R"({"mask": "sphere", "center": [50, 0, 0], "radius": 1, "invert": true})";
  for (const std::string& stage : {kTwist, kWires}) {
    const Deformed plain = run(rig_of(with(stage, "")), p);
    for (const std::string& weight : {std::string("1"), far_inverted}) {
      const Deformed d = run(rig_of(with(stage, weight)), p);
      for (Eigen::Index i = 0; i < p.rows(); ++i) {
        const auto k = static_cast<std::size_t>(i);
        ASSERT_TRUE(same_bits(d.points.row(i).data(), plain.points.row(i).data(), 3))
            << weight << ": point " << i;
        ASSERT_TRUE(same_bits(d.jacobians[k].data(), plain.jacobians[k].data(), 9))
            << weight << ": point " << i;
      }
    }
  }
}

TEST(WeightTest, a_box_mask_ramps_a_shear_by_its_falloff) {
  // Shear X = x + k·z, masked by the box [−1, 0.5]×[−9, 9]² with margin 0.8: inside the box the
  // full shear, beyond x = 0.5 the displacement k·z scaled by f((x − 0.5)/0.8), zero past 1.3.
  const double k = 0.4;
  const Rig rig = rig_of(R"({"type": "shear", "axis": "z", "direction": "x", "rate": 0.4,
      "weight": {"mask": "box", "min": [-1, -9, -9], "max": [0.5, 9, 9], "margin": 0.8}})");
  PointMatrix p(81, 3);
  for (int i = 0; i < 81; ++i) p.row(i) << -0.5 + 2.0 * i / 80, 0.3, 0.1 + 0.01 * i;
  const Deformed d = run(rig, p);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const double x = p(i, 0), z = p(i, 2);
    const double w = x <= 0.5 ? 1.0 : smooth((x - 0.5) / 0.8);
    const Vec3 expected(x + w * k * z, p(i, 1), z);
    EXPECT_LE((d.points.row(i).transpose() - expected).norm(), kFormulaTolerance) << "point " << i;
    // J' = I + w(J − I) + (D − p)∇wᵀ with ∇w = f'((x − 0.5)/0.8)/0.8 · e_x beyond the box.
    const double u = (x - 0.5) / 0.8;
    const double dw = x <= 0.5 || u >= 1 ? 0.0 : -4 * u * (1 - u * u) / 0.8;
    Mat3 j = Mat3::Identity();
    j(0, 2) = w * k;
    j(0, 0) += k * z * dw;
    EXPECT_LE((d.jacobians[static_cast<std::size_t>(i)] - j).norm(), kFormulaTolerance)
        << "point " << i;
  }
}

TEST(WeightTest, jacobians_match_differences_for_every_mask) {
  const std::vector<std::string> masks = {
      R"({"mask": "sphere", "center": [0.2, 0.1, 0], "radius": 1.1})",
      R"({"mask": "box", "min": [-0.3, -0.2, -0.4], "max": [0.2, 0.3, 0.1], "margin": 0.7, "falloff": "wyvill"})",
      R"({"mask": "gradient", "axis": [0.6, 0, 0.8], "range": [-0.8, 0.9], "falloff": "smoothstep"})",
      R"({"mask": "curve", "curve": {"type": "bezier", "points": [[-1, -1, 0], [0, 1, 0.5], [1, -0.5, 0]]}, "radius": 1.2, "invert": true})",
  };
  const PointMatrix p = random_points(60, 0.9, 3);
  for (const std::string& mask : masks) {
    for (const std::string& stage : {kTwist, kWires}) {
      const Rig rig = rig_of(with(stage, mask));
      const auto* wires = dynamic_cast<const BoundDeformer*>(&rig.warp(0));
      int checked = 0;
      for (Eigen::Index i = 0; i < p.rows(); ++i) {
        const Vec3 q = p.row(i).transpose();
        if (wires && !test::stencil_break(*wires, q).empty()) continue;
        if (crosses_a_border(*rig.stage(0).weight->mask, q)) continue;
        ++checked;
        EXPECT_LE(test::jacobian_error(rig, q), test::kJacobianTolerance)
            << mask << " on " << stage << ": point " << i;
      }
      EXPECT_GE(checked, 40) << mask << " on " << stage;
    }
  }
}

TEST(WeightTest, per_vertex_weights_scale_the_displacement_and_the_jacobian) {
  const PointMatrix p = random_points(200, 1.0, 4);
  VertexWeights weights{std::vector<std::vector<double>>(2)};
  for (Eigen::Index i = 0; i < p.rows(); ++i) weights.stages[1].push_back((i % 9) / 8.0);
  // A twist first, then wires weighted per vertex: the weights belong to the points by index,
  // wherever the twist has moved them.
  const Rig rig = rig_of(with(kTwist, "") + ", " + with(kWires, R"({"vertex_property": "w"})"));
  const Deformed d = run(rig, p, weights);
  const Rig twist = rig_of(with(kTwist, "")), wires = rig_of(with(kWires, ""));
  const Deformed a = run(twist, p);
  const Deformed b = run(wires, a.points);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double w = weights.stages[1][k];
    const Vec3 q = a.points.row(i).transpose(), dq = b.points.row(i).transpose();
    const Vec3 expected = w == 1 ? dq : w == 0 ? q : Vec3(q + w * (dq - q));
    EXPECT_LE((d.points.row(i).transpose() - expected).norm(), kFormulaTolerance) << "point " << i;
    // J' = (I + w(J_wires − I))·J_twist: no gradient term for per-vertex weights.
    const Mat3 j = (Mat3::Identity() + w * (b.jacobians[k] - Mat3::Identity())) * a.jacobians[k];
    EXPECT_LE((d.jacobians[k] - j).norm(), kFormulaTolerance) << "point " << i;
  }
}

TEST(WeightTest, masks_are_continuous_at_their_borders) {
  // Just inside and just outside each border the deformed points agree to the step times the
  // Lipschitz constant of the masked map (here ≲ 10).
  const double eps = 1e-9;
  struct Case {
    std::string mask;
    Vec3 border, normal;  // a point of the border and the direction across it
  };
  const std::vector<Case> cases = {
      {R"({"mask": "sphere", "center": [0, 0, 0], "radius": 0.7})", {0.7, 0, 0}, Vec3::UnitX()},
      {R"({"mask": "box", "min": [-0.5, -0.5, -0.5], "max": [0.5, 0.5, 0.5], "margin": 0.4})",
       {0.5, 0.1, 0.2}, Vec3::UnitX()},
      {R"({"mask": "box", "min": [-0.5, -0.5, -0.5], "max": [0.5, 0.5, 0.5], "margin": 0.4})",
       {0.9, 0.1, 0.2}, Vec3::UnitX()},
      {R"({"mask": "gradient", "axis": "x", "range": [-0.5, 0.5]})", {-0.5, 0.3, 0.6}, Vec3::UnitX()},
      {R"({"mask": "gradient", "axis": "x", "range": [-0.5, 0.5]})", {0.5, 0.3, 0.6}, Vec3::UnitX()},
      {R"({"mask": "curve", "curve": {"type": "polyline", "points": [[0, 0, -1], [0, 0, 1]]}, "radius": 0.6})",
       {0.6, 0, 0.3}, Vec3::UnitX()},
  };
  for (const Case& c : cases) {
    const Rig rig = rig_of(with(kTwist, c.mask));
    const Vec3 in = rig.apply_point(c.border - eps * c.normal);
    const Vec3 out = rig.apply_point(c.border + eps * c.normal);
    EXPECT_LE((in - out).norm(), 10 * 2 * eps) << c.mask << " at " << c.border.transpose();
  }
}

TEST(WeightTest, the_inverse_of_a_masked_stage_undoes_it) {
  const Rig rig = rig_of(with(kTwist, R"({"mask": "sphere", "center": [0, 0, 0], "radius": 1.5})"));
  const PointMatrix p = random_points(100, 0.8, 5);
  PointMatrix q(p.rows(), 3), back(p.rows(), 3);
  rig.apply(view_of(p), PointsView(q.data(), q.rows(), 3));
  std::vector<std::uint8_t> ok(static_cast<std::size_t>(p.rows()));
  rig.inverse(view_of(q), PointsView(back.data(), back.rows(), 3), ok.data());
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    ASSERT_TRUE(ok[static_cast<std::size_t>(i)]) << "point " << i;
    EXPECT_LE((back.row(i) - p.row(i)).norm(), kInverseTolerance) << "point " << i;
  }
}

TEST(WeightTest, changing_a_mask_rebinds_nothing) {
  Rig rig = rig_of(with(kWires, R"({"mask": "sphere", "center": [0, 0, 0], "radius": 1.5})"));
  const PointMatrix p = random_points(100, 0.8, 6);
  RigBinding b = bind(rig, view_of(p));
  EXPECT_EQ(b.rebound, std::vector<std::size_t>{0});
  PointMatrix before(p.rows(), 3), after(p.rows(), 3);
  deform(rig, b, PointsView(before.data(), p.rows(), 3));
  set_parameter(rig, 0, "weight.radius", "0.6");
  set_parameter(rig, 0, "weight.falloff", "\"wyvill\"");
  deform(rig, b, PointsView(after.data(), p.rows(), 3));
  EXPECT_TRUE(b.rebound.empty());
  EXPECT_GT((after - before).norm(), 0.01);  // the edit took effect
  // The same rig bound afresh deforms identically: the kept binding was valid.
  const Deformed fresh = run(rig, p);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    ASSERT_TRUE(same_bits(after.row(i).data(), fresh.points.row(i).data(), 3)) << "point " << i;
  // Removing the weight rebinds nothing either.
  set_parameter(rig, 0, "weight", "1");
  deform(rig, b, PointsView(after.data(), p.rows(), 3));
  EXPECT_TRUE(b.rebound.empty());
  EXPECT_FALSE(rig.stage(0).weight);  // written as the default, so parsed as none
}

// deform() keeps a weighted stage's buffers in the binding (RigBinding::Scratch): a second and
// third call through the same binding, with Jacobians and without, after an edit of a mask,
// give the bits of a fresh binding's first call (nothing of the last call leaks into the next).
TEST(WeightTest, redeforming_through_one_binding_reuses_nothing_stale) {
  Rig rig = rig_of(with(kWires, R"({"mask": "sphere", "center": [0, 0, 0], "radius": 1.5})") + ", " +
                   with(kTwist, R"({"mask": "gradient", "axis": [0, 0, 1], "range": [-0.5, 0.5]})"));
  const PointMatrix p = random_points(300, 0.9, 9);
  RigBinding b = bind(rig, view_of(p));
  const auto expect_fresh = [&](const char* when) {
    Deformed kept{PointMatrix(p.rows(), 3), std::vector<Mat3>(static_cast<std::size_t>(p.rows()))};
    deform(rig, b, PointsView(kept.points.data(), p.rows(), 3), kept.jacobians.data());
    PointMatrix plain(p.rows(), 3);
    deform(rig, b, PointsView(plain.data(), p.rows(), 3));
    const Deformed fresh = run(rig, p);
    for (Eigen::Index i = 0; i < p.rows(); ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      ASSERT_TRUE(same_bits(kept.points.row(i).data(), fresh.points.row(i).data(), 3)) << when << i;
      ASSERT_TRUE(same_bits(plain.row(i).data(), fresh.points.row(i).data(), 3)) << when << i;
      ASSERT_TRUE(same_bits(kept.jacobians[k].data(), fresh.jacobians[k].data(), 9)) << when << i;
    }
  };
  expect_fresh("first calls, point ");
  expect_fresh("again, point ");
  set_parameter(rig, 1, "weight.range", "[-0.2, 0.9]");
  expect_fresh("after a mask edit, point ");
  EXPECT_TRUE(b.rebound.empty());
}

TEST(WeightTest, stage_weights_are_the_mask_on_the_stages_input) {
  // A twist, then a gradient along x weighting a shear: w is the mask at the twisted points.
  const Rig rig = rig_of(with(kTwist, "") + ", " +
                         with(R"({"type": "shear", "axis": "z", "direction": "x", "rate": 0.2)",
                              R"({"mask": "gradient", "axis": "x", "range": [-1, 1]})"));
  const PointMatrix p = random_points(50, 0.9, 7);
  RigBinding b = bind(rig, view_of(p));
  const std::vector<double> w = stage_weights(rig, b, 1);
  const Rig twist = rig_of(with(kTwist, ""));
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const Vec3 q = twist.apply_point(p.row(i).transpose());
    const double x = std::clamp((q.x() + 1) / 2, 0.0, 1.0);
    EXPECT_NEAR(w[static_cast<std::size_t>(i)], smooth(1 - x), kFormulaTolerance) << "point " << i;
  }
  EXPECT_EQ(stage_weights(rig, b, 0), std::vector<double>(50, 1.0));  // no weight: 1
}

TEST(WeightTest, deform_in_place_is_bind_then_deform_bit_for_bit) {
  // deform_in_place (the one-shot `warpkit deform`) runs the stages on the points themselves
  // when nothing binds, and binds as usual otherwise: the same bits as bind + deform either way,
  // Jacobians too; and the domain check without a binding finds what the one through it does.
  const PointMatrix p = random_points(300, 1.0, 12);
  const Eigen::Index n = p.rows();
  VertexWeights weights{std::vector<std::vector<double>>(3)};
  for (Eigen::Index i = 0; i < n; ++i) weights.stages[0].push_back(static_cast<double>(i % 7) / 6.0);
  const std::string bend = R"({"type": "bend", "axis": "x", "toward": "y", "rate": 2.5)";  // folds at y ≥ 0.4
  const std::string weighted = with(kTwist, R"({"vertex_property": "w"})");
  for (const auto& [text, binds] : {std::pair{weighted + ", " + with(bend, "") + ", " + with(kTwist, ""), false},
                                    std::pair{weighted + ", " + with(kWires, "") + ", " + with(bend, ""), true}}) {
    const Rig rig = rig_of(text);
    EXPECT_EQ(binds_nothing(rig), !binds) << text;
    const Deformed expected = run(rig, p, weights);
    PointMatrix q = p;
    std::vector<Mat3> j(static_cast<std::size_t>(n));
    deform_in_place(rig, PointsView(q.data(), n, 3), weights, j.data());
    EXPECT_TRUE(same_bits(q.data(), expected.points.data(), static_cast<std::size_t>(3 * n))) << text;
    EXPECT_TRUE(same_bits(j.data()->data(), expected.jacobians.data()->data(), static_cast<std::size_t>(9 * n)))
        << text;

    RigBinding b = bind(rig, view_of(p), weights);
    const std::vector<StageReport> through_binding = check_domain_stages(rig, b);
    const std::vector<StageReport> direct = check_domain_stages(rig, view_of(p), weights);
    ASSERT_FALSE(direct.empty()) << text;  // the bend folds some points
    ASSERT_EQ(direct.size(), through_binding.size()) << text;
    for (std::size_t k = 0; k < direct.size(); ++k) {
      EXPECT_EQ(direct[k].stage, through_binding[k].stage);
      EXPECT_EQ(direct[k].report.folded, through_binding[k].report.folded);
      EXPECT_EQ(direct[k].report.invalid, through_binding[k].report.invalid);
      EXPECT_EQ(direct[k].report.first, through_binding[k].report.first);
    }
  }
  // Weights are checked as bind checks them.
  const Rig rig = rig_of(weighted);
  PointMatrix q = p;
  EXPECT_THROW(deform_in_place(rig, PointsView(q.data(), n, 3), VertexWeights{{{0.5, 0.5}}}), Error);
  EXPECT_TRUE(same_bits(q.data(), p.data(), static_cast<std::size_t>(3 * n)));  // before any work
}

TEST(WeightTest, per_vertex_weights_need_one_weight_per_point) {
  const Rig rig = rig_of(with(kTwist, R"({"vertex_property": "w"})"));
  const PointMatrix p = random_points(5, 1, 8);
  const auto message = [&](const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string none =
      "deformers[0].weight: per-vertex weights {\"vertex_property\": \"w\"} exist only when "
      "deforming a mesh (a surface file, an implicit scene or bare points has none)";
  EXPECT_EQ(message([&] { bind(rig, view_of(p)); }), none);
  EXPECT_EQ(message([&] { rig.apply_point(Vec3::Zero()); }), none);
  EXPECT_EQ(message([&] { rig.inverse_point(Vec3::Zero()); }), none);
  EXPECT_EQ(message([&] { bind(rig, view_of(p), VertexWeights{{{0.5, 0.5}}}); }),
            "deformers[0].weight: 2 weights for 5 points");
  EXPECT_EQ(message([&] { bind(rig, view_of(p), VertexWeights{{{0, 0.5, 1.5, 1, 1}}}); }),
            "deformers[0].weight: the weight of point 2 must be in [0, 1], got 1.5");
  EXPECT_EQ(rig.first_per_vertex_stage(), std::optional<std::size_t>(0));
}

}  // namespace
}  // namespace warpkit
