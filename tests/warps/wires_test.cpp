#include "warpkit/warps/wires.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <random>

#include "error_of.h"
#include "support/jacobian_checks.h"
#include "warpkit/core/errors.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace warpkit {
namespace {

// Closed forms evaluated the same way up to rounding on unit-size data.
constexpr double kTol = 1e-12;

Vec3 apply1(const Warp& w, const Vec3& p) { return w.apply_point(p); }

Wire straight_wire(const Vec3& a, const Vec3& b, const Vec3& wa, const Vec3& wb, double radius) {
  Wire w{Curve::polyline({a, b}), Curve::polyline({wa, wb}), {}};
  w.options.radius = radius;
  return w;
}

TEST(WiresTest, far_points_do_not_move_bit_for_bit) {
  const WireDeformer d(
      {straight_wire(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0), 0.5)});
  const Vec3 p(0.5, 0.5 + 1e-9, 0.1);  // just beyond r (distance > 0.5)
  const Vec3 far(10, -3, 2);
  EXPECT_EQ(apply1(d, far), far);
  EXPECT_EQ(apply1(d, Vec3(0.5, 0.0, 0.6)), Vec3(0.5, 0.0, 0.6));
  const WiresBinding b = d.bind(ConstPointsView(far.data(), 1, 3));
  EXPECT_TRUE(b.influences.empty());
  (void)p;
}

TEST(WiresTest, points_on_the_reference_map_to_the_deformed_curve) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> c(-1, 1), w(0.5, 2);
  std::vector<Vec3> r, wd;
  std::vector<double> weights;
  for (int i = 0; i < 9; ++i) {
    r.emplace_back(i * 0.5, c(rng) * 0.3, c(rng) * 0.3);
    wd.push_back(r.back() + Vec3(c(rng), c(rng), c(rng)) * 0.2);
    weights.push_back(w(rng));
  }
  for (bool rational : {false, true}) {
    const Curve R = Curve::bspline(3, r, {}, rational ? weights : std::vector<double>{});
    const Curve W = R.with_points(wd);
    Wire wire{R, W, {}};
    wire.options.radius = 0.3;
    wire.options.scale = 1.7;
    const WireDeformer d({wire});
    for (int i = 0; i <= 40; ++i) {
      const double u = i / 40.0;
      const Vec3 out = apply1(d, R.point(u));
      EXPECT_LT((out - W.point(u)).norm(), 1e-9) << "rational " << rational << " sample " << i;
    }
  }
}

TEST(WiresTest, translating_the_wire_translates_the_region_by_F_t) {
  const Vec3 t(0.1, -0.2, 0.05);
  const double r = 0.8;
  const WireDeformer d(
      {straight_wire(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0) + t, Vec3(1, 0, 0) + t, r)});
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> c(-0.9, 0.9);
  for (int i = 0; i < 100; ++i) {
    const Vec3 p(c(rng), c(rng), c(rng));
    const double dist = std::hypot(p.y(), p.z());
    const double x = dist / r, f = x < 1 ? (1 - x * x) * (1 - x * x) : 0.0;
    EXPECT_LT((apply1(d, p) - (p + f * t)).norm(), kTol) << "point " << i;
  }
}

TEST(WiresTest, scale_acts_about_the_closest_point) {
  Wire w = straight_wire(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(1, 0, 0), 1.0);
  w.options.scale = 2.0;
  w.options.falloff = Falloff::smoothstep;
  const WireDeformer d({w});
  const Vec3 p(0.25, 0.3, -0.1);
  const Vec3 rp(0.25, 0, 0);
  const double x = (p - rp).norm(), f = 1 - 3 * x * x + 2 * x * x * x;
  EXPECT_LT((apply1(d, p) - (rp + (1 + f) * (p - rp))).norm(), kTol);
}

TEST(WiresTest, reference_tangent_is_rotated_onto_the_deformed_tangent) {
  // R along x, W along y (R turned 90° about z): offsets turn by F·90° about z.
  const double r = 1.0;
  for (double rho : {1.0, 0.5, 0.0}) {
    Wire w = straight_wire(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 1, 0), r);
    w.options.rotation = rho;
    const WireDeformer d({w});
    const Vec3 p(0.3, 0.1, 0.2), rp(0.3, 0, 0), wp(0, 0.3, 0);
    const double x = (p - rp).norm(), f = (1 - x * x) * (1 - x * x);
    const double phi = rho * f * M_PI / 2;
    const Vec3 v = p - rp;
    const Vec3 turned(v.x() * std::cos(phi) - v.y() * std::sin(phi),
                      v.x() * std::sin(phi) + v.y() * std::cos(phi), v.z());
    EXPECT_LT((apply1(d, p) - (rp + f * (wp - rp) + turned)).norm(), kTol) << "rho " << rho;
  }
}

TEST(WiresTest, anti_parallel_tangents_turn_by_pi_about_the_documented_axis) {
  // t̂_R = x: smallest |component| is y (tie with z, y first), axis = unit(x × y) = z.
  const WireDeformer d(
      {straight_wire(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0), 1.0)});
  const Vec3 p(0.2, 0.3, 0.1), rp(0.2, 0, 0), wp(-0.2, 0, 0);
  const double x = (p - rp).norm(), f = (1 - x * x) * (1 - x * x);
  const double phi = M_PI * f;
  const Vec3 v = p - rp;
  const Vec3 turned(v.x() * std::cos(phi) - v.y() * std::sin(phi),
                    v.x() * std::sin(phi) + v.y() * std::cos(phi), v.z());
  EXPECT_LT((apply1(d, p) - (rp + f * (wp - rp) + turned)).norm(), kTol);
}

