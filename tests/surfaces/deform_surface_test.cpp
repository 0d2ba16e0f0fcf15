#include "warpkit/surfaces/deform_surface.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "warpkit/core/rig.h"
#include "warpkit/warps/barr.h"
#include "warpkit/warps/shear.h"

namespace warpkit {
namespace {

constexpr double kRoundoff = 1e-12;  // a least-squares solve on unit-size data, cond ≈ 10
constexpr double kNormalDifference =
    1e-6;  // central differences with h = 1e-5: O(h²) plus rounding/h

/// The 6×6 bicubic "plane-ish" patch of docs/representations.md: x, z ∈ [−1, 1], small bumps in y.
Surface plane_patch(bool rational) {
  std::vector<Vec3> points;
  std::vector<double> weights;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      const double x = -1 + 0.4 * i, z = -1 + 0.4 * j;
      points.emplace_back(x, 0.1 * std::sin(3 * x) * std::cos(2 * z), z);
      weights.push_back(1 + 0.5 * std::sin(i + 2.0 * j));
    }
  return Surface::bspline(3, 3, 6, 6, points, {}, {}, rational ? weights : std::vector<double>{});
}

Surface bezier_patch() {
  std::vector<Vec3> points;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) points.emplace_back(i / 3.0, 0.2 * (i % 2), j / 2.0);
  return Surface::bezier(4, 3, points, {1, 2, 1, 1, 0.5, 1, 1, 1, 2, 1, 1, 1});
}

std::shared_ptr<const Warp> bend(double rate) {
  Bend::Options o;
  o.axis = Axis::z;
  o.toward = Axis::x;
  o.rate = rate;
  return std::make_shared<MapWarp<Bend>>(Bend(o));
}

std::shared_ptr<const Warp> twist(double rate) {
  Twist::Options o;
  o.axis = Axis::z;
  o.rate = rate;
  return std::make_shared<MapWarp<Twist>>(Twist(o));
}

/// The independent reference: D(S(u, v)) one point at a time.
Vec3 exact(const Warp& warp, const Surface& s, double u, double v) {
  return warp.apply_point(s.point(u, v));
}

TEST(DeformSurfaceTest, control_warps_the_control_net_exactly) {
  const auto warp = bend(0.8);
  for (const Surface& s : {plane_patch(false), plane_patch(true), bezier_patch()}) {
    SurfaceDeformOptions o;
    o.mode = SurfaceMode::control;
    const SurfaceDeformResult r = deform_surface(s, *warp, o);
    ASSERT_TRUE(r.surface);
    EXPECT_EQ(r.surface->type(), s.type());
    EXPECT_EQ(r.surface->weights(), s.weights());
    EXPECT_EQ(r.surface->knots_u(), s.knots_u());
    EXPECT_EQ(r.surface->knots_v(), s.knots_v());
    ASSERT_EQ(r.surface->points().size(), s.points().size());
    for (std::size_t i = 0; i < s.points().size(); ++i)
      EXPECT_EQ(r.surface->points()[i], warp->apply_point(s.points()[i])) << "control point " << i;
    EXPECT_EQ(r.stats.control_points, s.points().size());
  }
}

TEST(DeformSurfaceTest, exact_vertices_are_the_warped_surface_at_their_uv) {
  const auto warp = twist(1.2);
  for (const Surface& s : {plane_patch(false), plane_patch(true), bezier_patch()}) {
    const TriangleMesh m = tessellate_warped(s, *warp, 5);
    ASSERT_EQ(m.uvs.rows(), m.positions.rows());
    for (Eigen::Index k = 0; k < m.positions.rows(); ++k) {
      const Vec3 p = m.positions.row(k).transpose();
      EXPECT_EQ(p, exact(*warp, s, m.uvs(k, 0), m.uvs(k, 1))) << "vertex " << k;
    }
  }
}

TEST(DeformSurfaceTest, exact_normals_match_differences_of_the_warped_surface) {
  const auto warp = bend(0.7);
  const double h = 1e-5;
  for (const Surface& s : {plane_patch(false), plane_patch(true)}) {
    const TriangleMesh m = tessellate_warped(s, *warp, 4);
    for (Eigen::Index k = 0; k < m.positions.rows(); ++k) {
      const double u = m.uvs(k, 0), v = m.uvs(k, 1);
      if (u < h || u > 1 - h || v < h || v > 1 - h)
        continue;  // central differences need both sides
      const Vec3 du = (exact(*warp, s, u + h, v) - exact(*warp, s, u - h, v)) / (2 * h);
      const Vec3 dv = (exact(*warp, s, u, v + h) - exact(*warp, s, u, v - h)) / (2 * h);
      const Vec3 expected = du.cross(dv).normalized();
      EXPECT_LT((m.normals.row(k).transpose() - expected).norm(), kNormalDifference)
          << "vertex " << k;
    }
  }
}

