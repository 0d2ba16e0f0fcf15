// Arc length and rotation-minimising frames (issue 10, "Definitions"), against closed forms:
// lengths of circles, parabolas and straight Béziers; the RMF of a circle (N stays in the
// plane), of a helix (turning against its Frenet frame at rate −τ₀), of a polyline corner (the
// minimal rotation); the accuracy bound against an integration at a far finer tolerance; the
// periodic frame of a closed curve.
#include "warpkit/curves/frames.h"

#include <gtest/gtest.h>

#include <cmath>

#include "error_of.h"

namespace warpkit {
namespace {

using test::error_of;

// The promised accuracies (issue 10): arc length 1e-10 relative, frames 1e-9 rad.
constexpr double kArcAccuracy = 1e-10;
constexpr double kFrameAccuracy = 1e-9;

/// The full circle of radius r in the xy-plane as an exact rational quadratic NURBS (9 points).
Curve circle(double r) {
  const double w = std::sqrt(0.5);
  std::vector<Vec3> p = {{r, 0, 0},   {r, r, 0},  {0, r, 0},  {-r, r, 0}, {-r, 0, 0},
                         {-r, -r, 0}, {0, -r, 0}, {r, -r, 0}, {r, 0, 0}};
  return Curve::bspline(2, p, {0, 0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1, 1},
                        {1, w, 1, w, 1, w, 1, w, 1});
}

TEST(ArcLengthTest, circle_parabola_polyline_and_a_straight_bezier) {
  for (double r : {1e-6, 1.0, 3.0, 1e6}) {
    const ArcLength a(circle(r));
    EXPECT_NEAR(a.length(), 2 * M_PI * r, kArcAccuracy * 2 * M_PI * r) << "r = " << r;
    // The knots 0.25, 0.5, 0.75 are the quarter points.
    for (int q = 1; q < 4; ++q)
      EXPECT_NEAR(a.at(0.25 * q), 0.5 * M_PI * r * q, kArcAccuracy * 2 * M_PI * r);
  }
  // (u, u², 0): s(u) = u·√(1 + 4u²)/2 + asinh(2u)/4.
  const ArcLength parabola(Curve::bezier({{0, 0, 0}, {0.5, 0, 0}, {1, 1, 0}}));
  for (int i = 0; i <= 20; ++i) {
    const double u = i / 20.0;
    const double s = u * std::sqrt(1 + 4 * u * u) / 2 + std::asinh(2 * u) / 4;
    EXPECT_NEAR(parabola.at(u), s, kArcAccuracy * parabola.length()) << "u = " << u;
    EXPECT_NEAR(parabola.parameter(s), u, kArcAccuracy) << "s = " << s;
  }
  const ArcLength poly(Curve::polyline({{0, 0, 0}, {3, 4, 0}, {3, 4, 12}}));
  EXPECT_NEAR(poly.length(), 17, 1e-14 * 17);
  EXPECT_NEAR(poly.at(1.5), 11, 1e-14 * 17);
  EXPECT_NEAR(poly.parameter(11), 1.5, 1e-14);
  // A straight cubic with uneven, monotone control points: s(u) = x(u) − x(0).
  const Curve line = Curve::bezier({{0, 0, 0}, {0.1, 0, 0}, {2.5, 0, 0}, {3, 0, 0}});
  const ArcLength straight(line);
  for (int i = 0; i <= 50; ++i) {
    const double u = i / 50.0;
    EXPECT_NEAR(straight.at(u), line.point(u).x(), kArcAccuracy * 3) << "u = " << u;
    EXPECT_NEAR(straight.at(straight.parameter(line.point(u).x())), line.point(u).x(),
                kArcAccuracy * 3);
  }
}

// Where |C'| vanishes at an interior point (a cusp: |C'| has a kink there), the adaptive rule
// still meets the bound. C'(1/2) = 0 for this cubic.
TEST(ArcLengthTest, a_vanishing_derivative_keeps_the_bound) {
  const Curve c = Curve::bezier({{0, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0, 0}});
  const ArcLength a(c);
  // Reference: composite Simpson on 2·10⁶ intervals (error ~h⁴, far below the bound away from
  // the speed's kink; the kink at u = 0.5 is a grid point).
  const int n = 2000000;
  double ref = 0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    ref += w * c.derivative(static_cast<double>(i) / n).norm();
  }
  ref /= 3.0 * n;
  EXPECT_NEAR(a.length(), ref, kArcAccuracy * ref);
}

/// Signed angle about t from a to b (both ⊥ t).
double angle_about(const Vec3& t, const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).dot(t), a.dot(b));
}