// Max jump between neighbours along a path, relative to the step: bounded for a continuous map.
double max_jump_ratio(const Warp& w, const std::function<Vec3(double)>& path, int samples) {
  PointMatrix pts(samples + 1, 3);
  for (int i = 0; i <= samples; ++i)
    pts.row(i) = path(static_cast<double>(i) / samples).transpose();
  PointMatrix out(samples + 1, 3);
  w.apply(ConstPointsView(pts.data(), pts.rows(), 3), PointsView(out.data(), out.rows(), 3));
  double worst = 0;
  for (int i = 0; i < samples; ++i) {
    const double step = (pts.row(i + 1) - pts.row(i)).norm();
    worst = std::max(worst, (out.row(i + 1) - out.row(i)).norm() / step);
  }
  return worst;
}

TEST(WiresTest, rotation_is_continuous_across_a_corner_wedge) {
  // L-shaped R; W bends the corner further. A circle around the corner crosses both wedge edges.
  Wire w{Curve::polyline({Vec3(-1, 0, 0), Vec3(0, 0, 0), Vec3(0, 1, 0)}),
         Curve::polyline({Vec3(-1, 0, 0), Vec3(0, 0, 0), Vec3(-0.5, 0.8, 0.3)}),
         {}};
  w.options.radius = 1.0;
  const WireDeformer d({w});
  const double ratio = max_jump_ratio(
      d,
      [](double s) {
        // From the first leg's side (angle −π/2 − 0.5) through the wedge x ≥ 0 ≥ y to the second
        // leg's side (angle 0.5); the inner quadrant holds the medial axis, where Wires jumps.
        const double a = -M_PI / 2 - 0.5 + (M_PI / 2 + 1.0) * s;
        return Vec3(0.4 * std::cos(a), 0.4 * std::sin(a), 0.1);
      },
      4000);
  // A C⁰ map with derivatives of order 1 on this unit-size rig: jumps stay a few steps long.
  EXPECT_LT(ratio, 10.0);
  // Inside the wedge the offset direction is interpolated: at the bisector t = ½.
  const WiresBinding b = d.bind(ConstPointsView(Vec3(0.3, -0.3, 0).data(), 1, 3));
  ASSERT_EQ(b.influences.size(), 1u);
  EXPECT_NEAR(b.influences[0].corner, 0.5, kTol);
}

TEST(WiresTest, biased_blend_small_m_averages_and_large_m_picks_the_largest) {
  // Two parallel wires; a point between them feels both, translated by different amounts.
  auto make = [](double m) {
    WiresOptions o;
    o.localization = m;
    return WireDeformer(
        {straight_wire(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0.1, 0), Vec3(1, 0.1, 0), 1.0),
         straight_wire(Vec3(-1, 0.5, 0), Vec3(1, 0.5, 0), Vec3(-1, 0.5, 0.3), Vec3(1, 0.5, 0.3),
                       1.0)},
        o);
  };
  const Vec3 p(0, 0.2, 0);
  const double f1 = std::pow(1 - 0.04, 2), f2 = std::pow(1 - 0.09, 2);
  const Vec3 d1(0, 0.1 * f1, 0), d2(0, 0, 0.3 * f2);
  EXPECT_LT((apply1(make(1e-6), p) - (p + 0.5 * (d1 + d2))).norm(), 1e-6);
  EXPECT_LT((apply1(make(200), p) - (p + d2)).norm(), 1e-6);
  const double w1 = d1.norm(), w2 = d2.norm();
  EXPECT_LT((apply1(make(1), p) - (p + (w1 * d1 + w2 * d2) / (w1 + w2))).norm(), kTol);
}

TEST(WiresTest, unmoved_wire_does_not_dilute_a_moved_one) {
  const Wire moved =
      straight_wire(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0.2), Vec3(1, 0, 0.2), 1.0);
  const Wire still =
      straight_wire(Vec3(-1, 0.4, 0), Vec3(1, 0.4, 0), Vec3(-1, 0.4, 0), Vec3(1, 0.4, 0), 1.0);
  const Vec3 p(0.1, 0.2, 0.05);
  EXPECT_LT((apply1(WireDeformer({moved, still}), p) - apply1(WireDeformer({moved}), p)).norm(),
            kTol);
}

TEST(WiresTest, sum_and_max_blends) {
  WiresOptions sum, max;
  sum.blend = Blend::sum;
  max.blend = Blend::max;
  const std::vector<Wire> wires = {
      straight_wire(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0.2), Vec3(1, 0, 0.2), 1.0),
      straight_wire(Vec3(-1, 0.4, 0), Vec3(1, 0.4, 0), Vec3(-1, 0.4, 0.1), Vec3(1, 0.4, 0.1), 1.0)};
  const Vec3 p(0, 0.2, 0);
  const double f = std::pow(1 - 0.04, 2);
  EXPECT_LT((apply1(WireDeformer(wires, sum), p) - (p + Vec3(0, 0, 0.3 * f))).norm(), kTol);
  EXPECT_LT((apply1(WireDeformer(wires, max), p) - (p + Vec3(0, 0, 0.2 * f))).norm(), kTol);
}