TEST(DeformSurfaceTest, tessellation_is_a_crack_free_grid_oriented_like_the_normals) {
  const Surface s = plane_patch(false);  // 3 × 3 patches
  const int n = 4;
  const TriangleMesh m = tessellate(s, n);
  const std::size_t side = 3 * n + 1;
  EXPECT_EQ(m.vertex_count(), side * side);
  EXPECT_EQ(m.triangles.size(), 2 * (side - 1) * (side - 1));
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    for (int e = 0; e < 3; ++e) ++edges[std::minmax(tri[e], tri[(e + 1) % 3])];
    const Vec3 a = m.positions.row(tri[0]).transpose(), b = m.positions.row(tri[1]).transpose(),
               c = m.positions.row(tri[2]).transpose();
    const Vec3 face = (b - a).cross(c - a);
    for (std::uint32_t v : tri)
      EXPECT_GT(face.dot(m.normals.row(v).transpose()), 0) << "triangle " << t;
  }
  std::size_t boundary = 0;
  for (const auto& [edge, count] : edges) {
    EXPECT_LE(count, 2) << "edge " << edge.first << "-" << edge.second;
    boundary += count == 1;
  }
  EXPECT_EQ(boundary, 4 * (side - 1));  // only the patch's outline: patch borders are shared
}

TEST(DeformSurfaceTest, identity_rig_returns_the_input_in_control_and_refit) {
  const Rig identity;
  for (const Surface& s : {plane_patch(false), plane_patch(true), bezier_patch()}) {
    SurfaceDeformOptions o;
    o.mode = SurfaceMode::control;
    const SurfaceDeformResult c = deform_surface(s, identity, o);
    EXPECT_EQ(c.surface->points(), s.points());
    o.mode = SurfaceMode::refit;
    const SurfaceDeformResult r = deform_surface(s, identity, o);
    ASSERT_TRUE(r.surface);
    EXPECT_EQ(r.stats.refinements, 0);
    EXPECT_EQ(r.surface->type(), s.type());
    EXPECT_EQ(r.surface->knots_u(), s.knots_u());
    EXPECT_EQ(r.surface->knots_v(), s.knots_v());
    EXPECT_EQ(r.surface->weights(), s.weights());
    ASSERT_EQ(r.surface->points().size(), s.points().size());
    for (std::size_t i = 0; i < s.points().size(); ++i)
      EXPECT_LT((r.surface->points()[i] - s.points()[i]).norm(), kRoundoff)
          << "control point " << i;
  }
}

TEST(DeformSurfaceTest, refit_on_refined_knots_still_reproduces_the_input) {
  // A tolerance below rounding forces refinement to the cap: the refined space (knots halved,
  // weights by knot insertion) contains S exactly, so the fit must still be S.
  const Rig identity;
  for (const Surface& s : {plane_patch(false), plane_patch(true)}) {
    SurfaceDeformOptions o;
    o.mode = SurfaceMode::refit;
    o.relative_tolerance = 1e-300;
    o.max_control_points = 400;
    const SurfaceDeformResult r = deform_surface(s, identity, o);
    EXPECT_FALSE(r.stats.tolerance_met);
    EXPECT_EQ(r.stats.refinements, 2);  // 6 → 9 → 15 per side; 27² would pass the cap
    EXPECT_EQ(r.surface->count_u(), 15u);
    EXPECT_LE(r.stats.control_points, o.max_control_points);
    EXPECT_LT(parametric_deviation(*r.surface, s, identity, 20), kRoundoff);
  }
}

