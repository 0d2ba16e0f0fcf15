// Writing refined meshes (refine.h): OBJ keeps every statement in place and puts each face's
// pieces where it was; OFF and PLY likewise (counts rewritten, other data kept); STL, and a PLY
// with vertex properties refinement cannot interpolate, get fresh files (or refuse).
#include <gtest/gtest.h>

#include <sstream>

#include "support/mesh_checks.h"
#include "warpkit/core/errors.h"
#include "warpkit/core/rig.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/rig.h"
#include "warpkit/mesh/refine.h"

namespace warpkit {
namespace {

// Faces in z = 0 are not moved by a twist about z (θ = 0 there); the tall face is.
const char* const kGroups =
    "# two groups\n"
    "mtllib m.mtl\n"
    "v 0 0 0\n"
    "v 1 0 0\n"
    "v 1 1 0\n"
    "v 0 1 0\n"
    "v 0 0 1\n"
    "vt 0 0\n"
    "vt 1 0\n"
    "vt 1 1\n"
    "vn 0 0 1\n"
    "g top\n"
    "usemtl red\n"
    "s 1\n"
    "f 1/1/1 2/2/1 3/3/1\n"
    "# middle comment\n"
    "g side\n"
    "usemtl blue\n"
    "f 1/1/1 3/3/1 4/1/1 # a quad in all but name\n"
    "f 1/1 2/2 5/3 # tall\n"
    "s off\n";

Rig twist() {
  return parse_rig(R"({"deformers": [{"type": "twist", "axis": "z", "rate": 2}]})", "twist.json");
}

/// The lines of `text` without the v/vt/vn/f ones (what must stay as it was, in order).
std::string skeleton(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind("v ", 0) != 0 && line.rfind("vt ", 0) != 0 && line.rfind("vn ", 0) != 0 &&
        line.rfind("f ", 0) != 0)
      out += line + "\n";
  return out;
}

TEST(RefineIoTest, obj_keeps_statements_in_place_and_pieces_where_the_face_was) {
  Mesh mesh = parse_mesh(kGroups, MeshFormat::obj, "groups.obj");
  const Rig rig = twist();
  const RefineStats stats = refine_for_warp(mesh, rig, {0.01});
  ASSERT_GT(stats.added_vertices, 0u);
  deform_mesh(mesh, rig);
  const std::string out = serialize_mesh(mesh, MeshFormat::obj);
  EXPECT_EQ(skeleton(out), skeleton(kGroups)) << out;
  // The untouched faces keep their text; the tall one's pieces follow the quad in group side,
  // its comment on the first of them; new v lines follow the last v, new vt the last vt.
  EXPECT_NE(out.find("s 1\nf 1/1/1 2/2/1 3/3/1\n# middle comment\n"), std::string::npos) << out;
  EXPECT_NE(out.find("usemtl blue\nf 1/1/1 3/3/1 4/1/1 # a quad in all but name\nf "),
            std::string::npos)
      << out;
  EXPECT_NE(out.find(" # tall\nf "), std::string::npos) << out;
  EXPECT_NE(out.find("\nv 0 0 1\nv "), std::string::npos) << out;
  EXPECT_NE(out.find("\nvt 1 1\nvt "), std::string::npos) << out;
  EXPECT_NE(out.find("\ns off\n"), std::string::npos) << out;
  // It reads back as the refined, deformed mesh.
  expect_same_geometry(parse_mesh(out, MeshFormat::obj, "back.obj"), mesh);
}

TEST(RefineIoTest, obj_refined_twice_still_writes_in_place) {
  Mesh mesh = parse_mesh(kGroups, MeshFormat::obj, "groups.obj");
  const Rig rig = twist();
  refine_for_warp(mesh, rig, {0.05});
  const std::size_t once = mesh.vertex_count();
  refine_for_warp(mesh, rig, {0.005});
  ASSERT_GT(mesh.vertex_count(), once);
  const std::string out = serialize_mesh(mesh, MeshFormat::obj);
  EXPECT_EQ(skeleton(out), skeleton(kGroups)) << out;
  const Mesh back = parse_mesh(out, MeshFormat::obj, "back.obj");
  EXPECT_EQ(back.positions, mesh.positions);
  EXPECT_EQ(back.corner_positions, mesh.corner_positions);
}

TEST(RefineIoTest, obj_rewrites_relative_faces_after_the_new_vertices) {
  // Vertices and faces interleaved, later faces by relative index: inserting v lines after the
  // last v would change what -1 means, so those faces are written with absolute indices.
  const char* const text =
      "v 0 0 0\nv 1 0 0\nv 0 0 1\nf -3 -2 -1\nv 2 0 0\nv 3 0 0\nv 2 0 1\nf -3 -2 -1\n";
  Mesh mesh = parse_mesh(text, MeshFormat::obj, "rel.obj");
  const Rig rig = twist();
  refine_for_warp(mesh, rig, {0.01});
  deform_mesh(mesh, rig);
  const Mesh back = parse_mesh(serialize_mesh(mesh, MeshFormat::obj), MeshFormat::obj, "back.obj");
  EXPECT_EQ(back.positions, mesh.positions);
  EXPECT_EQ(back.corner_positions, mesh.corner_positions);
}

TEST(RefineIoTest, off_keeps_comments_and_untouched_faces_and_copies_face_colours) {
  const char* const text =
      "OFF\n# made by hand\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n"
      "4 0 1 2 3 0.5 0.5 0.5 # flat\n3 0 1 4 1 0 0 # tall\n";
  Mesh mesh = parse_mesh(text, MeshFormat::off, "t.off");
  const Rig rig = twist();
  refine_for_warp(mesh, rig, {0.01});
  ASSERT_GT(mesh.vertex_count(), 5u);
  deform_mesh(mesh, rig);
  const std::string out = serialize_mesh(mesh, MeshFormat::off);
  const std::string counts =
      std::to_string(mesh.vertex_count()) + " " + std::to_string(mesh.face_count()) + " 0\n";
  EXPECT_EQ(out.rfind("OFF\n# made by hand\n" + counts + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n", 0), 0u)
      << out;
  EXPECT_NE(out.find("\n4 0 1 2 3 0.5 0.5 0.5 # flat\n3 "), std::string::npos) << out;
  EXPECT_NE(out.find(" 1 0 0 # tall\n3 "), std::string::npos) << out;
  const std::size_t pieces = mesh.face_count() - 1;
  std::size_t coloured = 0;
  for (std::size_t at = out.find(" 1 0 0"); at != std::string::npos;
       at = out.find(" 1 0 0", at + 1))
    ++coloured;
  EXPECT_EQ(coloured, pieces) << out;
  const Mesh back = parse_mesh(out, MeshFormat::off, "back.off");
  EXPECT_EQ(back.positions, mesh.positions);
  EXPECT_EQ(back.corner_positions, mesh.corner_positions);
  EXPECT_EQ(back.colored_faces, mesh.face_count());
}

/// A PLY with a comment, face colours and an extra element, in `format`.
std::string coloured_ply(const std::string& format) {
  std::string text =
      "ply\nformat " + format +
      " 1.0\ncomment kept\nelement vertex 5\nproperty float x\n"
      "property float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\n"
      "property uchar red\nelement camera 1\nproperty float zoom\nend_header\n";
  const float v[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}};
  const int faces[2][5] = {{4, 0, 1, 2, 3}, {3, 0, 1, 4, 0}};
  if (format == "ascii") {
    text += "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n4 0 1 2 3 7\n3 0 1 4 9\n2.5\n";
    return text;
  }
  const auto raw = [&](const void* p, std::size_t n) {
    text.append(static_cast<const char*>(p), n);
  };
  for (const auto& p : v) raw(p, sizeof p);
  const unsigned char colour[2] = {7, 9};
  for (int f = 0; f < 2; ++f) {
    const unsigned char n = static_cast<unsigned char>(faces[f][0]);
    raw(&n, 1);
    raw(&faces[f][1], 4 * n);
    raw(&colour[f], 1);
  }
  const float zoom = 2.5f;
  raw(&zoom, 4);
  return text;
}

TEST(RefineIoTest, ply_keeps_header_comments_colours_and_other_elements) {
  for (const char* format : {"ascii", "binary_little_endian"}) {
    const std::string text = coloured_ply(format);
    Mesh mesh = parse_mesh(text, MeshFormat::ply, "c.ply");
    const Rig rig = twist();
    refine_for_warp(mesh, rig, {0.01});
    ASSERT_GT(mesh.vertex_count(), 5u) << format;
    deform_mesh(mesh, rig);
    const std::string out = serialize_mesh(mesh, MeshFormat::ply);
    EXPECT_EQ(
        out.rfind("ply\nformat " + std::string(format) + " 1.0\ncomment kept\nelement vertex " +
                      std::to_string(mesh.vertex_count()) +
                      "\nproperty float x\nproperty float y\nproperty float z\n"
                      "element face " +
                      std::to_string(mesh.face_count()) + "\n",
                  0),
        0u)
        << format;
    const Mesh back = parse_mesh(out, MeshFormat::ply, "back.ply");
    EXPECT_EQ(back.encoding, mesh.encoding) << format;
    EXPECT_EQ(back.face_offsets, mesh.face_offsets) << format;
    EXPECT_EQ(back.corner_positions, mesh.corner_positions) << format;
    EXPECT_EQ(back.colored_faces, mesh.face_count()) << format;
    EXPECT_EQ(back.extra_data, mesh.extra_data) << format;
    // Float properties: the positions come back rounded to float.
    ASSERT_EQ(back.positions.size(), mesh.positions.size()) << format;
    for (std::size_t k = 0; k < back.positions.size(); ++k)
      EXPECT_EQ(back.positions[k], static_cast<double>(static_cast<float>(mesh.positions[k])))
          << format << " value " << k;
    if (std::string(format) == "ascii") {
      EXPECT_NE(out.find("\n4 0 1 2 3 7\n3 "), std::string::npos) << out;  // the quad untouched
      EXPECT_NE(out.find(" 9\n2.5\n"), std::string::npos)
          << out;  // colour on the last piece, camera kept
    }
  }
}

TEST(RefineIoTest, stl_gets_a_fresh_file_and_what_ply_cannot_hold_is_refused) {
  const Rig rig = twist();
  Mesh stl = parse_mesh(
      "solid t\nfacet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 "
      "1\nendloop\n"
      "endfacet\nendsolid t\n",
      MeshFormat::stl, "t.stl");
  refine_for_warp(stl, rig, {0.01});
  deform_mesh(stl, rig);
  const Mesh stl_back =
      parse_mesh(serialize_mesh(stl, MeshFormat::stl), MeshFormat::stl, "back.stl");
  EXPECT_EQ(stl_back.face_count(), stl.face_count());
  EXPECT_GT(stl_back.face_count(), 1u);

  // What the fresh file cannot hold is refused, not dropped.
  Mesh extra = parse_mesh(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "property float quality\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 1\n1 0 0 2\n0 0 1 3\n3 0 1 2\n",
      MeshFormat::ply, "q.ply");
  refine_for_warp(extra, rig, {0.01});
  try {
    serialize_mesh(extra, MeshFormat::ply);
    ADD_FAILURE() << "expected LossError";
  } catch (const LossError& e) {
    EXPECT_EQ(
        std::string(e.what()).rfind("PLY cannot hold PLY property vertex.quality of q.ply", 0), 0u)
        << e.what();
  }
}

}  // namespace
}  // namespace warpkit