TEST(WiresTest, blend_is_continuous_across_influence_boundaries) {
  WiresOptions o;
  o.localization = 3;
  const WireDeformer d(
      {straight_wire(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0.2), Vec3(1, 0, 0.2), 0.6),
       straight_wire(Vec3(-1, 0.5, 0), Vec3(1, 0.5, 0), Vec3(-1, 0.7, 0), Vec3(1, 0.7, 0), 0.4)},
      o);
  // A path along y crossing both wires' influence boundaries (y = −0.6, 0.1, 0.6, 0.9).
  const double ratio = max_jump_ratio(
      d, [](double s) { return Vec3(0.2, -0.8 + 1.9 * s, 0.05); }, 4000);
  EXPECT_LT(ratio, 10.0);
}

TEST(WiresTest, holder_stops_the_influence_on_its_side_only) {
  Wire w = straight_wire(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0.3), Vec3(1, 0, 0.3), 2.0);
  w.options.holder = Curve::polyline({Vec3(-1, 0.5, 0), Vec3(1, 0.5, 0)});
  const WireDeformer d({w});
  EXPECT_EQ(apply1(d, Vec3(0, 0.5, 0)), Vec3(0, 0.5, 0));      // on the holder
  EXPECT_EQ(apply1(d, Vec3(0, 0.7, 0.1)), Vec3(0, 0.7, 0.1));  // beyond it
  // Half way to the holder: x = 0.25/0.5 = ½ instead of 0.25/2.
  const double f = std::pow(1 - 0.25, 2);
  EXPECT_LT((apply1(d, Vec3(0, 0.25, 0)) - Vec3(0, 0.25, 0.3 * f)).norm(), kTol);
  // The other side only sees the radius.
  const double g = std::pow(1 - 0.125 * 0.125, 2);
  EXPECT_LT((apply1(d, Vec3(0, -0.25, 0)) - Vec3(0, -0.25, 0.3 * g)).norm(), kTol);
}

TEST(WiresTest, bind_once_deform_many_matches_a_fresh_deformer) {
  std::vector<Vec3> r;
  for (int i = 0; i < 6; ++i) r.emplace_back(i * 0.4, std::sin(i * 0.7) * 0.2, 0);
  const Curve R = Curve::bspline(3, r);
  std::vector<Vec3> w1 = r, w2 = r;
  for (auto& q : w1) q += Vec3(0, 0.1, 0.05);
  for (std::size_t i = 0; i < w2.size(); ++i) w2[i] += Vec3(0.05 * i, 0, -0.1);
  Wire wire{R, R.with_points(w1), {}};
  wire.options.radius = 0.5;
  WireDeformer d({wire});
  PointMatrix pts(200, 3);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> c(-0.3, 2.3);
  for (int i = 0; i < 200; ++i) pts.row(i) = Vec3(c(rng), c(rng) * 0.2, c(rng) * 0.2).transpose();
  const ConstPointsView view(pts.data(), pts.rows(), 3);
  const WiresBinding b = d.bind(view);
  d.set_deformed(0, R.with_points(w2));
  PointMatrix out(200, 3), fresh(200, 3);
  d.deform(b, PointsView(out.data(), 200, 3));
  Wire wire2 = wire;
  wire2.deformed = R.with_points(w2);
  WireDeformer(std::vector<Wire>{wire2}).apply(view, PointsView(fresh.data(), 200, 3));
  for (int i = 0; i < 200; ++i) EXPECT_EQ(out.row(i), fresh.row(i)) << "point " << i;
  EXPECT_THROW(d.set_deformed(0, Curve::bspline(3, {r[0], r[1], r[2], r[3]})), InputError);
  PointMatrix wrong(3, 3);
  EXPECT_THROW(d.deform(b, PointsView(wrong.data(), 3, 3)), Error);
}

