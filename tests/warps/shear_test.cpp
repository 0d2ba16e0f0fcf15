#include "warpkit/warps/shear.h"

#include <gtest/gtest.h>

#include "support/warp_checks.h"

namespace warpkit {
namespace {

Shear::Options shear_options(Axis axis, Axis direction, double rate, AxisRange range = {}) {
  Shear::Options o;
  o.axis = axis;
  o.direction = direction;
  o.rate = rate;
  o.range = range;
  o.origin = Vec3(0.1, 0.2, -0.3);
  return o;
}

TEST(ShearTest, moves_direction_by_rate_times_clamped_axis) {
  const Shear s(shear_options(Axis::z, Axis::x, 0.5, {-1, 1}));
  // a = z − origin.z = 0.8 − (−0.3) = 1.1 → clamped to 1.
  const Vec3 q = s.apply(Vec3(2, 3, 0.8));
  EXPECT_EQ(q, Vec3(2.5, 3, 0.8));
  EXPECT_EQ(s.apply(Vec3(2, 3, -0.3)), Vec3(2, 3, -0.3));
}

TEST(ShearTest, identity_when_rate_is_zero) {
  const Shear s(shear_options(Axis::y, Axis::z, 0.0));
  const PointMatrix p = test::random_points(30, -2, 2);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    EXPECT_EQ(s.apply(p.row(i).transpose()), Vec3(p.row(i).transpose())) << "point " << i;
}

TEST(ShearTest, jacobian_normals_inverse_and_unit_determinant) {
  for (Axis axis : {Axis::x, Axis::y, Axis::z})
    for (Axis dir : {Axis::x, Axis::y, Axis::z}) {
      if (axis == dir) continue;
      const MapWarp<Shear> w(Shear(shear_options(axis, dir, 0.7, {-0.5, 1.0})));
      const PointMatrix p = test::random_points(100, -2, 2);
      test::expect_jacobian_matches_differences(w, p);
      test::expect_normals_match_differences(w, p);
      test::expect_inverse_round_trip(w, p);
      EXPECT_NEAR(w.jacobian_point(Vec3(0.1, 0.2, 0.3)).determinant(), 1.0, 1e-15);
    }
}

TEST(ShearTest, rejects_direction_equal_to_axis) {
  EXPECT_THROW(Shear(shear_options(Axis::x, Axis::x, 1.0)), std::invalid_argument);
}

}  // namespace
}  // namespace warpkit
