// refine_for_warp: deviation bound measured independently, crack-free, attributes interpolated,
// original vertices kept, untouched faces kept, errors.
#include "warpkit/mesh/refine.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>

#include "error_of.h"
#include "warpkit/core/errors.h"
#include "warpkit/core/rig.h"
#include "warpkit/core/warp.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/rig.h"
#include "warpkit/mesh/primitives.h"

namespace warpkit {
namespace {

// The deviation of an output triangle is bounded by TOL exactly (the refiner compares the same
// quantity); the independent re-computation below may differ by rounding of a few ulps of the
// coordinates (|p| ≤ 2 here).
constexpr double kRoundoff = 1e-12;
// Interpolated UVs of a linear field: a few roundings of sums of values ≤ 2.
constexpr double kUvTolerance = 1e-13;

/// D(p) = (x, y, z + k·x·y): straight along the axes, a saddle inside a face.
struct Saddle {
  static constexpr const char* type_name = "test_saddle";
  double k = 1.0;
  Vec3 apply(const Vec3& p) const { return {p.x(), p.y(), p.z() + k * p.x() * p.y()}; }
  Mat3 jacobian(const Vec3& p) const {
    Mat3 j = Mat3::Identity();
    j(2, 0) = k * p.y();
    j(2, 1) = k * p.x();
    return j;
  }
  std::optional<Vec3> inverse(const Vec3& p) const {
    return Vec3(p.x(), p.y(), p.z() - k * p.x() * p.y());
  }
  DomainReport check_domain(ConstPointsView) const { return {}; }
};

struct Identity {
  static constexpr const char* type_name = "test_identity";
  Vec3 apply(const Vec3& p) const { return p; }
  Mat3 jacobian(const Vec3&) const { return Mat3::Identity(); }
  std::optional<Vec3> inverse(const Vec3& p) const { return p; }
  DomainReport check_domain(ConstPointsView) const { return {}; }
};

Vec3 position(const Mesh& m, std::size_t v) {
  return Vec3(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
}

/// A coarse UV sphere as a Mesh (vertex index = uv index = normal index per corner), its UVs
/// replaced by a linear function of position so interpolation can be checked exactly.
Mesh coarse_sphere() {
  SphereOptions options;
  options.rings = 6;
  options.segments = 8;
  Mesh m = mesh_from_triangles(uv_sphere(options));
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const Vec3 p = position(m, v);
    m.uvs[2 * v] = 0.3 * p.x() + 0.2 * p.y() + 0.1;
    m.uvs[2 * v + 1] = 0.5 * p.z() - 0.1 * p.x();
  }
  return m;
}

Rig bend_and_twist() {
  return parse_rig(R"({"deformers": [{"type": "twist", "axis": "z", "rate": 1.5},
                                      {"type": "bend", "axis": "z", "toward": "x", "rate": 0.6}]})",
                   "bend_twist.json");
}

/// Every undirected edge in exactly two faces, once in each direction (closed, consistently
/// oriented, no T-junction: a split side left whole on one side would be in one face only).
void expect_closed_and_oriented(const Mesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t f = 0; f < m.face_count(); ++f)
    for (std::uint32_t c = m.face_offsets[f]; c < m.face_offsets[f + 1]; ++c) {
      const std::uint32_t next = c + 1 < m.face_offsets[f + 1] ? c + 1 : m.face_offsets[f];
      ++directed[{m.corner_positions[c], m.corner_positions[next]}];
    }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second;
    const auto back = directed.find({edge.second, edge.first});
    EXPECT_TRUE(back != directed.end())
        << "edge " << edge.first << "-" << edge.second << " has one face only";
  }
}

