// The path deformer (issue 10 §2) against independent oracles: the identity on a straight
// curve, Barr's bend on a circular arc, Barr's twist on a straight curve with linear twist
// keys, det J = k² with volume keep, the fit range, Jacobians against Richardson differences,
// the inverse round trip, closed curves (wrap, periodic frame) and the domain checks.
#include "warpkit/warps/path.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "warpkit/warps/barr.h"

namespace warpkit {
namespace {

// The identity on a straight polyline: C(σ) and the frame are exact up to rounding.
constexpr double kIdentity = 1e-12;
// Against Barr's warps: the arc length (1e-10·L) and the table (1e-11·L, 1e-10 rad) bound it.
constexpr double kAgainstBarr = 1e-8;
// Jacobians against Richardson-extrapolated central differences (step 2e-4: truncation
// ~h⁴·|D⁵p| and rounding ~1e-16/h stay far below this; a cubic's knots, where D³C jumps, and
// smooth keys, where v'' jumps, cost O(h²) and O(h): the test skips points near keys).
constexpr double kJacobian = 1e-7;
// Inverse: Newton's residual target is 1e-12·(1 + |y|); the preimage follows within cond(J).
constexpr double kInverse = 1e-9;

std::vector<Vec3> random_points(int n, const Vec3& lo, const Vec3& hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i)
    p.push_back(lo + (hi - lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng))));
  return p;
}

Path::Options along(Axis axis) {
  Path::Options o;
  o.axis = axis;
  return o;
}

TEST(PathTest, identity_on_a_straight_curve_along_the_axis) {
  for (Axis axis : {Axis::x, Axis::y, Axis::z}) {
    const AxisIndices ix(axis);
    const Vec3 end = 10 * Vec3::Unit(ix.a);
    const Path path(Curve::polyline({Vec3::Zero(), end}), along(axis));
    // Inside and past both ends.
    for (const Vec3& p : random_points(500, Vec3(-3, -3, -3), Vec3(13, 13, 13), 1)) {
      ASSERT_LT((path.apply(p) - p).norm(), kIdentity * (1 + p.norm())) << p.transpose();
      ASSERT_LT((path.jacobian(p) - Mat3::Identity()).norm(), kIdentity);
    }
  }
  // A straight cubic with uneven control points: arc length, not the parameter, lays it out.
  const Path uneven(Curve::bezier({{0, 0, 0}, {0.2, 0, 0}, {7, 0, 0}, {10, 0, 0}}), along(Axis::x));
  for (const Vec3& p : random_points(500, Vec3(-3, -3, -3), Vec3(13, 3, 3), 2))
    ASSERT_LT((uneven.apply(p) - p).norm(), 1e-10 * (1 + p.norm())) << p.transpose();
}

// A circular arc of radius ρ₀ (an exact rational quadratic) through the origin, tangent to e_a
// and turning toward e_b, with up = e_b: Barr's bend of rate 1/ρ₀ about the same axes, its
// range the arc's length (past the ends both continue straight).
TEST(PathTest, on_a_circular_arc_it_is_barrs_bend) {
  const double rho = 2, w = std::sqrt(0.5), length = M_PI * rho / 2;
  for (Axis axis : {Axis::x, Axis::z}) {
    const AxisIndices ix(axis);
    const Vec3 ea = Vec3::Unit(ix.a), eb = Vec3::Unit(ix.b);
    const Path path(Curve::bezier({Vec3::Zero(), rho * ea, rho * (ea + eb)}, {1, w, 1}),
                    along(axis));
    EXPECT_NEAR(path.length(), length, 1e-10 * length);
    Bend::Options b;
    b.axis = axis;
    b.toward = static_cast<Axis>(ix.b);
    b.rate = 1 / rho;
    b.range = {0, length};
    const Bend bend(b);
    const std::vector<Vec3> pts = random_points(2000, Vec3(-1, -1, -1), Vec3(4.5, 4.5, 4.5), 3);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      Vec3 p = pts[i];
      p[ix.b] = std::clamp(p[ix.b], -0.8, 0.8);  // inside the radius of curvature
      p[ix.c] = std::clamp(p[ix.c], -0.8, 0.8);
      ASSERT_LT((path.apply(p) - bend.apply(p)).norm(), kAgainstBarr) << "point " << i;
      ASSERT_LT((path.jacobian(p) - bend.jacobian(p)).norm(), kAgainstBarr) << "point " << i;
    }
  }
}

