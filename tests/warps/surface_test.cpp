#include "warpkit/warps/surface.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "support/jacobian_checks.h"
#include "support/nurbs_sphere.h"
#include "warpkit/mesh/primitives.h"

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

// ---- Exact Jacobians (issue 9 §6) ----

Surface wavy(bool rational, unsigned seed, double amplitude) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> c(-1, 1), w(0.6, 1.8);
  std::vector<Vec3> pts;
  std::vector<double> weights;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      pts.emplace_back(0.5 * i + amplitude * c(rng), 0.5 * j + amplitude * c(rng),
                       0.2 * c(rng) + amplitude * c(rng));
      weights.push_back(w(rng));
    }
  return Surface::bspline(3, 3, 5, 5, pts, {}, {}, rational ? weights : std::vector<double>{});
}

TEST(SurfaceJacobianTest, matches_differences_inside_and_beyond_the_boundary) {
  double worst = 0;
  for (bool rational : {false, true}) {
    const Surface R = wavy(rational, 3, 0.0);
    std::vector<Vec3> moved = R.points();
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> c(-1, 1), uv(0, 1);
    for (Vec3& q : moved) q += 0.15 * Vec3(c(rng), c(rng), c(rng));
    const Surface W = R.with_points(moved);
    std::vector<Vec3> pts;
    for (int i = 0; i < 40; ++i) {
      const double u = uv(rng), v = uv(rng);
      pts.push_back(R.point(u, v) + 0.36 * uv(rng) * Vec3(c(rng), c(rng), c(rng)).normalized());
    }
    // Beyond the edges and corners: boundary minima, a parameter (or both) held.
    for (int i = 0; i < 16; ++i) {
      const double t = uv(rng);
      const Vec3 edge[4] = {R.point(0, t), R.point(1, t), R.point(t, 0), R.point(t, 1)};
      const Vec3 out[4] = {Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 1, 0)};
      pts.push_back(edge[i % 4] + 0.2 * out[i % 4] + 0.1 * Vec3(0, 0, c(rng)));
    }
    pts.push_back(R.point(0, 0) + Vec3(-0.1, -0.15, 0.05));
    pts.push_back(R.point(1, 1) + Vec3(0.12, 0.1, -0.05));
    // Every rotation, every falloff (not every pair: each case binds ~40 probes per point).
    const std::pair<Falloff, double> cases[] = {{Falloff::smooth, 0.0},
                                                {Falloff::smooth, 0.5},
                                                {Falloff::smooth, 1.0},
                                                {Falloff::smoothstep, 1.0},
                                                {Falloff::wyvill, 0.5}};
    for (const auto& [falloff, rotation] : cases) {
      SurfaceOptions o;
      o.radius = 0.4;
      o.scale = 1.6;
      o.rotation = rotation;
      o.falloff = falloff;
      const SurfaceDeformer d(R, W, o);
      const std::string label = std::string(rational ? "rational " : "") + falloff_name(falloff) +
                                " rotation " + std::to_string(rotation);
      EXPECT_GE(test::expect_jacobians_match(d, pts, label, &worst),
                static_cast<int>(pts.size()) / 2)
          << label;
    }
    // Some of the boundary points are held in one parameter, the corner ones in both.
    const SurfaceDeformer d(R, W, SurfaceOptions{0.4, 1.6, 1.0, Falloff::smooth});
    const Binding b =
        d.bind(ConstPointsView(pts[0].data(), static_cast<Eigen::Index>(pts.size()), 3));
    int one = 0, two = 0;
    for (const Influence& inf : b.influences) {
      one += inf.held == Influence::held_u || inf.held == Influence::held_v;
      two += inf.held == (Influence::held_u | Influence::held_v);
    }
    EXPECT_GE(one, 10);
    EXPECT_GE(two, 2);
  }
  std::cout << "[ worst relative Jacobian error " << worst << " ]\n";
}

// Normals of a sphere mesh deformed by a sphere-shaped surface warp: cof(J)·n with the exact J
// against the same rule with the Richardson oracle's J. Before the closest-point polish and the
// closed form, these were off by up to 3.6e-4 rad (issue 9 §6).
constexpr double kNormalAngleTolerance = 1e-6;  // rad, issue 9 §6

TEST(SurfaceJacobianTest, sphere_mesh_normals_match_an_independent_reference) {
  const Surface R = test::nurbs_sphere(Vec3::Zero(), 1.0);
  // W: a smooth (affine) image of R, so W stays G¹ across the patch seams, plus a bulge.
  std::vector<Vec3> moved = R.points();
  Mat3 a;
  a << 1.2, 0.1, 0, 0, 0.9, 0.15, 0.05, 0, 1.1;
  for (Vec3& q : moved) q = a * q + Vec3(0.05, 0, -0.03);
  const Surface W = R.with_points(moved);
  SurfaceOptions o;
  o.radius = 0.5;
  o.scale = 1.3;
  o.rotation = 1.0;
  const SurfaceDeformer d(R, W, o);
  SphereOptions so;
  so.radius = 1.2;
  so.rings = 16;
  so.segments = 32;
  so.axis = Axis::x;  // the mesh's poles away from the NURBS sphere's degenerate poles
  const TriangleMesh mesh = uv_sphere(so);
  const Eigen::Index n = mesh.positions.rows();
  std::vector<Mat3> j(static_cast<std::size_t>(n));
  d.jacobian(ConstPointsView(mesh.positions.data(), n, 3), j.data());
  int checked = 0;
  double worst = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 p = mesh.positions.row(i).transpose();
    if (std::abs(p.z()) > 0.98 * so.radius) continue;  // S_v → 0 at R's poles
    const double h = test::richardson_step(d, p);
    if (!test::stencil_break(d, p, h).empty()) continue;
    ++checked;
    const Vec3 normal = mesh.normals.row(i).transpose();
    auto cofactor_normal = [&](const Mat3& m) {
      return (m.determinant() * m.inverse().transpose() * normal).normalized();
    };
    const Vec3 exact = cofactor_normal(j[static_cast<std::size_t>(i)]);
    const Vec3 reference = cofactor_normal(test::richardson_jacobian(d, p, h));
    const double angle = std::atan2(exact.cross(reference).norm(), exact.dot(reference));
    worst = std::max(worst, angle);
    EXPECT_LE(angle, kNormalAngleTolerance) << "vertex " << i << " = " << p.transpose();
  }
  EXPECT_GE(checked, static_cast<int>(n) / 2);
  std::cout << "[ worst normal angle " << worst << " rad over " << checked << " vertices ]\n";
}

}  // namespace
}  // namespace warpkit