TEST(RefineTest, bent_twisted_sphere_is_within_tolerance_at_every_triangle) {
  const Mesh original = coarse_sphere();
  const Rig rig = bend_and_twist();
  constexpr double kTolerance = 0.01;
  const double before = measure_deviation(original, rig).max_deviation;
  ASSERT_GT(before, 5 * kTolerance)
      << "the warp must need refinement for this test to mean anything";

  Mesh mesh = original;
  const RefineStats stats = refine_for_warp(mesh, rig, {kTolerance});
  EXPECT_GT(stats.added_vertices, 0u);
  EXPECT_EQ(stats.added_vertices, mesh.vertex_count() - original.vertex_count());
  EXPECT_FALSE(stats.depth_limited);
  EXPECT_LE(stats.max_deviation, kTolerance);

  Mesh deformed = mesh;
  deform_mesh(deformed, rig);
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t first = mesh.face_offsets[f];
    for (std::uint32_t c = first + 1; c + 1 < mesh.face_offsets[f + 1]; ++c) {
      const std::uint32_t t[3] = {mesh.corner_positions[first], mesh.corner_positions[c],
                                  mesh.corner_positions[c + 1]};
      const Vec3 preimage =
          (position(mesh, t[0]) + position(mesh, t[1]) + position(mesh, t[2])) / 3.0;
      const Vec3 warped =
          (position(deformed, t[0]) + position(deformed, t[1]) + position(deformed, t[2])) / 3.0;
      EXPECT_LE((rig.apply_point(preimage) - warped).norm(), kTolerance + kRoundoff)
          << "face " << f;
    }
  }
  expect_closed_and_oriented(mesh);
}

TEST(RefineTest, keeps_original_vertices_and_interpolates_attributes) {
  const Mesh original = coarse_sphere();
  Mesh mesh = original;
  const Rig rig = bend_and_twist();
  refine_for_warp(mesh, rig, {0.02});
  ASSERT_GT(mesh.vertex_count(), original.vertex_count());
  EXPECT_EQ(std::memcmp(mesh.positions.data(), original.positions.data(),
                        original.positions.size() * sizeof(double)),
            0)
      << "the original vertices stay first, bit for bit";
  ASSERT_EQ(mesh.corner_uvs.size(), mesh.corner_count());
  ASSERT_EQ(mesh.corner_normals.size(), mesh.corner_count());
  for (std::size_t c = 0; c < mesh.corner_count(); ++c) {
    const Vec3 p = position(mesh, mesh.corner_positions[c]);
    const std::uint32_t uv = mesh.corner_uvs[c];
    ASSERT_NE(uv, kNoIndex) << "corner " << c;
    EXPECT_NEAR(mesh.uvs[2 * uv], 0.3 * p.x() + 0.2 * p.y() + 0.1, kUvTolerance) << "corner " << c;
    EXPECT_NEAR(mesh.uvs[2 * uv + 1], 0.5 * p.z() - 0.1 * p.x(), kUvTolerance) << "corner " << c;
    const std::uint32_t n = mesh.corner_normals[c];
    ASSERT_NE(n, kNoIndex) << "corner " << c;
    const Vec3 normal(mesh.normals[3 * n], mesh.normals[3 * n + 1], mesh.normals[3 * n + 2]);
    EXPECT_NEAR(normal.norm(), 1.0, kUvTolerance) << "corner " << c;
    // The sphere's normals point outward: interpolated ones too (angle < 90° with p).
    EXPECT_GT(normal.dot(p), 0.0) << "corner " << c;
  }
}

TEST(RefineTest, identity_adds_nothing_and_the_file_comes_back_byte_for_byte) {
  const std::string text =
      "# quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\ng a\nusemtl m\nf 1/1 2/1 3/1 4/1\n";
  Mesh mesh = parse_mesh(text, MeshFormat::obj, "q.obj");
  const MapWarp<Identity> identity{Identity{}};
  const RefineStats stats = refine_for_warp(mesh, identity, {1e-9});
  EXPECT_EQ(stats.added_vertices, 0u);
  EXPECT_EQ(stats.max_deviation, 0.0);
  EXPECT_TRUE(mesh.face_origin.empty());
  deform_mesh(mesh, identity);
  EXPECT_EQ(serialize_mesh(mesh, MeshFormat::obj), text);
}

