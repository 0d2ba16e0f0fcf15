// Conversions between formats: allowed where the target holds everything, else LossError
// naming what would be lost (and no output file).
#include <gtest/gtest.h>

#include <limits>

#include "io/mesh_test_support.h"
#include "warpkit/core/errors.h"
#include "warpkit/io/atomic_file.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit {
namespace {

std::string loss_message(const Mesh& m, MeshFormat f) {
  try {
    serialize_mesh(m, f);
  } catch (const LossError& e) {
    return e.what();
  }
  return "no error";
}

// A square with per-vertex-consistent uvs and normals (PLY can hold them, STL and OFF cannot all).
const char* const kSquare =
    "# square\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0.25\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "vn 0 0 1\nvn 0.6 0 0.8\n"
    "f 1/1/1 2/2/1 3/3/2 4/4/1\n";

TEST(MeshConvertTest, uvs_cannot_go_to_stl) {
  const Mesh m = parse_mesh(kSquare, MeshFormat::obj, "square.obj");
  EXPECT_EQ(loss_message(m, MeshFormat::stl),
            "STL cannot hold texture coordinates (vt), normals (vn) (STL has only facet normals) of square.obj; write .obj or .ply");
  EXPECT_EQ(loss_message(m, MeshFormat::off), "OFF cannot hold texture coordinates (vt) of square.obj; write .obj or .ply");
  testing::ScratchDir dir;
  try {
    write_mesh(m, dir.file("out.stl"));
    ADD_FAILURE() << "no error";
  } catch (const LossError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("out.stl") + ": " + loss_message(m, MeshFormat::stl));
  }
  EXPECT_TRUE(dir.files().empty()) << "no output, no temporary file";
}

TEST(MeshConvertTest, obj_to_ply_and_back_keeps_the_geometry) {
  const Mesh m = parse_mesh(kSquare, MeshFormat::obj, "square.obj");
  const Mesh ply = parse_mesh(serialize_mesh(m, MeshFormat::ply), MeshFormat::ply, "square.ply");
  const Mesh back = parse_mesh(serialize_mesh(ply, MeshFormat::obj), MeshFormat::obj, "back.obj");
  EXPECT_EQ(ply.comments, std::vector<std::string>{"square"});
  ASSERT_EQ(back.vertex_count(), 4u);
  EXPECT_EQ(back.positions, m.positions);
  EXPECT_EQ(back.corner_positions, m.corner_positions);
  for (std::size_t c = 0; c < m.corner_count(); ++c) {
    for (int a = 0; a < 3; ++a)
      EXPECT_EQ(back.normals[3 * back.corner_normals[c] + a], m.normals[3 * m.corner_normals[c] + a]) << "corner " << c;
    for (int a = 0; a < 2; ++a) EXPECT_EQ(back.uvs[2 * back.corner_uvs[c] + a], m.uvs[2 * m.corner_uvs[c] + a]) << "corner " << c;
  }
}

TEST(MeshConvertTest, polygons_are_fan_triangulated_into_stl) {
  const Mesh m = parse_mesh("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0.1\nv 2 2 2\nf 1 2 3 4\nf 2 5 3\n", MeshFormat::obj, "p.obj");
  const Mesh stl = parse_mesh(serialize_mesh(m, MeshFormat::stl), MeshFormat::stl, "p.stl");
  ASSERT_EQ(stl.face_count(), 3u);
  const std::uint32_t fan[9] = {0, 1, 2, 0, 2, 3, 1, 4, 2};
  for (std::size_t c = 0; c < 9; ++c)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(stl.positions[3 * c + a], m.positions[3 * fan[c] + a]) << "corner " << c;
  // STL → OBJ: one vertex per facet corner, nothing lost.
  const Mesh obj = parse_mesh(serialize_mesh(stl, MeshFormat::obj), MeshFormat::obj, "q.obj");
  EXPECT_EQ(obj.positions, stl.positions);
  EXPECT_EQ(obj.face_count(), 3u);
}

TEST(MeshConvertTest, unreferenced_vertices_cannot_go_to_stl) {
  const Mesh m = parse_mesh("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 5 5 5\nf 1 2 3\n", MeshFormat::obj, "u.obj");
  EXPECT_EQ(loss_message(m, MeshFormat::stl), "STL cannot hold vertices used by no face of u.obj; write .obj, .ply or .off");
}