// Linear twist keys from 0 to τ₁ on a straight curve of length L: Barr's twist of rate τ₁/L on
// the range [0, L].
TEST(PathTest, linear_twist_keys_on_a_straight_curve_are_barrs_twist) {
  Path::Options o = along(Axis::z);
  o.twist_keys = KeyTrack({{0, 0}, {1, 2 * M_PI}}, KeyInterp::linear);
  const double length = 4;
  const Path path(Curve::polyline({{0, 0, 0}, {0, 0, length}}), o);
  Twist::Options t;
  t.axis = Axis::z;
  t.rate = 2 * M_PI / length;
  t.range = {0, length};
  const Twist twist(t);
  for (const Vec3& p : random_points(500, Vec3(-1, -1, -1), Vec3(1, 1, 5), 4)) {
    ASSERT_LT((path.apply(p) - twist.apply(p)).norm(), kAgainstBarr) << p.transpose();
    ASSERT_LT((path.jacobian(p) - twist.jacobian(p)).norm(), kAgainstBarr) << p.transpose();
  }
}

// keep_length with stretch 2 and volume keep: the axis doubles, the cross-section shrinks by
// 1/√2, det J = k(t)² (1 without scale keys).
TEST(PathTest, volume_keep_preserves_volume_up_to_the_scale_keys) {
  Path::Options o = along(Axis::x);
  o.stretch = 2;
  o.volume = PathVolume::keep;
  const Path plain(Curve::polyline({{0, 0, 0}, {8, 0, 0}}), o);
  o.scale_keys = KeyTrack({{0, 1}, {0.5, 0.5}, {1, 2}}, KeyInterp::smooth);
  const Path scaled(Curve::polyline({{0, 0, 0}, {8, 0, 0}}), o);
  const KeyTrack& k = *o.scale_keys;
  for (const Vec3& p : random_points(300, Vec3(-1, -1, -1), Vec3(5, 1, 1), 5)) {
    EXPECT_NEAR(plain.jacobian(p).determinant(), 1, 1e-12);
    const double t = std::clamp(2 * p.x() / 8, 0.0, 1.0);
    EXPECT_NEAR(scaled.jacobian(p).determinant(), k.value(t) * k.value(t), 1e-12);
    const Vec3 q = scaled.apply(p);
    EXPECT_NEAR(q.x(), 2 * p.x(), 1e-12);
    EXPECT_NEAR(q.y(), p.y() * k.value(t) / std::sqrt(2), 1e-12);
  }
}

// fit: [lo, hi] spans the curve (offset 0, stretch 1); stretch 0.5 reaches half-way.
TEST(PathTest, fit_maps_the_range_onto_the_curve) {
  const Curve c = Curve::bspline(3, {{0, 0, 0}, {1, 1, 0}, {2, -1, 1}, {3, 0, 0}, {4, 1, 1}});
  Path::Options o = along(Axis::y);
  o.mode = PathMode::fit;
  o.range = AxisRange{-1, 3};
  o.up = Vec3(0, 0, 1);
  const Path path(c, o);
  EXPECT_LT((path.apply(Vec3(0, -1, 0)) - c.point(0)).norm(), 1e-12);
  EXPECT_LT((path.apply(Vec3(0, 3, 0)) - c.point(1)).norm(), 1e-10);
  o.stretch = 0.5;
  const Path half(c, o);
  EXPECT_NEAR(half.apply(Vec3(0, 3, 0)).x(), path.apply(Vec3(0, 1, 0)).x(), 1e-10);
}

/// Richardson-extrapolated central differences of apply (step h, then h/2).
Mat3 richardson(const Path& path, const Vec3& p, double h) {
  Mat3 j;
  for (int a = 0; a < 3; ++a) {
    const Vec3 e = Vec3::Unit(a);
    const Vec3 d1 = (path.apply(p + h * e) - path.apply(p - h * e)) / (2 * h);
    const Vec3 d2 = (path.apply(p + 0.5 * h * e) - path.apply(p - 0.5 * h * e)) / h;
    j.col(a) = (4 * d2 - d1) / 3;
  }
  return j;
}

