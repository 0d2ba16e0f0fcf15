#include "warpkit/warps/surface.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace warpkit {
namespace {

constexpr double kTol = 1e-12;  // closed forms on unit-size data

double smooth(double x) { return x < 1 ? (1 - x * x) * (1 - x * x) : 0.0; }

// Bilinear patch over [−1, 1]² in the plane z = 0: u along x, v along y, normal +z.
std::vector<Vec3> square() {
  return {Vec3(-1, -1, 0), Vec3(-1, 1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0)};
}

TEST(SurfaceWarpTest, translation_far_points_and_points_on_the_surface) {
  const Vec3 t(0.1, 0.2, 0.3);
  std::vector<Vec3> moved = square();
  for (Vec3& q : moved) q += t;
  SurfaceOptions o;
  o.radius = 0.5;
  const SurfaceDeformer d(Surface::bspline(1, 1, 2, 2, square()),
                          Surface::bspline(1, 1, 2, 2, moved), o);
  EXPECT_EQ(d.apply_point(Vec3(0, 0, 0.6)), Vec3(0, 0, 0.6));
  EXPECT_LT((d.apply_point(Vec3(0.3, -0.2, 0)) - Vec3(0.3, -0.2, 0) - t).norm(), kTol);
  const Vec3 p(0.2, 0.4, -0.25);
  EXPECT_LT((d.apply_point(p) - (p + smooth(0.5) * t)).norm(), kTol);
}

TEST(SurfaceWarpTest, normal_of_R_is_turned_onto_the_normal_of_W) {
  const double alpha = 0.4;
  const Eigen::AngleAxisd rx(alpha, Vec3::UnitX());
  std::vector<Vec3> turned = square();
  for (Vec3& q : turned) q = rx * q;
  SurfaceOptions o;
  o.radius = 1.0;
  o.scale = 1.5;
  const SurfaceDeformer d(Surface::bspline(1, 1, 2, 2, square()),
                          Surface::bspline(1, 1, 2, 2, turned), o);
  const Vec3 p(0.2, 0.3, 0.1), rp(0.2, 0.3, 0);
  const double f = smooth(0.1);
  const Vec3 expected = rp + f * (rx * rp - rp) +
                        Eigen::AngleAxisd(alpha * f, Vec3::UnitX()) * ((1 + 0.5 * f) * (p - rp));
  EXPECT_LT((d.apply_point(p) - expected).norm(), kTol);
}

TEST(SurfaceWarpTest, bind_once_deform_many) {
  SurfaceOptions o;
  o.radius = 1.0;
  SurfaceDeformer d(Surface::bezier(2, 2, square()), Surface::bezier(2, 2, square()), o);
  const Vec3 p(0.1, 0.1, 0.2);
  const SurfaceBinding b = d.bind(ConstPointsView(p.data(), 1, 3));
  std::vector<Vec3> up = square();
  for (Vec3& q : up) q.z() += 1;
  d.set_deformed(Surface::bezier(2, 2, up));
  Vec3 q;
  d.deform(b, PointsView(q.data(), 1, 3));
  EXPECT_LT((q - (p + smooth(0.2) * Vec3(0, 0, 1))).norm(), kTol);
}

}  // namespace
}  // namespace warpkit
