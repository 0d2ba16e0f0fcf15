#include "warpkit/implicit/polygonize.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "implicit/test_warps.h"
#include "warpkit/core/rig.h"
#include "warpkit/warps/barr.h"

namespace warpkit::implicit {
namespace {

// The contract: every field-mode vertex within 1e-6 of a cell of the exactly warped
// surface (the root finder stops at 1e-7 of a cell).
constexpr double vertex_tolerance_cells = 1e-6;
// Central-difference step for the independent gradient of f∘D⁻¹ (unit-scale fields).
constexpr double difference_step = 1e-6;

struct Topology {
  std::size_t vertices = 0, edges = 0, faces = 0;
  std::size_t bad_edges = 0;       // undirected edges not in exactly two triangles
  std::size_t misoriented = 0;     // directed edges used twice (neighbours disagree)
  std::size_t first_bad_edge = 0;  // index of a triangle with a bad edge, for the message
  long euler() const { return static_cast<long>(vertices) - static_cast<long>(edges) + static_cast<long>(faces); }
};

// Brute-force manifold check: every undirected edge in exactly two triangles, traversed once in
// each direction (consistent orientation); Euler characteristic V − E + F over used vertices.
Topology topology(const TriangleMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  std::set<std::uint32_t> used;
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      ++directed[{t[e], t[(e + 1) % 3]}];
      used.insert(t[e]);
    }
  Topology top;
  top.vertices = used.size();
  top.faces = mesh.triangles.size();
  std::set<std::pair<std::uint32_t, std::uint32_t>> undirected;
  for (const auto& [edge, count] : directed) {
    undirected.insert({std::min(edge.first, edge.second), std::max(edge.first, edge.second)});
    if (count != 1) ++top.misoriented;
    auto reverse = directed.find({edge.second, edge.first});
    if (reverse == directed.end() || reverse->second != 1) ++top.bad_edges;
  }
  top.edges = undirected.size();
  return top;
}

// Signed volume by the divergence theorem: > 0 when triangles are counter-clockwise from outside.
double signed_volume(const TriangleMesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.positions.row(t[0]), b = mesh.positions.row(t[1]), c = mesh.positions.row(t[2]);
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

void expect_closed_manifold(const TriangleMesh& mesh, long euler) {
  ASSERT_GT(mesh.triangles.size(), 0u);
  const Topology top = topology(mesh);
  EXPECT_EQ(top.bad_edges, 0u) << "edges not shared by exactly two triangles";
  EXPECT_EQ(top.misoriented, 0u) << "inconsistently oriented neighbours";
  EXPECT_EQ(top.euler(), euler);
  EXPECT_EQ(boundary_edge_count(mesh), 0u);
  EXPECT_EQ(top.vertices, mesh.vertex_count()) << "no unused vertices";
}

// Every face's geometric normal agrees with its vertices' (gradient) normals: outward faces.
void expect_normals_agree_with_faces(const TriangleMesh& mesh) {
  ASSERT_EQ(mesh.normals.rows(), mesh.positions.rows());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    const Vec3 a = mesh.positions.row(t[0]), b = mesh.positions.row(t[1]), c = mesh.positions.row(t[2]);
    const Vec3 face = (b - a).cross(c - a);
    if (face.norm() < 1e-14) continue;  // a sliver has no reliable direction
    const Vec3 n = mesh.normals.row(t[0]) + mesh.normals.row(t[1]) + mesh.normals.row(t[2]);
    EXPECT_GT(face.dot(n), 0.0) << "triangle " << f;
  }
  for (Eigen::Index i = 0; i < mesh.normals.rows(); ++i)
    EXPECT_NEAR(mesh.normals.row(i).norm(), 1.0, 1e-12) << "normal " << i;
}

// |f(D⁻¹(v))| / |∇(f∘D⁻¹)(v)| with D⁻¹ from the test's own closed form and the gradient by
// central differences: independent of WarpedField.
template <class Map>
void expect_vertices_on_warped_surface(const Field& f, const Map& map, const TriangleMesh& mesh, double cell) {
  auto g = [&](const Vec3& p) { return f.value(*map.inverse(p)); };
  for (Eigen::Index i = 0; i < mesh.positions.rows(); ++i) {
    const Vec3 v = mesh.positions.row(i).transpose();
    Vec3 grad;
    for (int a = 0; a < 3; ++a) {
      Vec3 e = Vec3::Zero();
      e[a] = difference_step;
      grad[a] = (g(v + e) - g(v - e)) / (2 * difference_step);
    }
    EXPECT_LE(std::abs(g(v)) / grad.norm(), vertex_tolerance_cells * cell) << "vertex " << i;
  }
}

PolygonizeOptions at_resolution(int n) {
  PolygonizeOptions o;
  o.resolution = n;
  return o;
}

TEST(PolygonizeTest, sphere_is_closed_outward_genus_zero) {
  const Sphere sphere(Vec3(0.1, -0.2, 0.3), 1.0);
  const PolygonizeResult r = polygonize(sphere, at_resolution(24));
  expect_closed_manifold(r.mesh, 2);
  expect_normals_agree_with_faces(r.mesh);
  const double v = signed_volume(r.mesh);
  // Inscribed polyhedron: a little smaller than 4π/3; at ~20 cells per diameter within 2 %.
  EXPECT_GT(v, 0.98 * 4 * M_PI / 3);
  EXPECT_LT(v, 4 * M_PI / 3);
  for (Eigen::Index i = 0; i < r.mesh.positions.rows(); ++i) {
    const Vec3 p = r.mesh.positions.row(i).transpose();
    EXPECT_LE(std::abs((p - Vec3(0.1, -0.2, 0.3)).norm() - 1.0), vertex_tolerance_cells * r.stats.cell)
        << "vertex " << i;
    EXPECT_NEAR(r.mesh.normals.row(i).dot((p - Vec3(0.1, -0.2, 0.3)).normalized()), 1.0, 1e-9) << "vertex " << i;
  }
  EXPECT_LE(r.stats.max_deviation, vertex_tolerance_cells * r.stats.cell);
  EXPECT_EQ(r.stats.unconverged, 0u);
}

TEST(PolygonizeTest, torus_has_euler_characteristic_zero) {
  const Torus torus(Vec3::Zero(), Vec3(0.2, 0.1, 1), 1.0, 0.35);
  const PolygonizeResult r = polygonize(torus, at_resolution(32));
  expect_closed_manifold(r.mesh, 0);
  expect_normals_agree_with_faces(r.mesh);
  EXPECT_GT(signed_volume(r.mesh), 0.95 * 2 * M_PI * M_PI * 1.0 * 0.35 * 0.35);
}

TEST(PolygonizeTest, csg_and_blobs_are_closed) {
  // A box with a cylinder drilled through: genus 1. Two merged blobs: genus 0.
  auto box = std::make_shared<Box>(Vec3::Zero(), Vec3(2, 2, 1), 0.1);
  auto hole = std::make_shared<Cylinder>(Vec3::Zero(), Vec3(0, 0, 1), 0.4, 3.0);
  const Csg drilled(CsgOperation::difference, {box, hole}, 0.1);
  expect_closed_manifold(polygonize(drilled, at_resolution(32)).mesh, 0);
  const Blob blobs({Vec3(-0.5, 0, 0), Vec3(0.5, 0, 0)}, {1.5, 1.5}, 0.5);
  const PolygonizeResult r = polygonize(blobs, at_resolution(24));
  expect_closed_manifold(r.mesh, 2);
  expect_normals_agree_with_faces(r.mesh);
  EXPECT_LE(r.stats.max_deviation, vertex_tolerance_cells * r.stats.cell);
}

TEST(PolygonizeTest, twisted_field_mode_vertices_lie_on_exactly_warped_surface) {
  const test::TwistZ twist{1.2};
  auto box = std::make_shared<Box>(Vec3(0.2, 0, 0), Vec3(1.2, 0.5, 2.0), 0.05);
  const PolygonizeResult r = polygonize(box, test::make_warp(twist), at_resolution(32));
  expect_closed_manifold(r.mesh, 2);
  expect_normals_agree_with_faces(r.mesh);
  EXPECT_GT(signed_volume(r.mesh), 0.0);
  expect_vertices_on_warped_surface(*box, twist, r.mesh, r.stats.cell);
  EXPECT_LE(r.stats.max_deviation, vertex_tolerance_cells * r.stats.cell);
  EXPECT_EQ(r.stats.unconverged, 0u);
  // Normals are J⁻ᵀ∇f normalised: compare with the central-difference gradient of f∘D⁻¹.
  for (Eigen::Index i = 0; i < r.mesh.positions.rows(); i += 7) {
    const Vec3 v = r.mesh.positions.row(i).transpose();
    Vec3 grad;
    for (int a = 0; a < 3; ++a) {
      Vec3 e = Vec3::Zero();
      e[a] = difference_step;
      grad[a] = (box->value(*twist.inverse(v + e)) - box->value(*twist.inverse(v - e))) / (2 * difference_step);
    }
    // Near the rounded box's edges the field's second derivative is ~1/rounding: looser there.
    EXPECT_NEAR(r.mesh.normals.row(i).dot(grad.normalized()), 1.0, 1e-5) << "vertex " << i;
  }
}

// Bend is the warp the papers warn about (a forward-map shortcut is wrong for it): field mode
// with Barr's closed-form inverse. Each vertex maps back through D⁻¹ onto a point q with
// D(q) = v (checked by the forward formula) and lies on f∘D⁻¹ = 0 to the contract's tolerance.
TEST(PolygonizeTest, bent_field_mode_vertices_lie_on_exactly_warped_surface) {
  Bend::Options o;
  o.axis = Axis::z;
  o.toward = Axis::x;
  o.rate = 0.7;  // bend angle 0.7·2.4 ≈ 96° over the range; k·x ≤ 0.7·0.6 < 1: no fold
  o.range = {-1.2, 1.2};
  const Bend bend(o);
  auto capsule = std::make_shared<Capsule>(Vec3(0, 0, -1.2), Vec3(0, 0, 1.2), 0.35);
  const PolygonizeResult r = polygonize(capsule, std::make_shared<MapWarp<Bend>>(bend), at_resolution(40));
  expect_closed_manifold(r.mesh, 2);
  expect_normals_agree_with_faces(r.mesh);
  EXPECT_GT(signed_volume(r.mesh), 0.0);
  for (Eigen::Index i = 0; i < r.mesh.positions.rows(); ++i) {
    const Vec3 v = r.mesh.positions.row(i).transpose();
    const std::optional<Vec3> q = bend.inverse(v);
    ASSERT_TRUE(q.has_value()) << "vertex " << i;
    EXPECT_LE((bend.apply(*q) - v).norm(), 1e-12) << "vertex " << i;
  }
  expect_vertices_on_warped_surface(*capsule, bend, r.mesh, r.stats.cell);
  EXPECT_LE(r.stats.max_deviation, vertex_tolerance_cells * r.stats.cell);
}

TEST(PolygonizeTest, translated_torus_in_field_mode) {
  const test::Translation shift{Vec3(3, -1, 0.5)};
  auto torus = std::make_shared<Torus>(Vec3::Zero(), Vec3(0, 0, 1), 1.0, 0.3);
  const PolygonizeResult r = polygonize(torus, test::make_warp(shift), at_resolution(32));
  expect_closed_manifold(r.mesh, 0);
  expect_vertices_on_warped_surface(*torus, shift, r.mesh, r.stats.cell);
  // The automatic bounds follow the warp: the torus' box moved by the offset, padded.
  EXPECT_GT(r.stats.bounds.min.x(), 3 - 1.3 - 0.5);
  EXPECT_LT(r.stats.bounds.min.x(), 3 - 1.3);
}

TEST(PolygonizeTest, rig_of_warps_is_inverted_stage_by_stage) {
  // D = translation ∘ twist: D⁻¹ = twist⁻¹ ∘ translation⁻¹ (Rig::inverse in reverse order).
  const test::TwistZ twist{0.9};
  const test::Translation shift{Vec3(0.5, 0, -0.25)};
  auto rig = std::make_shared<Rig>(std::vector<std::shared_ptr<Warp>>{test::make_warp(twist), test::make_warp(shift)});
  auto capsule = std::make_shared<Capsule>(Vec3(-0.6, 0, -0.8), Vec3(0.6, 0.2, 0.8), 0.3);
  const PolygonizeResult r = polygonize(capsule, rig, at_resolution(24));
  expect_closed_manifold(r.mesh, 2);
  struct Composite {
    test::TwistZ twist;
    test::Translation shift;
    std::optional<Vec3> inverse(const Vec3& p) const { return twist.inverse(*shift.inverse(p)); }
  };
  expect_vertices_on_warped_surface(*capsule, Composite{twist, shift}, r.mesh, r.stats.cell);
}

TEST(PolygonizeTest, mesh_mode_warps_vertices_and_normals_of_the_rest_mesh) {
  const test::TwistZ twist{1.0};
  auto torus = std::make_shared<Torus>(Vec3::Zero(), Vec3(1, 0, 0), 0.8, 0.3);
  PolygonizeOptions o = at_resolution(24);
  const PolygonizeResult rest = polygonize(*torus, o);
  o.mode = PolygonizeMode::mesh;
  auto warp = test::make_warp(twist);
  const PolygonizeResult r = polygonize(torus, warp, o);
  ASSERT_EQ(r.mesh.positions.rows(), rest.mesh.positions.rows());
  ASSERT_EQ(r.mesh.triangles, rest.mesh.triangles);
  const WarpedField g(torus, warp);
  for (Eigen::Index i = 0; i < r.mesh.positions.rows(); ++i) {
    const Vec3 p = rest.mesh.positions.row(i).transpose();
    EXPECT_LE((r.mesh.positions.row(i).transpose() - twist.apply(p)).norm(), 1e-14) << "vertex " << i;
    // cof(J)·n and J⁻ᵀ∇f are parallel for the same surface point.
    EXPECT_NEAR(r.mesh.normals.row(i).dot(g.gradient(twist.apply(p)).normalized()), 1.0, 1e-9) << "vertex " << i;
  }
  expect_closed_manifold(r.mesh, 0);
  expect_normals_agree_with_faces(r.mesh);
  // Vertices are exact warps of on-surface points, so their deviation is the root tolerance too.
  EXPECT_LE(r.stats.max_deviation, vertex_tolerance_cells * r.stats.cell);
}

TEST(PolygonizeTest, no_surface_is_invented_where_the_warp_has_no_preimage) {
  auto sphere = std::make_shared<Sphere>(Vec3::Zero(), 1.0);
  const PolygonizeResult r = polygonize(sphere, test::make_warp(test::ClipX{0.25}), at_resolution(24));
  EXPECT_GT(r.stats.no_preimage, 0u);
  EXPECT_GT(r.stats.boundary_edges, 0u) << "the mesh is open where the preimage is missing";
  for (Eigen::Index i = 0; i < r.mesh.positions.rows(); ++i) {
    EXPECT_LE(r.mesh.positions(i, 0), 0.25) << "vertex " << i;
    EXPECT_LE(std::abs(r.mesh.positions.row(i).norm() - 1.0), vertex_tolerance_cells * r.stats.cell) << "vertex " << i;
  }
  const Topology top = topology(r.mesh);
  EXPECT_EQ(top.misoriented, 0u);
  EXPECT_EQ(top.vertices, r.mesh.vertex_count()) << "no unused vertices";
}

TEST(PolygonizeTest, bounds_cut_surfaces_open_and_planes_need_bounds) {
  const Plane plane(Vec3(0.1, 0.2, 1), 0.3);
  EXPECT_THROW(polygonize(plane, at_resolution(8)), Error);
  PolygonizeOptions o = at_resolution(16);
  o.bounds = Bounds{Vec3(-1, -1, -1), Vec3(1, 1, 1)};
  const PolygonizeResult r = polygonize(plane, o);
  EXPECT_GT(r.stats.boundary_edges, 0u);
  EXPECT_EQ(topology(r.mesh).misoriented, 0u);
  for (Eigen::Index i = 0; i < r.mesh.positions.rows(); ++i)
    EXPECT_LE(std::abs(plane.value(r.mesh.positions.row(i).transpose())), vertex_tolerance_cells * r.stats.cell)
        << "vertex " << i;
  // Cell size given directly: a 2-unit box at cell 0.25 has 8 cells a side.
  o.cell = 0.25;
  EXPECT_EQ(polygonize(plane, o).stats.cells[0], 8);
}

TEST(PolygonizeTest, empty_intersection_gives_empty_mesh) {
  auto a = std::make_shared<Sphere>(Vec3(-3, 0, 0), 1.0);
  auto b = std::make_shared<Sphere>(Vec3(3, 0, 0), 1.0);
  const PolygonizeResult r = polygonize(Csg(CsgOperation::intersection, {a, b}), at_resolution(16));
  EXPECT_EQ(r.mesh.vertex_count(), 0u);
  EXPECT_TRUE(r.mesh.triangles.empty());
}

TEST(PolygonizeTest, rejects_bad_options) {
  const Sphere s(Vec3::Zero(), 1);
  PolygonizeOptions o;
  o.resolution = 0;
  EXPECT_THROW(polygonize(s, o), std::invalid_argument);
  o = {};
  o.cell = -1;
  EXPECT_THROW(polygonize(s, o), std::invalid_argument);
  o = {};
  o.bounds = Bounds{Vec3(1, 1, 1), Vec3(0, 0, 0)};
  EXPECT_THROW(polygonize(s, o), std::invalid_argument);
  o = {};
  o.resolution = 2000;
  EXPECT_THROW(polygonize(s, o), Error) << "over max_samples";
}

}  // namespace
}  // namespace warpkit::implicit

