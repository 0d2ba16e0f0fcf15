#include "warpkit/io/mesh_conversion.h"

#include <gtest/gtest.h>

#include "warpkit/io/mesh_io.h"
#include "warpkit/mesh/primitives.h"

namespace warpkit {
namespace {

TEST(MeshConversionTest, drops_exactly_what_each_format_cannot_hold) {
  SphereOptions options;
  options.rings = 4;
  options.segments = 6;
  const TriangleMesh sphere = uv_sphere(options);
  ASSERT_GT(sphere.uvs.rows(), 0);
  ASSERT_GT(sphere.normals.rows(), 0);
  struct Expected {
    MeshFormat format;
    bool normals, uvs;
  };
  for (const Expected& e :
       {Expected{MeshFormat::obj, true, true}, Expected{MeshFormat::ply, true, true},
        Expected{MeshFormat::off, true, false}, Expected{MeshFormat::stl, false, false}}) {
    TriangleMesh mesh = sphere;
    drop_unsupported_attributes(mesh, e.format);
    EXPECT_EQ(mesh.positions, sphere.positions) << format_name(e.format);
    EXPECT_EQ(mesh.triangles, sphere.triangles) << format_name(e.format);
    EXPECT_EQ(mesh.normals.rows(), e.normals ? sphere.normals.rows() : 0) << format_name(e.format);
    EXPECT_EQ(mesh.uvs.rows(), e.uvs ? sphere.uvs.rows() : 0) << format_name(e.format);
    // What is left, the format holds: writing it refuses nothing.
    EXPECT_NO_THROW(serialize_mesh(mesh_from_triangles(mesh), e.format)) << format_name(e.format);
  }
}

}  // namespace
}  // namespace warpkit