TEST(RefineTest, quads_the_warp_does_not_bend_stay_quads) {
  // A strip of 1×1 quads along z in the plane y = 0, twisted only for z in [0, 1]: beyond,
  // the twist is a rigid rotation and those quads need nothing.
  std::string text;
  for (int k = 0; k <= 4; ++k)
    text += "v -0.5 0 " + std::to_string(k) + "\nv 0.5 0 " + std::to_string(k) + "\n";
  for (int k = 0; k < 4; ++k) {
    const int a = 2 * k + 1;
    text += "f " + std::to_string(a) + " " + std::to_string(a + 1) + " " + std::to_string(a + 3) +
            " " + std::to_string(a + 2) + "\n";
  }
  const Mesh original = parse_mesh(text, MeshFormat::obj, "strip.obj");
  Mesh mesh = original;
  const Rig rig = parse_rig(
      R"({"deformers": [{"type": "twist", "axis": "z", "rate": 1.2, "range": [0, 1]}]})", "t.json");
  const RefineStats stats = refine_for_warp(mesh, rig, {0.005});
  ASSERT_GT(stats.added_vertices, 0u);
  ASSERT_EQ(mesh.face_origin.size(), mesh.face_count());
  // Faces 1..3 (z ≥ 1) are each one face, the same quad as read; face 0 became several.
  std::vector<int> pieces(4, 0);
  for (std::uint32_t o : mesh.face_origin) ++pieces[o];
  EXPECT_GT(pieces[0], 1);
  for (int f = 1; f < 4; ++f) {
    ASSERT_EQ(pieces[f], 1) << "face " << f;
    std::size_t g = 0;
    while (mesh.face_origin[g] != static_cast<std::uint32_t>(f)) ++g;
    ASSERT_EQ(mesh.face_offsets[g + 1] - mesh.face_offsets[g], 4u) << "face " << f;
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(mesh.corner_positions[mesh.face_offsets[g] + c],
                original.corner_positions[original.face_offsets[f] + c])
          << "face " << f;
  }
  EXPECT_LE(measure_deviation(mesh, rig).max_deviation, 0.005);
}

TEST(RefineTest, quad_bent_into_a_saddle_is_triangulated) {
  // Straight along the axes, so no side needs splitting at first; the corner (1, 1) rises by k:
  // the fan triangle's centroid misses by k/9, the corners leave their plane by about k/4.
  Mesh mesh =
      parse_mesh("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", MeshFormat::obj, "saddle.obj");
  const MapWarp<Saddle> saddle{Saddle{1.0}};
  constexpr double kTolerance = 0.05;
  const RefineStats stats = refine_for_warp(mesh, saddle, {kTolerance});
  EXPECT_GE(stats.triangulated_faces, 1u);
  EXPECT_LE(stats.max_deviation, kTolerance);
  EXPECT_LE(measure_deviation(mesh, saddle).max_deviation, kTolerance);
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t corners = mesh.face_offsets[f + 1] - mesh.face_offsets[f];
    if (corners == 3) continue;
    // A quad left must be planar within TOL once warped: its corners within TOL of the plane
    // through their mean with the Newell normal (the documented measure).
    ASSERT_EQ(corners, 4u);
    Vec3 w[4], mean = Vec3::Zero(), newell = Vec3::Zero();
    for (int c = 0; c < 4; ++c) {
      w[c] = saddle.apply_point(position(mesh, mesh.corner_positions[mesh.face_offsets[f] + c]));
      mean += w[c] / 4.0;
    }
    for (int c = 0; c < 4; ++c) newell += (w[c] - mean).cross(w[(c + 1) % 4] - mean);
    for (int c = 0; c < 4; ++c)
      EXPECT_LE(std::abs((w[c] - mean).dot(newell.normalized())), kTolerance + kRoundoff)
          << "face " << f << " corner " << c;
  }
}

TEST(RefineTest, depth_limit_stops_and_says_so_still_crack_free) {
  Mesh mesh = coarse_sphere();
  const Rig rig = bend_and_twist();
  RefineOptions options;
  options.tolerance = 1e-6;
  options.max_depth = 2;
  const RefineStats stats = refine_for_warp(mesh, rig, options);
  EXPECT_TRUE(stats.depth_limited);
  EXPECT_GT(stats.max_deviation, options.tolerance);
  expect_closed_and_oriented(mesh);
}

