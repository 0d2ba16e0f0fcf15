#include "warpkit/core/geometry.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace warpkit {
namespace {

// det(J)·J⁻ᵀ through the LU inverse vs the cross products: rounding of a few operations.
constexpr double kCofactorTolerance = 1e-13;

bool same_bits(const Vec3& a, const Vec3& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0;
}

TEST(GeometryTest, cofactor_is_det_times_inverse_transpose) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 100; ++k) {
    Mat3 j;
    for (int i = 0; i < 9; ++i) j.data()[i] = u(rng);
    if (std::abs(j.determinant()) < 1e-3) continue;
    const Mat3 expected = j.determinant() * j.inverse().transpose();
    const Mat3 c = cofactor(j);
    for (int i = 0; i < 9; ++i)
      EXPECT_NEAR(c.data()[i], expected.data()[i], kCofactorTolerance * (1 + expected.norm()))
          << "matrix " << k << " entry " << i;
  }
}

TEST(GeometryTest, transform_normal_follows_the_cofactor_rule_and_is_unit) {
  Mat3 j;
  j << 2, 0.5, 0, 0, 1, 0.25, 0.1, 0, 3;
  const Vec3 n = Vec3(1, 2, -0.5).normalized();
  const Vec3 expected = (j.determinant() * j.inverse().transpose() * n).normalized();
  const Vec3 t = transform_normal(j, n);
  EXPECT_NEAR((t - expected).norm(), 0.0, kCofactorTolerance);
  EXPECT_NEAR(t.norm(), 1.0, 1e-15);
}

TEST(GeometryTest, transform_normal_keeps_the_bits_under_the_identity) {
  // Not normalised on purpose: the identity returns n as it is.
  const Vec3 n(3.0, 1e-300, -4.0);
  EXPECT_TRUE(same_bits(transform_normal(Mat3::Identity(), n), n));
  const Vec3 zero = Vec3::Zero();
  EXPECT_TRUE(same_bits(transform_normal(Mat3::Identity(), zero), zero));
}

TEST(GeometryTest, transform_normal_renormalises_away_from_the_identity) {
  const Mat3 j = 2.0 * Mat3::Identity();  // cof(J) = 4·I: the direction is kept, the length is 1
  const Vec3 t = transform_normal(j, Vec3(3.0, 0.0, -4.0));
  EXPECT_EQ(t, Vec3(0.6, 0.0, -0.8));
}

TEST(GeometryTest, transform_normal_is_zero_where_there_is_no_direction) {
  // J flattens z: cof(J) = diag(0, 0, 1) maps an x normal to the zero vector.
  const Mat3 flat = Eigen::Vector3d(1, 1, 0).asDiagonal();
  EXPECT_EQ(transform_normal(flat, Vec3::UnitX()), Vec3::Zero());
  EXPECT_EQ(transform_normal(flat, Vec3::UnitZ()), Vec3::UnitZ());
  // A zero normal.
  EXPECT_EQ(transform_normal(flat + Mat3::Identity(), Vec3::Zero()), Vec3::Zero());
  // cof(J)·n overflows to infinity: no finite direction.
  const Mat3 huge = 1e200 * Mat3::Identity();
  EXPECT_EQ(transform_normal(huge, Vec3(1, 1, 1)), Vec3::Zero());
  // A NaN in J (quiet: no floating-point trap).
  Mat3 nan = Mat3::Identity();
  nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(transform_normal(nan, Vec3::UnitX()), Vec3::Zero());
}

TEST(GeometryTest, bounding_box_diagonal_of_points) {
  const std::vector<Vec3> points = {Vec3(1, 2, 3), Vec3(-2, 2, 7), Vec3(1, -10, 3)};
  const double expected = std::sqrt(3.0 * 3.0 + 12.0 * 12.0 + 4.0 * 4.0);  // 13
  EXPECT_EQ(bounding_box_diagonal(points), expected);
  PointMatrix m(3, 3);
  for (int i = 0; i < 3; ++i) m.row(i) = points[static_cast<std::size_t>(i)].transpose();
  EXPECT_EQ(bounding_box_diagonal(ConstPointsView(m.data(), 3, 3)), expected);
  EXPECT_EQ(bounding_box_diagonal(std::vector<Vec3>{}), 0.0);
  EXPECT_EQ(bounding_box_diagonal(ConstPointsView(nullptr, 0, 3)), 0.0);
}

TEST(GeometryTest, control_point_scale_is_one_for_a_single_point) {
  EXPECT_EQ(control_point_scale({Vec3(5, 5, 5)}), 1.0);
  EXPECT_EQ(control_point_scale({Vec3(5, 5, 5), Vec3(5, 5, 5)}), 1.0);
  EXPECT_EQ(control_point_scale({Vec3(0, 0, 0), Vec3(0, 3e-7, 4e-7)}), 5e-7);
}

}  // namespace
}  // namespace warpkit