// bind_points shows the wires bind each run of 32 consecutive points' box, and a wire beyond
// its reach from the whole box is skipped for all of them (CurveTree::beyond). Bound alone, a
// point is its own box, so the skip is the per-point search's own first test: the bindings must
// agree field for field.
TEST(WiresTest, binding_a_group_of_points_is_binding_each_alone) {
  std::vector<Wire> wires;
  for (int k = 0; k < 3; ++k) {
    std::vector<Vec3> r;
    for (int i = 0; i < 7; ++i) r.emplace_back(i * 0.3, 0.8 * k + 0.1 * std::sin(i + k), 0.2 * k);
    const Curve R = Curve::bspline(3, r);
    std::vector<Vec3> w = r;
    for (auto& q : w) q += Vec3(0, 0.1, 0.05 * k);
    Wire wire{R, R.with_points(w), {}};
    wire.options.radius = 0.25;
    wires.push_back(std::move(wire));
  }
  const WireDeformer d(wires);
  // A random walk: runs of 32 points stay together, some wholly beyond a wire, some across
  // its reach.
  const int n = 6000;
  PointMatrix pts(n, 3);
  std::mt19937 rng(17);
  std::normal_distribution<double> step(0, 0.03);
  Vec3 p(0.9, 0.8, 0.2);
  for (int i = 0; i < n; ++i) {
    p += Vec3(step(rng), step(rng), step(rng));
    p = p.cwiseMax(Vec3(-0.5, -0.5, -0.5)).cwiseMin(Vec3(2.3, 2.1, 0.9));
    pts.row(i) = p.transpose();
  }
  const WiresBinding all = d.bind(ConstPointsView(pts.data(), n, 3));
  // The skip is taken: runs of 32 whose box lies beyond wire 0's reach from the box of its
  // B-spline control points (which holds its Bézier control points, so its tree's root box),
  // while another wire binds some of their points.
  Vec3 lo0 = wires[0].reference.points()[0], hi0 = lo0;
  for (const Vec3& q : wires[0].reference.points()) {
    lo0 = lo0.cwiseMin(q);
    hi0 = hi0.cwiseMax(q);
  }
  int skipped_groups = 0;
  for (int g = 0; g + 32 <= n; g += 32) {
    Vec3 lo = pts.row(g).transpose(), hi = lo;
    for (int i = g + 1; i < g + 32; ++i) {
      lo = lo.cwiseMin(pts.row(i).transpose());
      hi = hi.cwiseMax(pts.row(i).transpose());
    }
    const double gap = (lo0 - hi).cwiseMax(lo - hi0).cwiseMax(0.0).norm();
    skipped_groups += gap > 1.01 * wires[0].options.radius && all.offsets[g + 32] > all.offsets[g];
  }
  EXPECT_GT(skipped_groups, 30);  // 61 of the 187
  for (int i = 0; i < n; ++i) {
    const WiresBinding one = d.bind(ConstPointsView(pts.data() + 3 * i, 1, 3));
    ASSERT_EQ(one.influences.size(), all.offsets[i + 1] - all.offsets[i]) << "point " << i;
    for (std::size_t k = 0; k < one.influences.size(); ++k) {
      const Influence& a = one.influences[k];
      const Influence& b = all.influences[all.offsets[i] + k];
      EXPECT_EQ(a.source, b.source);
      EXPECT_EQ(a.span, b.span);
      EXPECT_EQ(a.held, b.held);
      EXPECT_EQ(a.u, b.u);
      EXPECT_EQ(a.falloff, b.falloff);
      EXPECT_EQ(a.corner, b.corner);
      EXPECT_EQ(a.closest, b.closest);
      EXPECT_EQ(a.direction, b.direction);
      EXPECT_EQ(a.falloff_gradient, b.falloff_gradient);
      EXPECT_EQ(a.arc, b.arc);
    }
  }
}

TEST(WiresTest, jacobian_is_identity_far_away_and_matches_differences_nearby) {
  const WireDeformer d(
      {straight_wire(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0.2), Vec3(1, 0.1, 0.2), 0.5)});
  EXPECT_EQ(d.jacobian_point(Vec3(5, 5, 5)), Mat3::Identity());  // unbound: exactly I
  const Vec3 p(0.1, 0.2, 0.1);
  const Mat3 j = d.jacobian_point(p);
  const double h = 1e-4;
  for (int a = 0; a < 3; ++a) {
    const Vec3 e = Vec3::Unit(a) * h;
    const Vec3 col = (apply1(d, p + e) - apply1(d, p - e)) / (2 * h);
    EXPECT_LT((j.col(a) - col).norm(), 1e-6) << "column " << a;
  }
  EXPECT_GT(j.determinant(), 0);
  // A batch mixing bound and unbound points: each gets its own Jacobian.
  PointMatrix batch(3, 3);
  batch.row(0) = Vec3(5, 5, 5).transpose();
  batch.row(1) = p.transpose();
  batch.row(2) = Vec3(-3, 0, 0).transpose();
  Mat3 js[3];
  d.jacobian(ConstPointsView(batch.data(), 3, 3), js);
  EXPECT_EQ(js[0], Mat3::Identity());
  EXPECT_LT((js[1] - j).norm(), 1e-12);
  EXPECT_EQ(js[2], Mat3::Identity());
}

TEST(WiresTest, results_scale_with_the_input) {
  // The same rig at 1e6 and 1e-6: outputs scale exactly as the inputs (up to rounding).
  std::vector<Vec3> r = {Vec3(0, 0, 0), Vec3(1, 0.2, 0), Vec3(2, -0.1, 0.3), Vec3(3, 0, 0)};
  std::vector<Vec3> w = {Vec3(0, 0, 0), Vec3(1, 0.5, 0), Vec3(2, 0.2, 0.6), Vec3(3, 0.1, 0)};
  const Vec3 p(1.3, 0.4, 0.1);
  auto run = [&](double k) {
    std::vector<Vec3> rk = r, wk = w;
    for (Vec3& q : rk) q *= k;
    for (Vec3& q : wk) q *= k;
    Wire wire{Curve::bspline(3, rk), Curve::bspline(3, wk), {}};
    wire.options.radius = 0.8 * k;
    wire.options.scale = 1.3;
    return WireDeformer({wire}).apply_point(p * k) / k;
  };
  const Vec3 base = run(1);
  EXPECT_GT((base - p).norm(), 0.05);
  for (double k : {1e6, 1e-6}) EXPECT_LT((run(k) - base).norm(), 1e-9) << "scale " << k;
}