/// A helix-like cubic B-spline (no inflections: Frenet is defined everywhere).
Curve coil(bool closed = false) {
  std::vector<Vec3> p;
  const int n = closed ? 8 : 10;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / (closed ? n : 8.0);
    p.push_back(Vec3(
        3 * std::cos(t), 3 * std::sin(t),
        closed ? 0.8 * std::sin(2 * t) + 0.6 * std::cos(3 * t) + t * (2 * M_PI - t) / 8 : 0.6 * t));
  }
  return Curve::bspline(3, p, {}, {}, closed);
}

TEST(PathTest, jacobians_match_richardson_differences) {
  struct Case {
    const char* name;
    Curve curve;
    Path::Options options;
  };
  std::vector<Case> cases;
  Path::Options o = along(Axis::x);
  o.up = Vec3(0, 0, 1);
  o.offset = 0.5;
  o.twist_keys = KeyTrack({{0, 0}, {0.4, 1}, {1, -2}}, KeyInterp::smooth);
  o.scale_keys = KeyTrack({{0, 1}, {0.6, 0.7}, {1, 1.2}}, KeyInterp::smooth);
  o.volume = PathVolume::keep;
  o.stretch = 1.3;
  cases.push_back({"rmf, keys, volume keep", coil(), o});
  Path::Options up = o;
  up.frame = PathFrame::up;
  cases.push_back({"up", coil(), up});
  Path::Options frenet = o;
  frenet.frame = PathFrame::frenet;
  frenet.up.reset();
  cases.push_back({"frenet", coil(), frenet});
  Path::Options fit = along(Axis::z);
  fit.mode = PathMode::fit;
  fit.range = AxisRange{-2, 2};
  cases.push_back({"fit, closed, close_frame", coil(true), fit});
  for (const Case& c : cases) {
    const Path path(c.curve, c.options);
    int checked = 0;
    for (const Vec3& p : random_points(300, Vec3(-4, -0.7, -0.7), Vec3(24, 0.7, 0.7), 6)) {
      Vec3 q = p;
      if (c.options.axis == Axis::z) q = Vec3(p.y(), p.z(), p.x() / 7 - 2.5);
      // Smooth keys are C¹ only: differences straddling a key see the jump of v'' (an O(h)
      // error of the oracle, not of the Jacobian), so points that close to a key are skipped.
      if (c.options.mode == PathMode::keep_length) {
        const double t = (c.options.offset + c.options.stretch * q.x()) / path.length();
        bool near_key = false;
        for (const auto* k : {&c.options.twist_keys, &c.options.scale_keys})
          if (*k)
            for (const Key& key : (*k)->keys())
              near_key |= std::fabs(t - key.t) < 3e-3 * c.options.stretch / path.length();
        if (near_key) continue;
      }
      // Fit mode stretches the axis range over the whole curve (dσ/dx = L / range width): the
      // step is scaled so that it is 2e-4 along the curve too, as in the other modes (a step of
      // 2e-4 in x would straddle the cubic's knots with a 7× larger step along it).
      const double step = c.options.mode == PathMode::fit
                              ? 2e-4 * (c.options.range->hi - c.options.range->lo) / path.length()
                              : 2e-4;
      const Mat3 j = path.jacobian(q), fd = richardson(path, q, step);
      ASSERT_LT((j - fd).norm(), kJacobian * j.norm()) << c.name << ", at " << q.transpose() << "\n"
                                                       << j << "\n"
                                                       << fd;
      ++checked;
    }
    EXPECT_GT(checked, 280) << c.name;
  }
}

TEST(PathTest, inverse_round_trip) {
  Path::Options o = along(Axis::x);
  o.up = Vec3(0, 0, 1);
  o.twist_keys = KeyTrack({{0, 0}, {1, 1.5}}, KeyInterp::linear);
  o.scale_keys = KeyTrack({{0, 1}, {1, 0.6}}, KeyInterp::smooth);
  const Path path(coil(), o);
  for (const Vec3& p : random_points(300, Vec3(-2, -0.8, -0.8), Vec3(25, 0.8, 0.8), 7)) {
    const std::optional<Vec3> back = path.inverse(path.apply(p));
    ASSERT_TRUE(back) << p.transpose();
    ASSERT_LT((*back - p).norm(), kInverse * (1 + p.norm())) << p.transpose();
  }
}

