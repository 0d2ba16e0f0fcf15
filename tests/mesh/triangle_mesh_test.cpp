#include "warpkit/mesh/triangle_mesh.h"

#include <gtest/gtest.h>

namespace warpkit {
namespace {

TriangleMesh triangle(double z, bool attributes) {
  TriangleMesh m;
  m.positions.resize(3, 3);
  m.positions << 0, 0, z, 1, 0, z, 0, 1, z;
  m.triangles = {{0, 1, 2}};
  if (attributes) {
    m.normals.resize(3, 3);
    m.normals << 0, 0, 1, 0, 0, 1, 0, 0, 1;
    m.uvs.resize(3, 2);
    m.uvs << 0, 0, 1, 0, 0, 1;
  }
  return m;
}

TEST(TriangleMeshTest, append_shifts_indices_and_keeps_attributes) {
  TriangleMesh all;
  append(all, triangle(0, true));
  append(all, triangle(2, true));
  ASSERT_EQ(all.vertex_count(), 6u);
  ASSERT_EQ(all.triangles.size(), 2u);
  EXPECT_EQ(all.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(all.triangles[1], (std::array<std::uint32_t, 3>{3, 4, 5}));
  for (Eigen::Index v = 0; v < 6; ++v) {
    EXPECT_EQ(all.positions(v, 2), v < 3 ? 0.0 : 2.0) << "vertex " << v;
    EXPECT_EQ(all.normals(v, 2), 1.0) << "vertex " << v;
  }
  EXPECT_EQ(all.uvs.rows(), 6);
  EXPECT_EQ(all.uvs(4, 0), 1.0);
}

TEST(TriangleMeshTest, append_drops_an_attribute_one_mesh_lacks) {
  TriangleMesh all = triangle(0, true);
  append(all, triangle(1, false));
  EXPECT_EQ(all.vertex_count(), 6u);
  EXPECT_EQ(all.normals.rows(), 0);
  EXPECT_EQ(all.uvs.rows(), 0);
  TriangleMesh bare = triangle(0, false);
  append(bare, triangle(1, true));
  EXPECT_EQ(bare.normals.rows(), 0);
  EXPECT_EQ(bare.uvs.rows(), 0);
}

}  // namespace
}  // namespace warpkit