TEST(FrameTest, a_circles_normal_stays_in_its_plane) {
  const RotationMinimizingFrame in_plane(circle(2), {Vec3(-1, 0, 0)});
  const RotationMinimizingFrame out_of_plane(circle(2), {Vec3(0, 0, 1)});
  EXPECT_NEAR(in_plane.closure_angle(), 0, kFrameAccuracy);
  for (int i = 0; i <= 400; ++i) {
    const double u = i / 400.0;
    const Frame f = in_plane.at(u);
    ASSERT_NEAR(f.normal.z(), 0, kFrameAccuracy) << "u = " << u;
    // In the plane, N ⊥ T is the inward normal −C/r.
    ASSERT_NEAR((f.normal + f.point / 2).norm(), 0, kFrameAccuracy) << "u = " << u;
    ASSERT_NEAR((out_of_plane.at(u).normal - Vec3(0, 0, 1)).norm(), 0, kFrameAccuracy);
  }
}

// A helix of radius a and pitch 2πc has κ = a/(a² + c²), τ₀ = c/(a² + c²); its RMF turns
// against the Frenet frame (N_F = (−cos θ, −sin θ, 0)) at rate −τ₀ per unit arc length. The
// helix is fitted by a C¹ cubic B-spline (Hermite data at 128 points per turn), whose own error
// (|ΔC| ≲ h⁴/384, tangents ≲ h³/100, h = 2π/128) bounds the agreement: 1e-6 rad over two turns.
TEST(FrameTest, a_helix_turns_against_its_frenet_frame_at_minus_the_torsion) {
  const double a = 1, c = 0.5, tau = c / (a * a + c * c);
  const int per_turn = 128, spans = 2 * per_turn;
  const double h = 2 * M_PI / per_turn;
  auto helix = [&](double t) { return Vec3(a * std::cos(t), a * std::sin(t), c * t); };
  auto tangent = [&](double t) { return Vec3(-a * std::sin(t), a * std::cos(t), c); };
  // Double interior knots: C¹, and the Hermite junction point is the midpoint of its
  // neighbours (equal h), so it is implied rather than stored.
  std::vector<Vec3> points = {helix(0)};
  std::vector<double> knots = {0, 0, 0, 0};
  for (int i = 0; i < spans; ++i) {
    const double t0 = i * h, t1 = t0 + h;
    points.push_back(helix(t0) + tangent(t0) * (h / 3));
    points.push_back(helix(t1) - tangent(t1) * (h / 3));
    if (i + 1 < spans) knots.insert(knots.end(), {t1, t1});
  }
  points.push_back(helix(spans * h));
  knots.insert(knots.end(), 4, spans * h);
  const Curve fit = Curve::bspline(3, points, knots);
  const RotationMinimizingFrame rmf(fit, {Vec3(-1, 0, 0)});
  const ArcLength& s = rmf.arc_length();
  EXPECT_NEAR(s.length(), spans * h * std::sqrt(a * a + c * c), 1e-6);
  const double fit_error = 1e-6;
  for (int i = 0; i <= 500; ++i) {
    const double t = spans * h * i / 500.0;
    const Frame f = rmf.at(t);
    const Vec3 frenet(-std::cos(t), -std::sin(t), 0);
    const double psi = angle_about(f.tangent, frenet, f.normal);
    ASSERT_NEAR(std::remainder(psi + tau * s.at(t), 2 * M_PI), 0, fit_error) << "θ = " << t;
  }
}

/// A wiggly open cubic in space and a closed one.
Curve wiggle(bool closed) {
  return Curve::bspline(
      3, {{0, 0, 0}, {1, 2, 0.5}, {2, -1, 1}, {3, 0.5, -1}, {4, 3, 2}, {2, 4, -2}, {0, 1, 3}}, {},
      {}, closed);
}