TEST(WiresTest, closed_polyline_seam_is_a_corner) {
  const std::vector<Vec3> sq = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  std::vector<Vec3> moved = sq;
  moved[0] = Vec3(-0.2, -0.2, 0);
  Wire wire{Curve::polyline(sq, true), Curve::polyline(moved, true), {}};
  wire.options.radius = 0.5;
  const WireDeformer d({wire});
  // Outside the seam vertex (0, 0): the corner of the last and first segments.
  const Vec3 p(-0.1, -0.1, 0);
  const WiresBinding b = d.bind(ConstPointsView(p.data(), 1, 3));
  ASSERT_EQ(b.influences.size(), 1u);
  EXPECT_EQ(b.influences[0].span, 0u);
  EXPECT_NEAR(b.influences[0].corner, 0.5, kTol);
  EXPECT_LT((b.influences[0].direction - Vec3(1, -1, 0).normalized()).norm(), kTol);
  // Continuity around the seam.
  const double ratio = max_jump_ratio(
      d,
      [](double s) {
        const double a = M_PI / 2 + 1.5 * M_PI * s;  // from the last segment's side to the first's
        return Vec3(0.2 * std::cos(a), 0.2 * std::sin(a), 0.05);
      },
      3000);
  EXPECT_LT(ratio, 10.0);
}

using test::error_of;

TEST(WiresTest, invalid_options_give_clear_errors) {
  const Wire ok = straight_wire(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), 1.0);
  EXPECT_EQ(error_of([] { WireDeformer({}); }),
            "<wires>: wires: a wires deformer needs at least one wire");
  Wire bad = ok;
  bad.options.radius = -1;
  EXPECT_EQ(error_of([&] {
              WireDeformer({ok, bad});
            }),
            "<wires>: wires[1].radius: must be > 0, got -1");
  bad = ok;
  bad.options.rotation = 1.5;
  EXPECT_EQ(error_of([&] { WireDeformer({bad}); }),
            "<wires>: wires[0].rotation: must be in [0, 1], got 1.5");
  bad = ok;
  bad.deformed = Curve::polyline({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)});
  EXPECT_EQ(error_of([&] { WireDeformer({bad}); }),
            "<wires>: wires[0].deformed: deformed has 3 points but reference has 2");
  bad = ok;
  bad.reference = Curve::polyline({Vec3(0, 0, 0), Vec3(0, 0, 0)});
  EXPECT_EQ(error_of([&] { WireDeformer({bad}); }),
            "<wires>: wires[0].reference: points[1] repeats points[0]: a zero-length segment has "
            "no direction");
  WiresOptions o;
  o.localization = 0;
  EXPECT_EQ(error_of([&] { WireDeformer({ok}, o); }), "<wires>: localization: must be > 0, got 0");
}

TEST(WiresTest, coincident_control_points_use_the_limit_tangent) {
  // R'(0) = 0 (P0 = P1): the tangent there is the limit direction, so no NaN and p on R → W_p.
  const Curve R = Curve::bezier({Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0)});
  const Curve W = R.with_points({Vec3(0, 0, 0.2), Vec3(0, 0, 0.2), Vec3(1, 1, 0.5), Vec3(2, 0, 0)});
  Wire w{R, W, {}};
  w.options.radius = 0.5;
  const WireDeformer d({w});
  for (int i = 0; i <= 20; ++i) {
    const Vec3 p = R.point(i / 20.0);
    EXPECT_LT((d.apply_point(p) - W.point(i / 20.0)).norm(), 1e-9) << "sample " << i;
    const Vec3 q = d.apply_point(p + Vec3(-0.1, 0.05, 0.1));
    EXPECT_TRUE(q.allFinite()) << "sample " << i;
  }
}

TEST(WiresTest, collapsed_deformed_wire_gives_no_rotation_and_no_nan) {
  // W collapsed to a point: t_W vanishes everywhere, documented as no rotation.
  const WireDeformer d(
      {straight_wire(Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(0, 0, 1), 1.0)});
  const Vec3 q = apply1(d, Vec3(0.5, 0.2, 0));
  EXPECT_TRUE(q.allFinite());
  const double f = std::pow(1 - 0.04, 2);
  EXPECT_LT(
      (q - (Vec3(0.5, 0, 0) + f * (Vec3(0, 0, 1) - Vec3(0.5, 0, 0)) + Vec3(0, 0.2, 0))).norm(),
      kTol);
}

// ---- Exact Jacobians (issue 9 §6), against Richardson-extrapolated differences ----

enum class Kind {
  polyline,
  closed_polyline,
  bezier,
  bspline,
  rational,
  closed_bspline,
  c0_bspline
};
constexpr Kind kKinds[] = {Kind::polyline, Kind::closed_polyline, Kind::bezier,    Kind::bspline,
                           Kind::rational, Kind::closed_bspline,  Kind::c0_bspline};
const char* kind_name(Kind k) {
  const char* names[] = {"polyline", "closed_polyline", "bezier",    "bspline",
                         "rational", "closed_bspline",  "c0_bspline"};
  return names[static_cast<int>(k)];
}