// A closed curve wraps σ modulo L; with close_frame the frame is periodic, so the map is
// continuous across the seam; the inverse returns σ ∈ [0, L).
TEST(PathTest, closed_curves_wrap_with_a_periodic_frame) {
  const Path path(coil(true), along(Axis::x));
  const double length = path.length();
  for (const Vec3& p : random_points(200, Vec3(0, -0.8, -0.8), Vec3(length, 0.8, 0.8), 8)) {
    const Vec3 shifted = p + Vec3(2 * length, 0, 0);
    ASSERT_LT((path.apply(shifted) - path.apply(p)).norm(), 1e-9) << p.transpose();
    const std::optional<Vec3> back = path.inverse(path.apply(shifted));
    ASSERT_TRUE(back);
    ASSERT_LT((*back - p).norm(), kInverse * (1 + p.norm())) << p.transpose();
  }
  // Across the seam: σ = L − ε and σ = 0 land ε apart.
  const Vec3 p(0, 0.5, -0.3), q(length - 1e-7, 0.5, -0.3);
  EXPECT_LT((path.apply(p) - path.apply(q)).norm(), 1e-6);
  Path::Options open = along(Axis::x);
  open.close_frame = false;
  const Path torn(coil(true), open);
  EXPECT_GT((torn.apply(p) - torn.apply(q)).norm(), 1e-3);  // this curve's holonomy is not 0
}

// On a curve that goes vertical, frame "up" (with up = z) flips and says so; rmf does not.
TEST(PathTest, up_frames_flip_where_the_curve_runs_along_up_and_rmf_does_not) {
  const Curve hook = Curve::bspline(
      3, {{0, 0, 0}, {2, 0, 0}, {3, 0, 1}, {3, 0, 3}, {3, 0, 5}, {3, 0, 7}, {3, 1, 9}, {3, 2, 10}});
  Path::Options o = along(Axis::x);
  o.up = Vec3(0, 0, 1);
  o.frame = PathFrame::up;
  const Path up(hook, o);
  o.frame = PathFrame::rmf;
  o.up = Vec3(0, 1, 0);
  const Path rmf(hook, o);
  PointMatrix axis(400, 3);
  for (int i = 0; i < 400; ++i) axis.row(i) = Vec3(up.length() * i / 399.0, 0.3, 0).transpose();
  const ConstPointsView view(axis.data(), 400, 3);
  const DomainReport r = up.check_domain(view);
  EXPECT_GT(r.folded, 0u);
  EXPECT_EQ(r.invalid, 0u);
  EXPECT_NE(r.what.find("|up·T| > 0.999"), std::string::npos) << r.what;
  EXPECT_EQ(rmf.check_domain(view).folded, 0u);
  // The rmf offset point moves continuously along the axis (no jump between neighbours).
  double worst = 0;
  for (int i = 1; i < 400; ++i)
    worst = std::max(
        worst,
        (rmf.apply(axis.row(i).transpose()) - rmf.apply(axis.row(i - 1).transpose())).norm());
  EXPECT_LT(worst, 2 * up.length() / 399);
}

TEST(PathTest, frenet_where_the_curvature_vanishes_is_invalid) {
  Path::Options o = along(Axis::x);
  o.frame = PathFrame::frenet;
  const Path straight(Curve::polyline({{0, 0, 0}, {1, 0, 0}, {2, 1, 0}}), o);
  PointMatrix p(2, 3);
  p << 0.5, 0.1, 0, 1.8, 0.1, 0;
  const DomainReport r = straight.check_domain(ConstPointsView(p.data(), 2, 3));
  EXPECT_EQ(r.invalid, 2u);
  EXPECT_EQ(r.first, 0u);
  EXPECT_NE(r.what.find("curvature vanishes"), std::string::npos);
  const Path coiled(coil(), o);
  EXPECT_EQ(coiled.check_domain(ConstPointsView(p.data(), 2, 3)).invalid, 0u);
}

}  // namespace
}  // namespace warpkit