// The frame at the default tolerance against one integrated at 1e-12 rad (100 times finer): within
// the bound.
TEST(FrameTest, accuracy_bound_against_a_far_finer_integration) {
  for (bool closed : {false, true}) {
    const RotationMinimizingFrame rmf(wiggle(closed), {Vec3(0, 0, 1)});
    FrameOptions fine{Vec3(0, 0, 1)};
    fine.tolerance = 1e-12;
    const RotationMinimizingFrame ref(wiggle(closed), fine);
    double worst = 0;
    for (int i = 0; i <= 2000; ++i) {
      const double u = i / 2000.0;
      worst = std::max(worst, (rmf.at(u).normal - ref.at(u).normal).norm());
    }
    EXPECT_LT(worst, kFrameAccuracy) << (closed ? "closed" : "open");
  }
}

// close_frame: the roll −φ·t makes a closed curve's frame periodic; without it, the frame
// fails to close by φ.
TEST(FrameTest, a_closed_frame_is_periodic) {
  const RotationMinimizingFrame closing(wiggle(true), {Vec3(0, 0, 1)});
  FrameOptions open_ended{Vec3(0, 0, 1)};
  open_ended.close = false;
  const RotationMinimizingFrame rmf(wiggle(true), open_ended);
  const double phi = rmf.closure_angle();
  EXPECT_GT(std::fabs(phi), 0.1);  // this curve has a real holonomy
  EXPECT_EQ(closing.closure_angle(), phi);
  const Frame a = closing.at(0), b = closing.at(1, Side::below);
  EXPECT_LT((a.normal - b.normal).norm(), kFrameAccuracy);
  const Frame c = rmf.at(0), d = rmf.at(1, Side::below);
  EXPECT_NEAR(angle_about(c.tangent, c.normal, d.normal), phi, kFrameAccuracy);
  EXPECT_NEAR(rmf.roll_rate(), 0, 0);
  EXPECT_EQ(closing.roll_rate(), -phi);
}

// At a polyline corner N turns by the minimal rotation d₁ → d₂.
TEST(FrameTest, corners_turn_by_the_minimal_rotation) {
  const Curve l = Curve::polyline({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, 1, 1}});
  const RotationMinimizingFrame rmf(l, {Vec3(0, 1, 0)});
  EXPECT_LT((rmf.at(0.5).normal - Vec3(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((rmf.at(1, Side::below).normal - Vec3(0, 1, 0)).norm(), 1e-15);
  // x → y about z turns N = y into −x; then y → z about −x leaves N = −x.
  EXPECT_LT((rmf.at(1, Side::above).normal - Vec3(-1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((rmf.at(1.5).normal - Vec3(-1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((rmf.at(2.5).normal - Vec3(-1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((rmf.at(2.5).binormal - Vec3(0, -1, 0)).norm(), 1e-15);  // B = T × N = z × −x
  // A closed square: the seam is a corner too, and the planar holonomy is 0.
  const Curve square = Curve::polyline({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, true);
  EXPECT_NEAR(RotationMinimizingFrame(square, {Vec3(0, 0, 1)}).closure_angle(), 0, 1e-15);
}

TEST(FrameTest, default_up_is_the_least_aligned_axis) {
  EXPECT_EQ(least_aligned_axis(Vec3(0.1, 0.9, -0.3)), Vec3::UnitX());
  EXPECT_EQ(least_aligned_axis(Vec3(0.6, 0.6, 0.6).normalized()), Vec3::UnitX());
  const RotationMinimizingFrame rmf(Curve::polyline({{0, 0, 0}, {0.2, 1, 0}}));
  EXPECT_GT(rmf.at(0).normal.z(), 0.9);  // T = unit(0.2, 1, 0): z is least aligned
}

TEST(FrameTest, error_catalogue) {
  const Curve x = Curve::polyline({{0, 0, 0}, {1, 0, 0}});
  EXPECT_EQ(error_of([&] { RotationMinimizingFrame(x, {Vec3(1, 0.01, 0)}); }),
            "<frame>: up: nearly parallel to the curve's start tangent (|up·T0| = "
            "0.9999500037496877 > 0.999)");
  EXPECT_EQ(error_of([&] { RotationMinimizingFrame(x, {Vec3(0, 0, 0)}); }),
            "<frame>: up: must not be zero");
  EXPECT_EQ(error_of([&] {
              RotationMinimizingFrame(Curve::bezier({{1, 1, 1}, {1, 1, 1}}));
            }),
            "<frame>: the curve has zero length");
}

}  // namespace
}  // namespace warpkit