TEST(DeformSurfaceTest, refit_meets_its_tolerance_on_a_finer_grid) {
  for (const auto& warp : {bend(0.9), twist(1.5)})
    for (const Surface& s : {plane_patch(false), plane_patch(true), bezier_patch()}) {
      SurfaceDeformOptions o;
      o.mode = SurfaceMode::refit;
      o.tolerance = 1e-3;
      const SurfaceDeformResult r = deform_surface(s, *warp, o);
      ASSERT_TRUE(r.stats.tolerance_met);
      EXPECT_GT(r.stats.refinements, 0);
      EXPECT_LE(r.stats.fit_deviation, o.tolerance);
      // Independent check, one point at a time, on a grid twice as fine as the fitter's final
      // check grid (spans × check_samples intervals per side) and offset from its points.
      const std::size_t spans =
          std::max(r.surface->count_u() - static_cast<std::size_t>(r.surface->degree_u()),
                   r.surface->count_v() - static_cast<std::size_t>(r.surface->degree_v()));
      const int fine = static_cast<int>(2 * spans) * o.check_samples + 1;
      double worst = 0;
      for (int a = 0; a <= fine; ++a)
        for (int b = 0; b <= fine; ++b) {
          const double u = static_cast<double>(a) / fine, v = static_cast<double>(b) / fine;
          worst = std::max(worst, (r.surface->point(u, v) - exact(*warp, s, u, v)).norm());
        }
      // Between the fitter's check points the error may rise slightly above its grid maximum.
      constexpr double kBetweenCheckPoints = 1.1;
      EXPECT_LE(worst, kBetweenCheckPoints * o.tolerance)
          << warp->type() << " " << r.stats.refinements;
    }
}

TEST(DeformSurfaceTest, affine_warps_are_exact_in_control_mode_and_need_no_refit_refinement) {
  Shear::Options so;
  so.axis = Axis::z;
  so.direction = Axis::x;
  so.rate = 0.7;
  const MapWarp<Shear> shear{Shear(so)};
  for (const Surface& s : {plane_patch(false), plane_patch(true)}) {
    SurfaceDeformOptions o;
    o.measure_deviation = true;
    o.mode = SurfaceMode::control;  // B-splines are affinely invariant
    EXPECT_LT(deform_surface(s, shear, o).stats.max_deviation, kRoundoff);
    o.mode = SurfaceMode::refit;
    const SurfaceDeformResult r = deform_surface(s, shear, o);
    EXPECT_EQ(r.stats.refinements, 0);
    EXPECT_LT(r.stats.max_deviation, kRoundoff);
  }
}

TEST(DeformSurfaceTest,
     deviation_of_control_mode_is_positive_and_exact_mode_converges_quadratically) {
  const auto warp = bend(0.9);
  const Surface s = plane_patch(false);
  SurfaceDeformOptions o;
  o.measure_deviation = true;
  o.mode = SurfaceMode::control;
  const SurfaceDeformResult c = deform_surface(s, *warp, o);
  EXPECT_GT(c.stats.max_deviation, 1e-3);  // a bend is not affine: the control net is not enough
  EXPECT_EQ(c.stats.max_deviation, parametric_deviation(*c.surface, s, *warp, 64));
  o.mode = SurfaceMode::exact;
  o.tessellation = 4;
  const double coarse = deform_surface(s, *warp, o).stats.max_deviation;
  o.tessellation = 16;
  const double fine = deform_surface(s, *warp, o).stats.max_deviation;
  EXPECT_GT(coarse, 0);
  // Linear interpolation error is O(h²): 4× finer cells, ≈ 16× smaller error.
  EXPECT_GT(coarse / fine, 10) << coarse << " vs " << fine;
  EXPECT_LT(coarse / fine, 22) << coarse << " vs " << fine;
}

TEST(DeformSurfaceTest, refit_is_unchanged_up_to_scale) {
  // S scaled by c and the twist rate by 1/c: the warped surface scales by c, so the relative
  // tolerance must refine the same way and the deviation scale by c.
  const Surface unit = plane_patch(false);
  SurfaceDeformOptions o;
  o.mode = SurfaceMode::refit;
  o.measure_deviation = true;
  const SurfaceDeformResult reference = deform_surface(unit, *twist(1.5), o);
  for (double c : {1e-6, 1e6}) {
    std::vector<Vec3> points = unit.points();
    for (Vec3& p : points) p *= c;
    const SurfaceDeformResult r = deform_surface(unit.with_points(points), *twist(1.5 / c), o);
    EXPECT_EQ(r.stats.refinements, reference.stats.refinements) << c;
    constexpr double kRelative =
        1e-9;  // rounding of the scaled fit, far below the deviation itself
    EXPECT_NEAR(r.stats.max_deviation / c, reference.stats.max_deviation,
                kRelative * reference.stats.diagonal)
        << c;
  }
}

TEST(DeformSurfaceTest, bad_options_throw) {
  const Surface s = plane_patch(false);
  const Rig identity;
  SurfaceDeformOptions o;
  o.tessellation = 0;
  EXPECT_THROW(deform_surface(s, identity, o), std::invalid_argument);
  o = {};
  o.mode = SurfaceMode::refit;
  o.tolerance = -1;
  EXPECT_THROW(deform_surface(s, identity, o), std::invalid_argument);
  EXPECT_THROW(tessellate(s, 0), std::invalid_argument);
}

}  // namespace
}  // namespace warpkit
