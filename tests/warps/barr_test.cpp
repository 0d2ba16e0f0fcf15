#include "warpkit/warps/barr.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/warp_checks.h"

namespace warpkit {
namespace {

using test::expect_inverse_round_trip;
using test::expect_jacobian_matches_differences;
using test::expect_normals_match_differences;
using test::random_points;

/// Closed forms evaluated the direct way agree with warpkit's rearranged forms to rounding.
constexpr double kClosedFormTolerance = 1e-13;

Twist::Options twist_options(Axis axis, double rate, AxisRange range = {}) {
  Twist::Options o;
  o.axis = axis;
  o.rate = rate;
  o.range = range;
  o.origin = Vec3(0.3, -0.2, 0.1);
  return o;
}

TEST(TwistTest, identity_when_rate_is_zero) {
  const MapWarp<Twist> w(Twist(twist_options(Axis::z, 0.0)));
  const PointMatrix p = random_points(50, -2, 2);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    EXPECT_EQ(w.apply_point(p.row(i).transpose()), Vec3(p.row(i).transpose())) << "point " << i;
}

TEST(TwistTest, matches_closed_form_for_each_axis) {
  for (Axis axis : {Axis::x, Axis::y, Axis::z}) {
    Twist::Options o = twist_options(axis, 0.8);
    o.origin = Vec3::Zero();
    const Twist t(o);
    const AxisIndices ix(axis);
    Vec3 p = Vec3::Zero();
    p[ix.a] = 0.7;
    p[ix.b] = 1.0;  // the b axis turns toward c for k > 0 (cyclic order)
    const Vec3 q = t.apply(p);
    EXPECT_NEAR(q[ix.b], std::cos(0.56), kClosedFormTolerance) << axis_name(axis);
    EXPECT_NEAR(q[ix.c], std::sin(0.56), kClosedFormTolerance) << axis_name(axis);
    EXPECT_EQ(q[ix.a], 0.7);
  }
}

TEST(TwistTest, jacobian_normals_and_inverse) {
  const MapWarp<Twist> w(Twist(twist_options(Axis::y, 1.3, {-0.5, 0.8})));
  const PointMatrix p = random_points(200, -2, 2);
  expect_jacobian_matches_differences(w, p);
  expect_normals_match_differences(w, p);
  expect_inverse_round_trip(w, p);
}

TEST(TwistTest, continuous_at_range_ends_and_volume_preserving) {
  const Twist t(twist_options(Axis::z, 2.0, {-0.5, 0.8}));
  const double eps = 1e-9;
  for (double end : {-0.5 + 0.1, 0.8 + 0.1}) {
    const Vec3 below(0.9, 0.4, end - 0.1 - eps), above(0.9, 0.4, end - 0.1 + eps);
    EXPECT_LE((t.apply(below) - t.apply(above)).norm(), 1e-8) << "end " << end - 0.1;
  }
  const PointMatrix p = random_points(50, -2, 2);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    EXPECT_NEAR(t.jacobian(p.row(i).transpose()).determinant(), 1.0, 1e-12) << "point " << i;
}

TEST(TwistTest, jacobian_at_range_end_is_taken_from_inside) {
  Twist::Options o = twist_options(Axis::z, 2.0, {-0.5, 0.8});
  o.origin = Vec3::Zero();
  const MapWarp<Twist> w{Twist(o)};
  const Vec3 at_end(0.9, 0.4, 0.8);
  const Vec3 inside_fd = (w.apply_point(at_end) - w.apply_point(at_end - Vec3(0, 0, 1e-6))) / 1e-6;
  EXPECT_LE((w.jacobian_point(at_end).col(2) - inside_fd).norm(), 1e-5);
}

Taper::Options taper_options(Axis axis, double rate, AxisRange range = {}) {
  Taper::Options o;
  o.axis = axis;
  o.rate = rate;
  o.range = range;
  o.origin = Vec3(-0.1, 0.2, 0.05);
  return o;
}

TEST(TaperTest, identity_when_rate_is_zero) {
  const Taper t(taper_options(Axis::x, 0.0));
  const PointMatrix p = random_points(50, -2, 2);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    EXPECT_EQ(t.apply(p.row(i).transpose()), Vec3(p.row(i).transpose())) << "point " << i;
}

TEST(TaperTest, scales_cross_section_linearly) {
  Taper::Options o = taper_options(Axis::z, 0.25);
  o.origin = Vec3::Zero();
  const Taper t(o);
  const Vec3 q = t.apply(Vec3(2.0, -1.0, 2.0));
  EXPECT_NEAR(q.x(), 3.0, kClosedFormTolerance);
  EXPECT_NEAR(q.y(), -1.5, kClosedFormTolerance);
  EXPECT_EQ(q.z(), 2.0);
}

TEST(TaperTest, jacobian_normals_inverse_and_determinant) {
  const MapWarp<Taper> w(Taper(taper_options(Axis::x, 0.3, {-1.0, 1.5})));
  const PointMatrix p = random_points(200, -2, 2);  // s ≥ 1 − 0.3 > 0 everywhere
  expect_jacobian_matches_differences(w, p);
  expect_normals_match_differences(w, p);
  expect_inverse_round_trip(w, p);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const Vec3 pt = p.row(i).transpose();
    const double s = w.map().scale_at(pt.x() + 0.1);
    EXPECT_NEAR(w.jacobian_point(pt).determinant(), s * s, 1e-12) << "point " << i;
  }
}

TEST(TaperTest, negative_scale_is_reported_and_has_no_preimage) {
  Taper::Options o = taper_options(Axis::z, -1.0);
  o.origin = Vec3::Zero();
  const MapWarp<Taper> w{Taper(o)};
  const double pts[9] = {0, 0, 0.5, 1, 1, 2.0, 1, 1, 1.0};  // s = 0.5, −1, 0 (apex: allowed)
  const DomainReport r = w.check_domain(points_view(pts, 3));
  EXPECT_EQ(r.invalid, 1u);
  EXPECT_EQ(r.first, 1u);
  EXPECT_FALSE(w.inverse_point(Vec3(0.5, 0.5, 2.0)).has_value());
  EXPECT_FALSE(w.inverse_point(Vec3(0.0, 0.0, 1.0)).has_value());  // the apex has many preimages
}

Bend::Options bend_options(Axis axis, Axis toward, double rate, AxisRange range = {}) {
  Bend::Options o;
  o.axis = axis;
  o.toward = toward;
  o.rate = rate;
  o.range = range;
  return o;
}

/// Barr's bend written the direct way, with 1/k (independent of warpkit's k-free form).
Vec3 barr_bend_direct(const Vec3& q, int iy, int iz, double k, double lo, double hi) {
  const double y = q[iy], z = q[iz];
  const double yh = std::min(std::max(y, lo), hi);
  const double th = k * yh, C = std::cos(th), S = std::sin(th);
  Vec3 r = q;
  r[iy] = -S * (z - 1 / k) + C * (y - yh);
  r[iz] = C * (z - 1 / k) + 1 / k + S * (y - yh);
  return r;
}

TEST(BendTest, identity_when_rate_is_zero) {
  const MapWarp<Bend> w(Bend(bend_options(Axis::y, Axis::z, 0.0, {-1, 1})));
  const PointMatrix p = random_points(50, -2, 2);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    EXPECT_EQ(w.apply_point(p.row(i).transpose()), Vec3(p.row(i).transpose())) << "point " << i;
    EXPECT_TRUE(w.jacobian_point(p.row(i).transpose()).isIdentity(0.0)) << "point " << i;
    EXPECT_EQ(*w.inverse_point(p.row(i).transpose()), Vec3(p.row(i).transpose())) << "point " << i;
  }
}