Curve reference_of(Kind k) {
  const std::vector<Vec3> path = {Vec3(0, 0, 0),     Vec3(0.4, 0.35, 0.1), Vec3(0.9, 0, 0.2),
                                  Vec3(1.3, 0.3, 0), Vec3(1.8, -0.1, 0.1), Vec3(2.2, 0.2, 0),
                                  Vec3(2.6, 0, -0.1)};
  std::vector<Vec3> ring;
  for (int i = 0; i < 6; ++i) {
    const double a = 2 * M_PI * i / 6;
    ring.emplace_back(std::cos(a), std::sin(a), 0.15 * std::sin(2 * a));
  }
  switch (k) {
    case Kind::polyline:
      return Curve::polyline({path.begin(), path.begin() + 5});
    case Kind::closed_polyline:
      return Curve::polyline({ring[0], ring[2], ring[3], ring[5]}, true);
    case Kind::bezier:
      return Curve::bezier({path.begin(), path.begin() + 5});
    case Kind::bspline:
      return Curve::bspline(3, path);
    case Kind::rational:
      return Curve::bspline(3, path, {}, {1, 0.7, 1.6, 0.9, 1.3, 0.8, 1});
    case Kind::closed_bspline:
      return Curve::bspline(3, ring, {}, {}, true);
    case Kind::c0_bspline:  // a double knot of a quadratic: a C⁰ corner at u = 0.5
      return Curve::bspline(2, {path.begin(), path.begin() + 5}, {0, 0, 0, 0.5, 0.5, 1, 1, 1});
  }
  return Curve::bspline(3, path);
}

Curve deformed_of(const Curve& r, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> c(-0.15, 0.15);
  std::vector<Vec3> w = r.points();
  for (Vec3& q : w) q += Vec3(c(rng), c(rng), c(rng));
  return r.with_points(w);
}

/// Points near R: at random parameters, offset by random directions at distances up to 0.9r,
/// plus near the radius (0.95r .. 0.99r) and near each control point (corners, ends).
std::vector<Vec3> points_near(const Curve& r, double radius, unsigned seed, int count = 40) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(r.begin(), r.end()), unit(0, 1);
  std::normal_distribution<double> g;
  auto direction = [&] { return Vec3(g(rng), g(rng), g(rng)).normalized(); };
  std::vector<Vec3> out;
  for (int i = 0; i < count; ++i)
    out.push_back(r.point(u(rng)) + 0.9 * radius * unit(rng) * direction());
  for (int i = 0; i < count / 2; ++i)
    out.push_back(r.point(u(rng)) + radius * (0.95 + 0.04 * unit(rng)) * direction());
  for (const Vec3& q : r.points())
    for (int i = 0; i < 3; ++i) out.push_back(q + radius * (0.05 + 0.6 * unit(rng)) * direction());
  return out;
}

TEST(WiresJacobianTest, matches_differences_for_every_curve_kind_falloff_and_rotation) {
  double worst = 0;
  for (Kind kind : kKinds) {
    const Curve R = reference_of(kind);
    for (Falloff falloff : {Falloff::smooth, Falloff::smoothstep, Falloff::wyvill})
      for (double rotation : {0.0, 0.5, 1.0}) {
        Wire w{R, deformed_of(R, 3), {}};
        w.options.radius = 0.4;
        w.options.scale = rotation == 0.5 ? 0.6 : 1.7;
        w.options.rotation = rotation;
        w.options.falloff = falloff;
        const WireDeformer d({w});
        const std::vector<Vec3> pts = points_near(R, 0.4, 17);
        const std::string label = std::string(kind_name(kind)) + " " + falloff_name(falloff) +
                                  " rotation " + std::to_string(rotation);
        const int checked = test::expect_jacobians_match(d, pts, label, &worst);
        // Most stencils are clean; the rest cross a boundary of the map's smooth pieces.
        EXPECT_GE(checked, static_cast<int>(pts.size()) / 2) << label;
      }
  }
  std::cout << "[ worst relative Jacobian error " << worst << " ]\n";
}

TEST(WiresJacobianTest, corners_are_held_and_follow_the_corner_rule) {
  // Points in the wedge of the polyline's corners: R_p stays, t(p) turns the tangents.
  const Curve R = reference_of(Kind::polyline);
  Wire w{R, deformed_of(R, 5), {}};
  w.options.radius = 0.5;
  w.options.scale = 1.3;
  const WireDeformer d({w});
  std::mt19937 rng(4);
  std::normal_distribution<double> g;
  std::vector<Vec3> pts;
  for (std::size_t k = 1; k + 1 < R.points().size(); ++k)
    for (int i = 0; i < 30; ++i) pts.push_back(R.points()[k] + 0.2 * Vec3(g(rng), g(rng), g(rng)));
  int corners = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Binding bi = d.bind(ConstPointsView(pts[i].data(), 1, 3));
    if (bi.influences.size() == 1 && bi.influences[0].corner >= 0) {
      ++corners;
      EXPECT_EQ(bi.influences[0].held, Influence::held_u) << "point " << i;
    }
  }
  EXPECT_GE(corners, 15);
  EXPECT_GE(test::expect_jacobians_match(d, pts, "corners"), static_cast<int>(pts.size()) / 2);
}

