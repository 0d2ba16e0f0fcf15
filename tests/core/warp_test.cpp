#include "warpkit/core/warp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "support/warp_checks.h"
#include "warpkit/warps/points.h"
#include "warpkit/warps/surface.h"
#include "warpkit/warps/wires.h"

namespace warpkit {
namespace {

// Issue 9 §8: D(D⁻¹(y)) = y to 1e-10. invert_numerically stops at 1e-12·(1 + |y|), so on
// unit-size rigs this is a margin of ~50.
constexpr double kInverseResidual = 1e-10;

/// y = D(x) at points x near the reference, then D(D⁻¹(y)) = y with a preimage everywhere.
void expect_inverse_round_trip(const Warp& d, const std::vector<Vec3>& near, const char* label) {
  PointMatrix x(static_cast<Eigen::Index>(near.size()), 3);
  for (std::size_t i = 0; i < near.size(); ++i)
    x.row(static_cast<Eigen::Index>(i)) = near[i].transpose();
  PointMatrix y(x.rows(), 3), back(x.rows(), 3), again(x.rows(), 3);
  d.apply(test::view(x), PointsView(y.data(), y.rows(), 3));
  std::vector<std::uint8_t> ok(near.size());
  invert_numerically(d, test::view(y), PointsView(back.data(), back.rows(), 3), ok.data());
  d.apply(test::view(back), PointsView(again.data(), again.rows(), 3));
  int moved = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    ASSERT_TRUE(ok[static_cast<std::size_t>(i)]) << label << ": no preimage for point " << i;
    EXPECT_LE((again.row(i) - y.row(i)).norm(), kInverseResidual) << label << ": point " << i;
    moved += (y.row(i) - x.row(i)).norm() > 1e-3;
  }
  EXPECT_GE(moved, static_cast<int>(near.size()) / 4) << label << ": the rig must move points";
}

std::vector<Vec3> random_near(const std::vector<Vec3>& centres, double spread, unsigned seed,
                              int per_centre = 20) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> c(-1, 1);
  std::vector<Vec3> out;
  for (const Vec3& q : centres)
    for (int i = 0; i < per_centre; ++i) out.push_back(q + spread * Vec3(c(rng), c(rng), c(rng)));
  return out;
}

TEST(InvertNumericallyTest, wires_points_and_surface_round_trip) {
  {
    const std::vector<Vec3> r = {Vec3(0, 0, 0), Vec3(0.5, 0.3, 0), Vec3(1, -0.2, 0.1),
                                 Vec3(1.5, 0, 0)};
    std::vector<Vec3> w = r;
    for (Vec3& q : w) q += Vec3(0, 0.1, 0.15);
    w[2] += Vec3(0.05, 0, 0);
    Wire wire{Curve::bspline(3, r), Curve::bspline(3, w), {}};
    wire.options.radius = 0.6;
    wire.options.scale = 1.2;
    expect_inverse_round_trip(WireDeformer({wire}), random_near(r, 0.4, 1), "wires");
  }
  {
    const std::vector<Vec3> r = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0.3)};
    const std::vector<Vec3> w = {Vec3(0.1, 0, 0.1), Vec3(1, 0.15, 0), Vec3(0, 0.9, 0.4)};
    PointsOptions o;
    o.radius = {0.8};
    o.mode = PointsMode::blend;
    expect_inverse_round_trip(PointDeformer(r, w, o), random_near(r, 0.5, 2), "points");
  }
  {
    std::vector<Vec3> r, w;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        r.emplace_back(i / 3.0, j / 3.0, 0.1 * std::sin(i + 2.0 * j));
        w.push_back(r.back() + Vec3(0.02 * j, 0, 0.1 + 0.03 * i));
      }
    SurfaceOptions o;
    o.radius = 0.5;
    const SurfaceDeformer d(Surface::bspline(3, 3, 4, 4, r), Surface::bspline(3, 3, 4, 4, w), o);
    expect_inverse_round_trip(d, random_near({Vec3(0.5, 0.5, 0), Vec3(0.2, 0.8, 0)}, 0.3, 3, 40),
                              "surface");
  }
}

TEST(InvertNumericallyTest, closest_mode_points_leave_a_gap_without_preimage) {
  // R_0 = 0 moves by −0.3 x, R_1 = (1, 0, 0) by +0.3 x; on the bisector x = ½ (F = 0.5625) the map
  // jumps from x' = 0.331 to 0.669: points in between have no preimage.
  PointsOptions o;
  o.radius = {1.0};
  o.mode = PointsMode::closest;
  const PointDeformer d({Vec3(0, 0, 0), Vec3(1, 0, 0)}, {Vec3(-0.3, 0, 0), Vec3(1.3, 0, 0)}, o);
  const double f = std::pow(1 - 0.25, 2);
  EXPECT_NEAR(d.apply_point(Vec3(0.5 - 1e-12, 0, 0)).x(), 0.5 - 0.3 * f, 1e-9);
  EXPECT_NEAR(d.apply_point(Vec3(0.5 + 1e-12, 0, 0)).x(), 0.5 + 0.3 * f, 1e-9);
  const std::vector<Vec3> gap = {Vec3(0.5, 0, 0), Vec3(0.4, 0, 0), Vec3(0.6, 0, 0),
                                 Vec3(0.45, 0.02, -0.01)};
  PointMatrix y(static_cast<Eigen::Index>(gap.size()), 3), x(y.rows(), 3);
  for (std::size_t i = 0; i < gap.size(); ++i)
    y.row(static_cast<Eigen::Index>(i)) = gap[i].transpose();
  std::vector<std::uint8_t> ok(gap.size(), 1);
  invert_numerically(d, test::view(y), PointsView(x.data(), x.rows(), 3), ok.data());
  for (std::size_t i = 0; i < gap.size(); ++i) {
    EXPECT_EQ(ok[i], 0) << "gap point " << i;
    EXPECT_TRUE(x.row(static_cast<Eigen::Index>(i)).array().isNaN().all()) << "gap point " << i;
  }
  // Either side of the gap has its preimage.
  const std::vector<Vec3> sides = {Vec3(0.2, 0, 0), Vec3(0.8, 0.05, 0)};
  for (std::size_t i = 0; i < sides.size(); ++i) {
    const std::optional<Vec3> q = d.inverse_point(sides[i]);
    ASSERT_TRUE(q) << "side point " << i;
    EXPECT_LE((d.apply_point(*q) - sides[i]).norm(), kInverseResidual) << "side point " << i;
  }
}

}  // namespace
}  // namespace warpkit