TEST(BendTest, matches_barr_closed_form_for_all_axis_pairs) {
  const PointMatrix p = random_points(100, -1, 1);
  for (Axis axis : {Axis::x, Axis::y, Axis::z})
    for (Axis toward : {Axis::x, Axis::y, Axis::z}) {
      if (axis == toward) continue;
      const Bend b(bend_options(axis, toward, 0.9, {-0.6, 0.7}));
      for (Eigen::Index i = 0; i < p.rows(); ++i) {
        const Vec3 q = p.row(i).transpose();
        const Vec3 expected =
            barr_bend_direct(q, static_cast<int>(axis), static_cast<int>(toward), 0.9, -0.6, 0.7);
        EXPECT_LE((b.apply(q) - expected).norm(), kClosedFormTolerance * 10)
            << "point " << i << " axis " << axis_name(axis) << " toward " << axis_name(toward);
      }
    }
}

TEST(BendTest, axis_points_land_on_the_circle_of_curvature) {
  const double k = 1.5;
  const Bend b(bend_options(Axis::z, Axis::x, k, {-1, 1}));
  for (double y : {-1.0, -0.3, 0.0, 0.4, 1.0}) {
    const Vec3 q = b.apply(Vec3(0, 0, y));  // (x, y, z) = (toward, third, axis)
    const Vec3 centre(1 / k, 0, 0);
    EXPECT_NEAR((q - centre).norm(), 1 / k, 1e-14) << "y " << y;
    EXPECT_NEAR(std::atan2(q.z(), 1 / k - q.x()), k * y, 1e-14) << "y " << y;
  }
}