TEST(WiresJacobianTest, blends_match_differences) {
  const Curve R1 = reference_of(Kind::bspline);
  std::vector<Vec3> shifted = R1.points();
  for (Vec3& q : shifted) q += Vec3(0.05, 0.25, 0.1);
  const Curve R2 = R1.with_points(shifted);
  for (Blend blend : {Blend::biased, Blend::sum, Blend::max})
    for (double m : {0.7, 2.5}) {
      if (blend != Blend::biased && m != 0.7) continue;
      Wire a{R1, deformed_of(R1, 8), {}}, b{R2, deformed_of(R2, 9), {}};
      a.options.radius = 0.4;
      b.options.radius = 0.35;
      b.options.scale = 1.4;
      b.options.rotation = 0.5;
      WiresOptions o;
      o.blend = blend;
      o.localization = m;
      const WireDeformer d({a, b}, o);
      std::vector<Vec3> pts = points_near(R1, 0.4, 21);
      // Keep the points where both wires act (the blend is what is tested); for max, off its
      // kinks |Δ₁| = |Δ₂| (which is the largest) and |Δ₁ + Δ₂| = max |Δ_i| (shorten or not).
      const WireDeformer alone_a({a}), alone_b({b});
      std::vector<Vec3> both;
      for (const Vec3& p : pts) {
        if (d.bind(ConstPointsView(p.data(), 1, 3)).influences.size() != 2) continue;
        const double la = (alone_a.apply_point(p) - p).norm(),
                     lb = (alone_b.apply_point(p) - p).norm();
        const double ls = (alone_a.apply_point(p) + alone_b.apply_point(p) - 2 * p).norm();
        const double l = std::max(la, lb);
        if (blend == Blend::max && (std::abs(la - lb) < 0.05 * l || std::abs(ls - l) < 0.05 * l))
          continue;
        both.push_back(p);
      }
      ASSERT_GE(both.size(), 10u);
      const std::string label =
          "blend " + std::to_string(static_cast<int>(blend)) + " m " + std::to_string(m);
      EXPECT_GE(test::expect_jacobians_match(d, both, label), static_cast<int>(both.size()) / 2)
          << label;
    }
}

TEST(WiresJacobianTest, holders_match_differences_off_the_max_tie) {
  // R a curved B-spline, H a straight line beside it: where v·h/h·h > |v|/r the holder's term
  // sets F, and its derivative carries both closest points' motion.
  const Curve R = reference_of(Kind::bspline);
  Wire w{R, deformed_of(R, 6), {}};
  w.options.radius = 0.5;
  w.options.scale = 1.2;
  w.options.holder = Curve::polyline({Vec3(-1, 0.3, -0.2), Vec3(4, 0.45, -0.1)});
  const WireDeformer d({w});
  const CurveTree rt(R), ht(*w.options.holder);
  std::vector<Vec3> pts;
  int holder_side = 0;
  for (const Vec3& p : points_near(R, 0.5, 31, 120)) {
    const auto cp = rt.closest_point(p, 0.5);
    if (!cp) continue;
    const Vec3 v = p - cp->point, h = ht.closest_point(cp->point)->point - cp->point;
    const double x1 = v.norm() / 0.5, x2 = v.dot(h) / h.squaredNorm();
    if (std::abs(x1 - x2) < 0.02) continue;  // the stencil would straddle the max's tie
    holder_side += x2 > x1;
    pts.push_back(p);
  }
  EXPECT_GE(holder_side, 10);
  EXPECT_GE(test::expect_jacobians_match(d, pts, "holder"), static_cast<int>(pts.size()) / 2);
}

TEST(WiresJacobianTest, ends_hold_the_closest_point) {
  const Curve R = reference_of(Kind::bezier);
  Wire w{R, deformed_of(R, 2), {}};
  w.options.radius = 0.5;
  const WireDeformer d({w});
  const Vec3 beyond = R.point(0) - 0.2 * R.derivative(0).normalized() + Vec3(0, 0.05, 0.05);
  const Binding b = d.bind(ConstPointsView(beyond.data(), 1, 3));
  ASSERT_EQ(b.influences.size(), 1u);
  EXPECT_EQ(b.influences[0].held, Influence::held_u);
  EXPECT_LE(test::jacobian_error(d, beyond), test::kJacobianTolerance);
}

TEST(WiresJacobianTest, at_a_centre_of_curvature_u_is_held) {
  // A quarter circle of radius 1 (rational quadratic) about the origin: at the centre every
  // point of the arc is closest and du*/dp is unbounded; J is that of the map with u* held,
  // finite, and exactly I where W = R, s = 1 (docs/jacobians.md).
  const double c = std::sqrt(0.5);
  const Curve R = Curve::bezier({Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}, {1, c, 1});
  Wire same{R, R, {}};
  same.options.radius = 1.5;
  const Vec3 centre = Vec3::Zero();
  EXPECT_LT((WireDeformer({same}).jacobian_point(centre) - Mat3::Identity()).norm(), kTol);
  Wire moved{R, deformed_of(R, 4), {}};
  moved.options.radius = 1.5;
  EXPECT_TRUE(WireDeformer({moved}).jacobian_point(centre).allFinite());
}

