#include "warpkit/render/rig_overlay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "warpkit/io/rig.h"
#include "warpkit/mesh/primitives.h"
#include "warpkit/warps/points.h"
#include "warpkit/warps/wires.h"

namespace warpkit::render {
namespace {

// Samples are Curve::point evaluated at the same parameters: only rounding differs.
constexpr double kSampleTolerance = 1e-14;

const char* const kRig = R"({"deformers": [
  {"type": "twist", "axis": "y", "rate": 0.3},
  {"type": "wires", "wires": [
    {"reference": {"type": "bspline", "degree": 3, "points": [[-1, 1.1, 0], [-0.4, 1.2, 0], [0.4, 1.2, 0], [1, 1.1, 0]]},
     "deformed":  {"type": "bspline", "degree": 3, "points": [[-1, 1.1, 0], [-0.4, 1.8, 0], [0.4, 1.8, 0], [1, 1.1, 0]]},
     "radius": 0.5},
    {"reference": {"type": "polyline", "points": [[0, -1.1, -1], [0, -1.1, 0], [0, -1.1, 1]]},
     "deformed":  {"type": "polyline", "points": [[0, -1.3, -1], [0, -1.4, 0], [0, -1.3, 1]]},
     "radius": 0.4}]},
  {"type": "points", "reference": [[1.1, 0, 0], [0, 0, 1.1]], "deformed": [[1.5, 0, 0], [0, 0, 1.4]],
   "radius": [0.6, 0.3]}
]})";

bool same_colour(const Colour& a, const Colour& b) {
  return a.r == b.r && a.g == b.g && a.b == b.b;
}

TEST(RigOverlayTest, sample_curve_follows_the_curve_span_by_span) {
  const Curve curve = Curve::bspline(
      3, {Vec3(0, 0, 0), Vec3(1, 2, 0), Vec3(2, -1, 1), Vec3(3, 0, 0), Vec3(4, 1, 2)});
  const int n = 9;
  const PointMatrix samples = sample_curve(curve, n);
  const std::size_t spans = curve.spans().size();
  ASSERT_EQ(samples.rows(), static_cast<Eigen::Index>(spans * (n - 1) + 1));
  for (std::size_t s = 0; s < spans; ++s)
    for (int i = 0; i < n; ++i) {
      if (i == n - 1 && s + 1 < spans) continue;  // shared with the next span's first sample
      const BezierSpan& span = curve.spans()[s];
      const Vec3 expected = curve.point(span.begin + (span.end - span.begin) * i / (n - 1));
      const Eigen::Index row = static_cast<Eigen::Index>(s * (n - 1) + i);
      EXPECT_LT((samples.row(row).transpose() - expected).norm(), kSampleTolerance)
          << "sample " << row;
    }
  EXPECT_THROW(sample_curve(curve, 1), std::invalid_argument);
}

TEST(RigOverlayTest, polyline_is_sampled_at_its_vertices_and_closes) {
  const std::vector<Vec3> square = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  const PointMatrix open = sample_curve(Curve::polyline(square), 16);
  ASSERT_EQ(open.rows(), 4);
  for (Eigen::Index i = 0; i < 4; ++i)
    EXPECT_EQ(open.row(i).transpose(), square[static_cast<std::size_t>(i)]) << "vertex " << i;
  const PointMatrix closed = sample_curve(Curve::polyline(square, true), 16);
  ASSERT_EQ(closed.rows(), 5);
  EXPECT_EQ(closed.row(4).transpose(), square[0]);
}

TEST(RigOverlayTest, every_local_deformer_is_drawn_reference_grey_deformed_orange) {
  const Rig rig = parse_rig(kRig, "rig.json");
  Scene scene;
  add_rig_overlay(rig, {}, scene);
  // Two wires: reference and deformed curves; two points: a joining segment each.
  ASSERT_EQ(scene.polylines.size(), 2u + 2u + 2u);
  ASSERT_EQ(scene.points.size(), 2u);
  EXPECT_TRUE(scene.influences.empty());
  const auto* wires = dynamic_cast<const WireDeformer*>(&rig.warp(1));
  ASSERT_NE(wires, nullptr);
  // References (and point joints) first, grey; the deformed curves last, orange, on top.
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_TRUE(same_colour(scene.polylines[i].colour, palette::reference)) << "polyline " << i;
  for (std::size_t i = 4; i < 6; ++i) {
    EXPECT_TRUE(same_colour(scene.polylines[i].colour, palette::deformed)) << "polyline " << i;
    const Curve& w = wires->wire(i - 4).deformed;
    const PointMatrix& p = scene.polylines[i].points;
    EXPECT_LT((p.row(0).transpose() - w.point(w.begin())).norm(), kSampleTolerance)
        << "polyline " << i;
    EXPECT_LT((p.row(p.rows() - 1).transpose() - w.point(w.end())).norm(), kSampleTolerance)
        << "polyline " << i;
  }
  EXPECT_TRUE(same_colour(scene.points[0].colour, palette::reference));
  EXPECT_TRUE(same_colour(scene.points[1].colour, palette::deformed));
  EXPECT_EQ(scene.points[1].points.row(0), Eigen::RowVector3d(1.5, 0, 0));
  EXPECT_EQ(scene.points[1].points.row(1), Eigen::RowVector3d(0, 0, 1.4));
}