namespace warpkit::implicit {
namespace {

TEST(PolygonizeTest, results_scale_with_the_input) {
  // The grid follows the bounds, so a sphere scaled by 1e±6 gives the same mesh scaled.
  const PolygonizeResult unit = polygonize(Sphere(Vec3(0.3, 0, 0), 1.0), at_resolution(16));
  for (double s : {1e-6, 1e6}) {
    const PolygonizeResult r = polygonize(Sphere(Vec3(0.3 * s, 0, 0), s), at_resolution(16));
    ASSERT_EQ(r.mesh.vertex_count(), unit.mesh.vertex_count()) << "scale " << s;
    ASSERT_EQ(r.mesh.triangles, unit.mesh.triangles) << "scale " << s;
    for (Eigen::Index i = 0; i < r.mesh.positions.rows(); ++i)
      EXPECT_LE((r.mesh.positions.row(i) / s - unit.mesh.positions.row(i)).norm(), 1e-6 * unit.stats.cell)
          << "scale " << s << " vertex " << i;
    EXPECT_LE(r.stats.max_deviation, vertex_tolerance_cells * r.stats.cell) << "scale " << s;
  }
}

TEST(PolygonizeTest, centroid_deviation_measures_the_flat_faces) {
  auto sphere = std::make_shared<Sphere>(Vec3::Zero(), 1.0);
  const PolygonizeResult r = polygonize(*sphere, at_resolution(16));
  // Chords of a unit sphere over cells of h ≈ 0.14: sag ≈ h²/8 ≈ 2.5e-3, below one cell.
  EXPECT_GT(r.stats.max_centroid_deviation, r.stats.max_deviation);
  EXPECT_LT(r.stats.max_centroid_deviation, 0.1 * r.stats.cell);
  double worst = 0;
  for (const auto& t : r.mesh.triangles) {
    const Vec3 c = (r.mesh.positions.row(t[0]) + r.mesh.positions.row(t[1]) + r.mesh.positions.row(t[2])) / 3.0;
    worst = std::max(worst, std::abs(c.norm() - 1.0));
  }
  EXPECT_NEAR(r.stats.max_centroid_deviation, worst, 1e-12);
}

}  // namespace
}  // namespace warpkit::implicit