/// Field by field (an Influence has padding bytes, so not memcmp of the struct).
void expect_same_influence(const Influence& a, const Influence& b, std::size_t k) {
  auto same = [](const Vec3& x, const Vec3& y) {
    return std::memcmp(x.data(), y.data(), sizeof(Vec3)) == 0;
  };
  EXPECT_TRUE(a.point == b.point && a.source == b.source && a.span == b.span && a.held == b.held &&
              std::memcmp(&a.u, &b.u, sizeof(double)) == 0 &&
              std::memcmp(&a.falloff, &b.falloff, sizeof(double)) == 0 &&
              std::memcmp(&a.corner, &b.corner, sizeof(double)) == 0 &&
              std::memcmp(&a.arc, &b.arc, sizeof(double)) == 0 && same(a.closest, b.closest) &&
              same(a.direction, b.direction) && same(a.falloff_gradient, b.falloff_gradient) &&
              same(a.normal, b.normal))
      << "influence " << k;
}

/// 100,000 points on a grid over z ∈ [−1, 1] (sorted by z) and two cubic wires in z > 0.2 only:
/// more than three blocks of the parallel bind, the first ones without any influence (the
/// binding's capacity is extrapolated from a zero count, then from a sparse one).
struct ThreadScene {
  PointMatrix points;
  std::vector<Wire> wires;
};
ThreadScene thread_scene() {
  ThreadScene s;
  const int side = 50, layers = 40;
  s.points.resize(side * side * layers, 3);
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i)
        s.points.row((k * side + j) * side + i) = Eigen::RowVector3d(
            2.0 * i / (side - 1) - 1, 2.0 * j / (side - 1) - 1, 2.0 * k / (layers - 1) - 1);
  for (int w = 0; w < 2; ++w) {
    std::vector<Vec3> r, d;
    for (int m = 0; m < 12; ++m) {
      const double t = m / 11.0;
      r.emplace_back(2 * t - 1, 0.4 * w - 0.2 + 0.1 * std::sin(5 * t), 0.6 + 0.2 * std::cos(3 * t));
      d.push_back(r.back() + Vec3(0.05 * std::sin(7 * t), 0.1, 0.15 * t));
    }
    const Curve R = Curve::bspline(3, r);
    Wire wire{R, R.with_points(d), {}};
    wire.options.radius = 0.3;
    wire.options.scale = 1.2;
    s.wires.push_back(std::move(wire));
  }
  return s;
}

TEST(WiresTest, binding_of_many_points_is_the_binding_of_each_alone) {
  // The parallel gathering and assembly against the one-point binding of each point (which no
  // chunking touches): same influences, same order, same bits.
  const ThreadScene s = thread_scene();
  const WireDeformer d(s.wires);
  const ConstPointsView all(s.points.data(), s.points.rows(), 3);
  const WiresBinding b = d.bind(all);
  ASSERT_EQ(b.offsets.size(), b.point_count() + 1);
  EXPECT_EQ(std::memcmp(b.rest.data(), s.points.data(), sizeof(double) * 3 * b.point_count()), 0);
  std::size_t influenced = 0;
  for (Eigen::Index i = 0; i < all.rows(); i += 7) {
    const Vec3 p = all.row(i).transpose();
    const WiresBinding one = d.bind(ConstPointsView(p.data(), 1, 3));
    const std::size_t k0 = b.offsets[static_cast<std::size_t>(i)],
                      k1 = b.offsets[static_cast<std::size_t>(i) + 1];
    ASSERT_EQ(k1 - k0, one.influences.size()) << "point " << i;
    influenced += k1 > k0;
    for (std::size_t k = k0; k < k1; ++k) {
      Influence alone = one.influences[k - k0];
      alone.point = static_cast<std::uint32_t>(i);
      expect_same_influence(b.influences[k], alone, k);
    }
  }
  EXPECT_GT(influenced, 1000u);  // the scene binds a good share of its points
  EXPECT_EQ(b.offsets.back(), b.influences.size());
}

#ifdef _OPENMP
TEST(WiresTest, bind_and_deform_give_the_same_bits_on_any_thread_count) {
  const ThreadScene s = thread_scene();
  const WireDeformer d(s.wires);
  const ConstPointsView all(s.points.data(), s.points.rows(), 3);
  const std::size_t n = static_cast<std::size_t>(all.rows());
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const WiresBinding one = d.bind(all);
  PointMatrix out_one(all.rows(), 3);
  std::vector<Mat3> j_one(n);
  d.deform(one, PointsView(out_one.data(), all.rows(), 3), j_one.data());
  for (int t : {2, 3, 7}) {
    omp_set_num_threads(t);
    const WiresBinding many = d.bind(all);
    ASSERT_EQ(many.offsets, one.offsets) << "threads " << t;
    for (std::size_t k = 0; k < one.influences.size(); ++k)
      expect_same_influence(many.influences[k], one.influences[k], k);
    PointMatrix out(all.rows(), 3), plain(all.rows(), 3);
    std::vector<Mat3> j(n);
    d.deform(many, PointsView(out.data(), all.rows(), 3), j.data());
    d.deform(many, PointsView(plain.data(), all.rows(), 3));
    EXPECT_EQ(std::memcmp(out.data(), out_one.data(), sizeof(double) * 3 * n), 0)
        << "threads " << t;
    EXPECT_EQ(std::memcmp(plain.data(), out_one.data(), sizeof(double) * 3 * n), 0)
        << "threads " << t;
    EXPECT_EQ(std::memcmp(j.data(), j_one.data(), sizeof(Mat3) * n), 0) << "threads " << t;
  }
  omp_set_num_threads(threads);
}
#endif

}  // namespace
}  // namespace warpkit