TEST(RigOverlayTest, influence_regions_carry_each_radius) {
  const Rig rig = parse_rig(kRig, "rig.json");
  Scene scene;
  RigOverlayOptions options;
  options.influence = true;
  options.deformed = false;
  add_rig_overlay(rig, options, scene);
  ASSERT_EQ(scene.influences.size(), 4u);  // two wires, two points
  const double radii[] = {0.5, 0.4, 0.6, 0.3};
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_EQ(scene.influences[i].radius, radii[i]) << "region " << i;
  EXPECT_EQ(scene.influences[2].centerline.rows(), 1);
  // Without deformed elements nothing orange is drawn and no joining segments.
  EXPECT_EQ(scene.polylines.size(), 2u);
  ASSERT_EQ(scene.points.size(), 1u);
  EXPECT_TRUE(same_colour(scene.points[0].colour, palette::reference));
}

TEST(RigOverlayTest, global_warps_draw_nothing) {
  const Rig rig = parse_rig(
      R"({"deformers": [{"type": "bend", "axis": "y", "toward": "x", "rate": 0.5}]})", "r.json");
  Scene scene;
  add_rig_overlay(rig, {}, scene);
  EXPECT_TRUE(scene.polylines.empty() && scene.points.empty() && scene.influences.empty());
}

// A 2×3×2 lattice: 3·2 lines along a₀, 2·2 along a₁, 2·3 along a₂ = 16 lines per cage, the
// undeformed cage grey through its points, then the deformed one orange through the moved ones.
TEST(RigOverlayTest, lattice_is_drawn_as_its_cage_grey_then_orange) {
  const Rig rig = parse_rig(R"({"deformers": [{"type": "lattice", "origin": [0, 0, 0],
      "axes": [[1, 0, 0], [0, 2, 0], [0, 0, 1]], "divisions": [2, 3, 2],
      "points": [[0,0,0],[1,0,0],[0,1,0],[1,1,0],[0,2,0],[1,2,0.5],
                 [0,0,1],[1,0,1],[0,1,1],[1,1,1],[0,2,1],[1,2,1]]}]})",
                            "r.json");
  Scene scene;
  add_rig_overlay(rig, {}, scene);
  ASSERT_EQ(scene.polylines.size(), 32u);
  for (std::size_t i = 0; i < 16; ++i) {
    EXPECT_TRUE(same_colour(scene.polylines[i].colour, palette::reference)) << "polyline " << i;
    EXPECT_TRUE(same_colour(scene.polylines[16 + i].colour, palette::deformed)) << "polyline " << i;
  }
  // Lines along a₀ are ordered j-major (index j·2 + k): the first is (0,0,0)–(1,0,0); the one at
  // j = 2, k = 0 (index 4) ends at the moved point in the deformed cage only.
  EXPECT_EQ(scene.polylines[0].points.row(1), Eigen::RowVector3d(1, 0, 0));
  EXPECT_EQ(scene.polylines[4].points.row(1), Eigen::RowVector3d(1, 2, 0));
  EXPECT_EQ(scene.polylines[20].points.row(1), Eigen::RowVector3d(1, 2, 0.5));
  EXPECT_TRUE(scene.points.empty() && scene.influences.empty());
}

TEST(RigOverlayTest, surface_lines_lie_on_the_surface) {
  std::vector<Vec3> points;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) points.emplace_back(i, j, 0.1 * i * j);
  const Surface surface = Surface::bspline(2, 2, 4, 4, points);
  const int lines = 2, samples = 7;
  const std::vector<PointMatrix> out = sample_surface_lines(surface, lines, samples);
  ASSERT_EQ(out.size(), surface.patches().size() * 2 * (lines + 2));
  // The first line of the first patch runs along its t = 0 edge: S(u, v0) for u in [u0, u1].
  const BezierPatch& patch = surface.patches()[0];
  for (int i = 0; i < samples; ++i) {
    const double u = patch.u0 + (patch.u1 - patch.u0) * i / (samples - 1);
    EXPECT_LT((out[0].row(i).transpose() - surface.point(u, patch.v0)).norm(), 1e-12)
        << "sample " << i;
  }
}

TEST(RigOverlayTest, deformed_wire_is_orange_where_it_projects) {
  const Rig rig = parse_rig(kRig, "rig.json");
  SphereOptions sphere;
  sphere.axis = Axis::y;
  RenderOptions options;
  options.width = 160;
  options.height = 120;
  options.view = View::front;
  Scene scene;
  scene.meshes.push_back({uv_sphere(sphere)});
  add_rig_overlay(rig, {}, scene);
  const Image image = render_rig(uv_sphere(sphere), rig, {}, options);
  // The first wire's deformed apex, S(0.5), lies above the sphere in the front view.
  const auto* wires = dynamic_cast<const WireDeformer*>(&rig.warp(1));
  const Vec3 apex = wires->wire(0).deformed.point(0.5);
  const Vec3 at = project(fit_camera(scene, options), apex);
  const std::uint8_t* p = image.pixel(static_cast<int>(at.x()), static_cast<int>(at.y()));
  // Orange: red high, blue low (palette::deformed is (0.97, 0.48, 0.05)).
  EXPECT_GT(p[0], 200) << "at " << at.transpose();
  EXPECT_LT(p[2], 80) << "at " << at.transpose();
  // Same scene, same pixels.
  EXPECT_EQ(render(scene, options).rgba, image.rgba);
}

}  // namespace
}  // namespace warpkit::render