TEST(RefineTest, per_vertex_attributes_are_appended_with_the_vertices) {
  // OFF with normals: per-vertex binding, normals stay one per vertex.
  Mesh mesh = parse_mesh("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 0 1 0 0 1\n3 0 1 2\n",
                         MeshFormat::off, "t.off");
  const Rig rig = parse_rig(
      R"({"deformers": [{"type": "bend", "axis": "z", "toward": "x", "rate": 2}]})", "b.json");
  refine_for_warp(mesh, rig, {0.001});
  ASSERT_GT(mesh.vertex_count(), 3u);
  ASSERT_EQ(mesh.normal_count(), mesh.vertex_count());
  for (std::size_t v = 0; v < mesh.normal_count(); ++v)
    EXPECT_EQ(mesh.normals[3 * v + 2], 1.0) << "vertex " << v;
  // Written back as OFF: a fresh file with the new counts that reads back to the same mesh.
  const Mesh back = parse_mesh(serialize_mesh(mesh, MeshFormat::off), MeshFormat::off, "back.off");
  EXPECT_EQ(back.positions, mesh.positions);
  EXPECT_EQ(back.corner_positions, mesh.corner_positions);
  EXPECT_EQ(back.normals, mesh.normals);
}

TEST(RefineTest, refuses_bad_tolerances_colours_and_too_many_vertices) {
  Mesh mesh = coarse_sphere();
  const Rig rig = bend_and_twist();
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::infinity()})
    EXPECT_THROW(refine_for_warp(mesh, rig, {bad}), std::invalid_argument) << bad;
  RefineOptions capped;
  capped.tolerance = 1e-4;
  capped.max_added_vertices = 10;
  const Mesh before = mesh;
  try {
    refine_for_warp(mesh, rig, capped);
    ADD_FAILURE() << "expected Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("needs more than 10 new vertices"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(mesh.positions, before.positions) << "a refused refinement leaves the mesh unchanged";
  EXPECT_EQ(mesh.corner_positions, before.corner_positions);
  Mesh coloured = parse_mesh("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 0 1 0 0 1\nf 1 2 3\n",
                             MeshFormat::obj, "c.obj");
  try {
    refine_for_warp(coloured, rig, {0.01});
    ADD_FAILURE() << "expected Error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot refine c.obj: it has vertex colours, which warpkit does not hold in memory "
              "and so cannot interpolate");
  }
}

TEST(RefineTest, relative_tolerance_is_a_fraction_of_the_bounding_box_diagonal) {
  const Mesh mesh = coarse_sphere();
  const Rig rig = bend_and_twist();
  RefineOptions relative;
  relative.relative_tolerance = 1e-3;
  const double diagonal = (mesh_info(mesh).bbox_max - mesh_info(mesh).bbox_min).norm();
  EXPECT_EQ(refine_tolerance(mesh, relative), 1e-3 * diagonal);
  RefineOptions absolute;
  absolute.tolerance = 1e-3 * diagonal;
  // The same refinement as the absolute tolerance it stands for.
  Mesh a = mesh, b = mesh;
  const RefineStats sa = refine_for_warp(a, rig, relative), sb = refine_for_warp(b, rig, absolute);
  EXPECT_EQ(sa.tolerance, absolute.tolerance);
  EXPECT_EQ(sa.added_vertices, sb.added_vertices);
  EXPECT_EQ(a.positions, b.positions);

  RefineOptions both = relative;
  both.tolerance = 1.0;
  EXPECT_THROW(refine_tolerance(mesh, both), std::invalid_argument);
  RefineOptions negative;
  negative.relative_tolerance = -1.0;
  EXPECT_THROW(refine_tolerance(mesh, negative), std::invalid_argument);
  const Mesh point = parse_mesh("v 1 2 3\nv 1 2 3\nv 1 2 3\nf 1 2 3\n", MeshFormat::obj, "p.obj");
  EXPECT_EQ(
      test::error_of([&] { refine_tolerance(point, relative); }),
      "p.obj: a relative tolerance needs a mesh with a bounding box of non-zero size; give an "
      "absolute tolerance");
  EXPECT_EQ(
      test::error_of([&] { refine_tolerance(Mesh(), relative); }),
      "<mesh>: a relative tolerance needs a mesh with a bounding box of non-zero size; give an "
      "absolute tolerance");
}

}  // namespace
}  // namespace warpkit
