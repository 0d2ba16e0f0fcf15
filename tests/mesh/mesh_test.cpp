// deform_mesh details, mesh_info/describe, triangulate and mesh_from_triangles.
#include "warpkit/mesh/mesh.h"

#include <gtest/gtest.h>

#include "io/mesh_test_support.h"
#include "warpkit/core/errors.h"
#include "warpkit/core/rig.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/rig.h"

namespace warpkit {
namespace {

// Area-weighted normals of planar faces: exact up to one normalisation.
constexpr double kNormalTolerance = 1e-15;

const char* const kTwoFaces =
    "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nv 3 0.5 -1\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "vn 0 0 1\nvn 0 0 -1\n"
    "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
    "f 2/2/2 5/1/2 3/3/2\n";

TEST(MeshTest, info_counts_and_bounding_box) {
  const Mesh m = parse_mesh(kTwoFaces, MeshFormat::obj, "two.obj");
  const MeshInfo info = mesh_info(m);
  EXPECT_EQ(info.vertices, 5u);
  EXPECT_EQ(info.faces, 2u);
  EXPECT_EQ(info.corners, 7u);
  EXPECT_EQ(info.triangles, 3u);
  EXPECT_EQ(info.normals, 2u);
  EXPECT_EQ(info.uvs, 4u);
  EXPECT_EQ(info.bbox_min, Vec3(0, 0, -1));
  EXPECT_EQ(info.bbox_max, Vec3(3, 1, 0));
  EXPECT_EQ(describe(info),
            "format: OBJ (ascii)\nvertices: 5\nfaces: 2 (7 corners, 3 triangles)\nnormals: 2\ntexture coordinates: 4\n"
            "vertex colours: 0\nface colours: 0\npolylines: 0\npoints: 0\nobjects: 0\ngroups: 0\nmaterials: 0\ncomments: 0\n"
            "bounding box: [0, 0, -1] .. [3, 1, 0]\n");
  EXPECT_EQ(describe(mesh_info(Mesh())).find("bounding box: none (no vertices)") != std::string::npos, true);
}

TEST(MeshTest, triangulate_splits_vertices_by_attributes) {
  const Mesh m = parse_mesh(kTwoFaces, MeshFormat::obj, "two.obj");
  const TriangleMesh t = triangulate(m);
  // Distinct (position, uv, normal): 4 for the quad, then (2,2,2) (5,1,2) (3,3,2) are new.
  ASSERT_EQ(t.vertex_count(), 7u);
  ASSERT_EQ(t.triangles.size(), 3u);
  EXPECT_EQ(t.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(t.triangles[1], (std::array<std::uint32_t, 3>{0, 2, 3}));
  EXPECT_EQ(t.triangles[2], (std::array<std::uint32_t, 3>{4, 5, 6}));
  EXPECT_EQ(t.positions.row(4), t.positions.row(1));
  EXPECT_EQ(t.normals.row(4), Eigen::RowVector3d(0, 0, -1));
  EXPECT_EQ(t.uvs.row(5), Eigen::RowVector2d(0, 0));
}

TEST(MeshTest, triangulate_without_normals_uses_area_weighted_ones) {
  // A unit square in z = 0 (two triangles) and a triangle in x = 2 sharing no vertex.
  const Mesh m = parse_mesh("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 2 0 1\nv 9 9 9\nf 1 2 3 4\nf 5 6 7\n",
                            MeshFormat::obj, "flat.obj");
  const TriangleMesh t = triangulate(m);
  ASSERT_EQ(t.vertex_count(), 8u);
  for (int i = 0; i < 4; ++i)
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(t.normals(i, a), a == 2 ? 1.0 : 0.0, kNormalTolerance) << "vertex " << i;
  for (int i = 4; i < 7; ++i) EXPECT_NEAR(t.normals(i, 0), 1.0, kNormalTolerance) << "vertex " << i;
  EXPECT_EQ(t.normals.row(7), Eigen::RowVector3d(0, 0, 0)) << "a vertex of no face gets the zero vector";
  EXPECT_EQ(t.uvs.rows(), 0);
}

TEST(MeshTest, mesh_from_triangles_round_trips_through_obj) {
  const TriangleMesh t = triangulate(parse_mesh(kTwoFaces, MeshFormat::obj, "two.obj"));
  const Mesh m = mesh_from_triangles(t);
  const TriangleMesh back = triangulate(parse_mesh(serialize_mesh(m, MeshFormat::obj), MeshFormat::obj, "t.obj"));
  EXPECT_EQ(back.positions, t.positions);
  EXPECT_EQ(back.normals, t.normals);
  EXPECT_EQ(back.uvs, t.uvs);
  EXPECT_EQ(back.triangles, t.triangles);
  TriangleMesh bad = t;
  bad.triangles[1][2] = 99;
  try {
    mesh_from_triangles(bad);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "triangle mesh: triangle 1 index 99 out of range (7 vertices)");
  }
}

TEST(MeshTest, deform_leaves_unused_and_zero_normals_finite) {
  // vn 2 is used by no corner (left as is); vn 1 is the zero vector (stays zero, no NaN).
  Mesh m = parse_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nvn 0 0 1\nf 1//1 2//1 3//1\n", MeshFormat::obj, "z.obj");
  deform_mesh(m, MapWarp<testing::AffineMap>(testing::sample_affine()));
  for (int a = 0; a < 3; ++a) EXPECT_EQ(m.normals[a], 0.0) << "axis " << a;
  EXPECT_EQ(m.normals[5], 1.0);
  EXPECT_EQ(m.normal_count(), 2u);
}

// deform_mesh(mesh, rig, binding) deforms the positions in place: a stage that fails after an
// earlier one moved them leaves the mesh exactly as it was (undone from the binding's rest).
TEST(MeshTest, a_deform_that_fails_half_way_leaves_the_mesh_unchanged) {
  const Rig rig = parse_rig(
      R"({"deformers": [{"type": "twist", "axis": "z", "rate": 0.7},
                        {"type": "shear", "axis": "z", "direction": "x", "rate": 0.3,
                         "weight": {"vertex_property": "w"}}]})", "rig.json");
  Mesh mesh = parse_mesh(kTwoFaces, MeshFormat::obj, "two.obj");
  const Mesh before = mesh;
  VertexWeights weights{std::vector<std::vector<double>>(2)};
  weights.stages[1].assign(mesh.vertex_count(), 0.5);
  RigBinding binding = bind(
      rig, points_view(static_cast<const double*>(mesh.positions.data()), mesh.vertex_count()),
      weights);
  binding.weights.stages[1].clear();  // stage 1 now fails, after the twist moved every point
  EXPECT_THROW(deform_mesh(mesh, rig, binding), Error);
  EXPECT_EQ(mesh.positions, before.positions);
  binding.weights.stages[1].assign(mesh.vertex_count(), 0.5);
  deform_mesh(mesh, rig, binding);
  EXPECT_NE(mesh.positions, before.positions);  // the same call with the weights moves them
}

TEST(MeshTest, rig_of_warps_deforms_like_the_composition) {
  const testing::AffineMap a = testing::sample_affine();
  const testing::ParabolicMap p;
  Rig rig;
  rig.push_back(std::make_shared<MapWarp<testing::AffineMap>>(a));
  rig.push_back(std::make_shared<MapWarp<testing::ParabolicMap>>(p));
  Mesh m = parse_mesh(kTwoFaces, MeshFormat::obj, "two.obj");
  const Mesh original = m;
  deform_mesh(m, rig);
  for (std::size_t i = 0; i < m.vertex_count(); ++i) {
    const Vec3 q = p.apply(a.apply(Vec3(original.positions[3 * i], original.positions[3 * i + 1], original.positions[3 * i + 2])));
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.positions[3 * i + k], q[k]) << "vertex " << i;
  }
}

}  // namespace
}  // namespace warpkit