TEST(MeshConvertTest, format_specific_data_stays_in_its_format) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float quality\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 1 2 3 0.5\n1 0 0 1 2 3 0.5\n0 1 0 1 2 3 0.5\n3 0 1 2\n";
  const Mesh m = parse_mesh(ply, MeshFormat::ply, "c.ply");
  EXPECT_EQ(loss_message(m, MeshFormat::obj), "OBJ cannot hold vertex colours, PLY property vertex.quality of c.ply; write .ply");
  const Mesh g = parse_mesh("g part\nusemtl steel\ns 1\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 2\n", MeshFormat::obj, "g.obj");
  EXPECT_EQ(loss_message(g, MeshFormat::ply),
            "PLY cannot hold polylines (l), groups (g), materials (usemtl, mtllib), smoothing groups (s) of g.obj; write .obj");
  const Mesh flat = parse_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\nvn 0 0 1\nvn 1 0 0\nf 1//1 2//1 3//1\nf 2//2 4//2 3//2\n",
                               MeshFormat::obj, "flat.obj");
  EXPECT_EQ(loss_message(flat, MeshFormat::ply), "PLY cannot hold per-corner normals (vn) of flat.obj; write .obj");
  std::string stl(80, ' ');
  stl += std::string("\x01\x00\x00\x00", 4) + std::string(48, '\0') + std::string("\x01\x00", 2);
  const Mesh s = parse_mesh(stl, MeshFormat::stl, "s.stl");
  EXPECT_EQ(loss_message(s, MeshFormat::off), "OFF cannot hold STL attribute bytes (often colours) of s.stl; write .stl");
}

TEST(MeshConvertTest, off_and_obj_convert_both_ways) {
  const Mesh off = parse_mesh("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0.5 0 0.6 0.8\n3 0 1 2\n", MeshFormat::off, "n.off");
  const Mesh obj = parse_mesh(serialize_mesh(off, MeshFormat::obj), MeshFormat::obj, "n.obj");
  const Mesh back = parse_mesh(serialize_mesh(obj, MeshFormat::off), MeshFormat::off, "m.off");
  EXPECT_EQ(back.positions, off.positions);
  EXPECT_EQ(back.normals, off.normals);
  EXPECT_EQ(back.corner_positions, off.corner_positions);
}

}  // namespace
}  // namespace warpkit

namespace warpkit {
namespace {

// Regressions found by random mutation of the fixtures.
TEST(MeshConvertTest, keyword_without_a_name_is_kept) {
  const std::string text = "#c\nmtllib \no\t\nusemtl  \n";
  const Mesh m = parse_mesh(text, MeshFormat::obj, "k.obj");
  EXPECT_EQ(m.material_libraries, std::vector<std::string>{""});
  EXPECT_EQ(serialize_mesh(m, MeshFormat::obj), text);
}

TEST(MeshConvertTest, empty_mesh_converts_to_a_readable_file) {
  const Mesh off = parse_mesh("OFF\n0 0 0\n", MeshFormat::off, "e.off");
  for (MeshFormat f : {MeshFormat::obj, MeshFormat::ply, MeshFormat::stl}) {
    const Mesh back = parse_mesh(serialize_mesh(off, f), f, "e");
    EXPECT_EQ(back.vertex_count(), 0u) << format_name(f);
  }
}

TEST(MeshConvertTest, values_a_format_cannot_hold_are_refused) {
  std::string stl(80, ' ');
  stl += std::string("\x01\x00\x00\x00", 4) + std::string(50, '\0');
  Mesh m = parse_mesh(stl, MeshFormat::stl, "big.stl");
  m.positions[4] = 1e39;  // beyond float
  EXPECT_EQ(loss_message(m, MeshFormat::stl), "binary STL of big.stl cannot hold 1e+39 (beyond the float range); write .obj");
  Mesh ply = parse_mesh("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty int z\nend_header\n1 2 3\n",
                        MeshFormat::ply, "f.ply");
  ply.positions[0] = -1e39;
  EXPECT_EQ(loss_message(ply, MeshFormat::ply), "PLY float property vertex.x of f.ply cannot hold -1e+39 (beyond the float range); write .obj");
  ply.positions[0] = 1;
  ply.positions[2] = 3.5;
  EXPECT_EQ(loss_message(ply, MeshFormat::ply),
            "PLY vertex property z of f.ply is int and cannot hold 3.5; write .obj or convert the file to float properties");
  ply.positions[2] = 4;
  EXPECT_EQ(parse_mesh(serialize_mesh(ply, MeshFormat::ply), MeshFormat::ply, "g.ply").positions[2], 4.0);
  m.positions[4] = std::numeric_limits<double>::infinity();
  try {
    serialize_mesh(m, MeshFormat::obj);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write big.stl: vertex 1 is not finite (inf)");
  }
}

}  // namespace
}  // namespace warpkit