TEST(BendTest, tiny_rate_tends_to_identity_without_cancellation) {
  const Bend b(bend_options(Axis::z, Axis::x, 1e-12, {-1, 1}));
  const Vec3 p(0.3, -0.4, 0.8);
  EXPECT_LE((b.apply(p) - p).norm(), 1e-11);
}

TEST(BendTest, jacobian_normals_inverse_and_determinant) {
  const double k = 0.7;
  const MapWarp<Bend> w(Bend(bend_options(Axis::z, Axis::x, k, {-1.2, 1.0})));
  const PointMatrix p = random_points(300, -1.3, 1.3);  // k·x ≤ 0.91 < 1: no fold
  expect_jacobian_matches_differences(w, p);
  expect_normals_match_differences(w, p);
  expect_inverse_round_trip(w, p);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const Vec3 pt = p.row(i).transpose();
    const double expected = (pt.z() >= -1.2 && pt.z() <= 1.0) ? 1 - k * pt.x() : 1.0;
    EXPECT_NEAR(w.jacobian_point(pt).determinant(), expected, 1e-12) << "point " << i;
    EXPECT_GT(w.jacobian_point(pt).determinant(), 0.0) << "point " << i;
  }
}

TEST(BendTest, negative_rate_bends_the_other_way_and_inverts) {
  const MapWarp<Bend> w(Bend(bend_options(Axis::y, Axis::z, -0.8, {-1.0, 1.0})));
  const PointMatrix p = random_points(200, -1.1, 1.1);
  expect_inverse_round_trip(w, p);
  EXPECT_LT(w.apply_point(Vec3(0, 1, 0)).z(), 0.0);
}

TEST(BendTest, continuous_at_range_ends) {
  const Bend b(bend_options(Axis::z, Axis::x, 1.1, {-0.5, 0.9}));
  for (double end : {-0.5, 0.9}) {
    const Vec3 below(0.2, 0.3, end - 1e-10), above(0.2, 0.3, end + 1e-10);
    EXPECT_LE((b.apply(below) - b.apply(above)).norm(), 1e-9) << "end " << end;
  }
}

TEST(BendTest, fold_is_reported_and_has_no_preimage) {
  const MapWarp<Bend> w(Bend(bend_options(Axis::z, Axis::x, 1.0, {-1, 1})));
  const double pts[6] = {0.5, 0, 0.2, 1.5, 0, 0.2};  // k·x = 0.5 (fine), 1.5 (folded)
  const DomainReport r = w.check_domain(points_view(pts, 2));
  EXPECT_EQ(r.folded, 1u);
  EXPECT_EQ(r.first, 1u);
  EXPECT_EQ(r.invalid, 0u);
  // The image of a folded point: the inverse never answers with the folded point itself; what it
  // answers (here a point of the straight extension below the range) lies where the bend is
  // valid and maps back onto the image.
  const Vec3 image = w.apply_point(Vec3(1.5, 0, 0.2));
  const std::optional<Vec3> pre = w.inverse_point(image);
  if (pre) {
    EXPECT_LE((w.apply_point(*pre) - image).norm(), 1e-12);
    EXPECT_TRUE(pre->z() < -1 || pre->z() > 1 || 1 - pre->x() > 0) << pre->transpose();
  }
}

TEST(BendTest, scale_invariant) {
  // Scaling the object by s and the rate by 1/s scales the result by s.
  for (double s : {1e-6, 1e6}) {
    const Bend unit(bend_options(Axis::z, Axis::x, 0.9, {-1, 1}));
    const Bend scaled(bend_options(Axis::z, Axis::x, 0.9 / s, {-s, s}));
    const Vec3 p(0.3, -0.2, 0.7);
    EXPECT_LE((scaled.apply(s * p) / s - unit.apply(p)).norm(), 1e-13) << "scale " << s;
  }
}

TEST(BendTest, rejects_toward_equal_to_axis) {
  EXPECT_THROW(Bend(bend_options(Axis::z, Axis::z, 1.0)), std::invalid_argument);
  EXPECT_THROW(Bend(bend_options(Axis::z, Axis::x, 1.0, {1, -1})), std::invalid_argument);
}

}  // namespace
}  // namespace warpkit
