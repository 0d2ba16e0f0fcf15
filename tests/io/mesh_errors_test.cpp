// The catalogue of malformed mesh files: each gets exactly one error line (file, line or byte
// offset, what is wrong), and reading-then-writing it leaves no output file behind.
// docs/errors.md ("Mesh files") lists the same messages.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

#include "io/mesh_test_support.h"
#include "warpkit/core/errors.h"
#include "warpkit/io/atomic_file.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit {
namespace {

struct BadInput {
  const char* name;
  MeshFormat format;
  std::string bytes;
  std::string error;  ///< exact what(), for a file called m.<ext>
};

std::string binary_ply_header(const std::string& elements) {
  return "ply\nformat binary_little_endian 1.0\n" + elements + "end_header\n";
}
std::string le32(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
std::string lef(float v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

std::string eight_vertices_then_face_at_line_12() {
  std::string s;
  for (int i = 0; i < 8; ++i) s += "v " + std::to_string(i) + " 0 0\n";
  s += "# three\n# comment\n# lines\nf 1 2 9\n";
  return s;
}

std::string face_with_too_many_indices() {
  std::string s = "v 0 0 0\nf";
  for (std::size_t i = 0; i <= kMaxFaceCorners; ++i) s += " 1";
  return s + "\n";
}

std::string binary_stl_with_nan() {
  std::string s(80, ' ');
  s += le32(1);
  s += lef(0) + lef(0) + lef(1);              // normal
  s += lef(0) + lef(std::nanf("")) + lef(0);  // first vertex: y is NaN (byte 84 + 16)
  s += lef(1) + lef(0) + lef(0) + lef(0) + lef(1) + lef(0);
  return s + std::string(2, '\0');
}

const std::string kTriangleOff = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
const std::string kAsciiPlyHead =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
    "z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

std::vector<BadInput> catalogue() {
  const MeshFormat obj = MeshFormat::obj, ply = MeshFormat::ply, stl = MeshFormat::stl,
                   off = MeshFormat::off;
  return {
      // --- OBJ ---
      {"obj empty", obj, "", "m.obj: empty file"},
      {"obj NUL byte", obj, std::string("v 0 0 0\nv 1 0 0\n# a comment\nv 0 1 \0\n", 36),
       "m.obj:4: NUL byte: not a text OBJ"},
      {"obj invalid UTF-8", obj, "v 1 \xf6 3\n", "m.obj:1: expected a number, got \"\\xf6\""},
      {"obj control character", obj, "v 1 2\x01 3\n", "m.obj:1: expected a number, got \"2\\x01\""},
      {"obj long token cut", obj, "v 1 " + std::string(31, 'a') + "\xc3\xa9 3\n",
       "m.obj:1: expected a number, got \"" + std::string(31, 'a') + "…\""},
      {"obj not a number", obj, "v 1 abc 3\n", "m.obj:1: expected a number, got \"abc\""},
      {"obj plus minus", obj, "v 1 +-2 3\n", "m.obj:1: expected a number, got \"+-2\""},
      {"obj truncated vertex", obj, "v 0 0 0\nv 1 2", "m.obj:2: vertex needs 3 coordinates, got 2"},
      {"obj five numbers", obj, "v 1 2 3 4 5\n",
       "m.obj:1: vertex needs 3, 4 (x y z w) or 6-7 (x y z r g b [a]) numbers, got 5"},
      {"obj too many numbers", obj, "v 1 2 3 4 5 6 7 8\n",
       "m.obj:1: too many numbers on a vertex line (at most 7)"},
      {"obj nan", obj, "v 0 0 0\nv nan 0 0\n", "m.obj:2: vertex coordinate is not finite: \"nan\""},
      {"obj inf normal", obj, "vn 0 inf 0\n", "m.obj:1: normal is not finite: \"inf\""},
      {"obj overflowing number", obj, "vt 1e999\n",
       "m.obj:1: texture coordinate is not finite: \"1e999\""},
      {"obj normal with 2 numbers", obj, "vn 0 1\n", "m.obj:1: normal needs 3 numbers, got 2"},
      {"obj normal with 5 numbers", obj, "vn 0 1 0 0 0\n",
       "m.obj:1: normal needs 3 numbers, got 5"},
      {"obj vt with 4 numbers", obj, "vt 0 1 0 0\n",
       "m.obj:1: too many numbers on a texture coordinate line (at most 3)"},
      {"obj empty vt", obj, "vt\n", "m.obj:1: texture coordinate needs 1 to 3 numbers, got 0"},
      {"obj zero index", obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
       "m.obj:4: face index 0 is invalid (OBJ indices start at 1)"},
      {"obj index out of range", obj, eight_vertices_then_face_at_line_12(),
       "m.obj:12: face index 9 out of range (8 vertices)"},
      {"obj relative index out of range", obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 -1 -2\n",
       "m.obj:4: face index -4 out of range (3 vertices)"},
      {"obj uv index out of range", obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n",
       "m.obj:5: face texture index 2 out of range (1 texture coordinates)"},
      {"obj normal index out of range", obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n",
       "m.obj:4: face normal index 1 out of range (0 normals)"},
      {"obj face with 2 vertices", obj, "v 0 0 0\nv 1 0 0\nf 1 2\n",
       "m.obj:3: face needs at least 3 vertices, got 2"},
      {"obj bad corner", obj, "v 0 0 0\nf 1/1/1/1 1 1\n", "m.obj:2: bad face vertex \"1/1/1/1\""},
      {"obj corner not a number", obj, "v 0 0 0\nf a 1 1\n", "m.obj:2: bad face vertex \"a\""},
      {"obj absurd index", obj, "v 0 0 0\nf 1 1 99999999999999999999\n",
       "m.obj:2: bad face vertex \"99999999999999999999\""},
      {"obj absurd corner count", obj, face_with_too_many_indices(),
       "m.obj:2: face has more than 1000000 vertices"},
      {"obj line with one vertex", obj, "v 0 0 0\nl 1\n",
       "m.obj:2: line needs at least 2 vertices, got 1"},
      {"obj line with a normal", obj, "v 0 0 0\nl 1//1 1\n", "m.obj:2: bad line vertex \"1//1\""},
      {"obj point out of range", obj, "v 0 0 0\np 2\n",
       "m.obj:2: point index 2 out of range (1 vertices)"},
      // --- PLY ---
      {"ply empty", ply, "", "m.ply: empty file"},
      {"ply bad magic", ply, "plx\nformat ascii 1.0\n", "m.ply:1: expected \"ply\", got \"plx\""},
      {"ply unknown format", ply, "ply\nformat binary_middle_endian 1.0\nend_header\n",
       "m.ply:2: unknown format \"binary_middle_endian\""},
      {"ply missing end_header", ply, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n",
       "m.ply: header has no end_header"},
      {"ply unknown property type", ply,
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n",
       "m.ply:4: unknown property type \"quad\""},
      {"ply float list length", ply,
       "ply\nformat ascii 1.0\nelement face 1\nproperty list float int "
       "vertex_indices\nend_header\n",
       "m.ply:4: list length type \"float\" is not an integer type"},
      {"ply property before element", ply, "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
       "m.ply:3: property before any element"},
      {"ply bad count", ply, "ply\nformat ascii 1.0\nelement vertex many\nend_header\n",
       "m.ply:3: bad element count \"many\""},
      {"ply no z", ply,
       "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nend_header\n",
       "m.ply:3: element vertex has no property z"},
      {"ply 10^12 vertices in 1 KB", ply,
       binary_ply_header(
           "element vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z\n") +
           std::string(1000, '\0'),
       "m.ply:3: element vertex declares 1000000000000 records (at least 12000000000000 bytes) but "
       "only 1000 bytes follow the header"},
      {"ply truncated binary list", ply,
       binary_ply_header("element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                         "element face 1\nproperty list uchar int vertex_indices\n") +
           std::string(36, '\0') + "\x03" + le32(0) + le32(1),
       "m.ply: byte 205: list of 3 items runs past the end of the file"},
      {"ply binary index out of range", ply,
       binary_ply_header("element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                         "element face 1\nproperty list uchar int vertex_indices\n") +
           std::string(36, '\0') + "\x03" + le32(0) + le32(1) + le32(7),
       "m.ply: byte 214: face vertex index 7 out of range (3 vertices)"},
      {"ply binary nan", ply,
       binary_ply_header(
           "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n") +
           lef(0) + lef(0) + lef(std::nanf("")),
       "m.ply: byte 123: vertex property z is not finite"},
      {"ply ascii not a number", ply, kAsciiPlyHead + "0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n",
       "m.ply:11: expected a number, got \"x\""},
      {"ply ascii index out of range", ply, kAsciiPlyHead + "0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n",
       "m.ply:13: face vertex index 5 out of range (3 vertices)"},
      {"ply ascii face of 2", ply, kAsciiPlyHead + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
       "m.ply:13: face needs at least 3 vertices, got 2"},
      {"ply ascii truncated", ply, kAsciiPlyHead + "0 0 0\n1 0 0\n0 1 0\n3 0 1      \n",
       "m.ply:13: file ends inside element face record 0 (of 1)"},
      {"ply ascii nan", ply, kAsciiPlyHead + "0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n",
       "m.ply:11: vertex property z is not finite"},
      {"ply NUL in header", ply, std::string("ply\nformat ascii 1.0\ncomment \0\n", 31),
       "m.ply:3: NUL byte: not a text PLY"},
      {"ply NUL on line 1", ply, std::string("ply\0\n", 5), "m.ply:1: NUL byte: not a text PLY"},
      {"ply NUL in ascii data", ply,
       kAsciiPlyHead + "0 0 0\n1 0 0" + std::string(1, '\0') + "\n0 1 0\n3 0 1 2\n",
       "m.ply:11: NUL byte: not a text PLY"},
      {"ply invalid UTF-8 type", ply,
       "ply\nformat ascii 1.0\nelement vertex 0\nproperty qu\xe4"
       "d x\n",
       "m.ply:4: unknown property type \"qu\\xe4d\""},
      // --- STL ---
      {"stl empty", stl, "", "m.stl: empty file"},
      {"stl NUL in ascii", stl, std::string("solid x\nfacet normal 0 0 1\n\0outer loop\n", 39),
       "m.stl:3: NUL byte: not a text STL"},
      {"stl too short", stl, std::string(50, 'x'),
       "m.stl: byte 0: binary STL needs 84 bytes (80-byte header and triangle count), the file has "
       "50"},
      {"stl wrong count", stl, std::string(80, ' ') + le32(3) + std::string(50, '\0'),
       "m.stl: byte 80: binary STL declares 3 triangles (234 bytes) but the file has 134 bytes"},
      {"stl binary nan", stl, binary_stl_with_nan(),
       "m.stl: byte 100: vertex coordinate is not finite"},
      {"stl truncated ascii", stl, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n",
       "m.stl:4: file ends inside a facet"},
      {"stl typo", stl, "solid x\nfacet normal 0 0 1\nouter loop\nvertx 0 0 0\n",
       "m.stl:4: expected \"vertex\", got \"vertx\""},
      {"stl ascii nan", stl, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 NaN 0\n",
       "m.stl:4: vertex coordinate is not finite: \"NaN\""},
      {"stl four vertices", stl,
       "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nvertex "
       "1 1 0\n",
       "m.stl:7: facet has more than 3 vertices, STL needs 3"},
      {"stl no endsolid", stl, "solid x\n", "m.stl:1: file ends before \"endsolid\""},
      {"stl short vertex", stl, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n",
       "m.stl:4: vertex needs 3 coordinates, got 2"},
      // --- OFF ---
      {"off empty", off, "", "m.off: empty file"},
      {"off NUL byte", off, kTriangleOff + std::string("3 0 1\0 2\n", 9),
       "m.off:6: NUL byte: not a text OFF"},
      {"off bad keyword", off, "OFX\n3 1 0\n", "m.off:1: expected \"OFF\", got \"OFX\""},
      {"off binary", off, "OFF BINARY\n", "m.off:1: binary OFF is not supported"},
      {"off bad counts", off, "OFF\nx 1 0\n",
       "m.off:2: expected vertex, face and edge counts, got \"x 1 0\""},
      {"off huge counts", off, "OFF\n1000000000000 1 0\n0 0 0\n",
       "m.off:2: header declares 1000000000000 vertices and 1 faces, more than the 6 bytes that "
       "follow can hold"},
      {"off truncated", off, "OFF\n2 0 0\n0 0 0\n# padding padding\n",
       "m.off:4: file ends after 1 of 2 vertices"},
      {"off short vertex", off, "OFF\n1 0 0\n0 0 # comment after 2 numbers\n",
       "m.off:3: vertex needs 3 numbers, got 2"},
      {"off nan", off, "OFF\n1 0 0\n0 inf 0\n",
       "m.off:3: vertex coordinate is not finite: \"inf\""},
      {"off index out of range", off, kTriangleOff + "3 0 1 3\n",
       "m.off:6: face index 3 out of range (3 vertices)"},
      {"off face short", off, kTriangleOff + "4 0 1 2\n",
       "m.off:6: face declares 4 vertices but lists 3"},
      {"off face of 2", off, kTriangleOff + "2 0 1\n# padding\n",
       "m.off:6: face needs at least 3 vertices, got 2"},
      {"off absurd face", off, kTriangleOff + "2000000 0 1 2\n",
       "m.off:6: face has 2000000 vertices (at most 1000000)"},
  };
}

TEST(MeshErrorsTest, each_malformed_input_gets_its_exact_error) {
  for (const BadInput& bad : catalogue()) {
    const std::string name = std::string("m.") + format_name(bad.format);
    try {
      parse_mesh(bad.bytes, bad.format, name);
      ADD_FAILURE() << bad.name << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), bad.error) << bad.name;
      EXPECT_EQ(e.file(), name) << bad.name;
    }
  }
}

TEST(MeshErrorsTest, reading_a_malformed_file_writes_no_output) {
  testing::ScratchDir dir;
  for (const BadInput& bad : catalogue()) {
    const std::string in = dir.file(std::string("m.") + format_name(bad.format));
    const std::string out = dir.file("out.obj");
    write_file_atomically(in, bad.bytes);
    try {
      write_mesh(read_mesh(in), out);
      ADD_FAILURE() << bad.name << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), dir.path() + "/" + bad.error) << bad.name;
    }
    EXPECT_FALSE(testing::file_exists(out)) << bad.name;
    EXPECT_EQ(dir.files().size(), 1u) << bad.name << ": only the input remains, no temporary file";
    ::unlink(in.c_str());
  }
}

TEST(MeshErrorsTest, unknown_extension_and_missing_file) {
  EXPECT_EQ(format_from_path("Mesh.OBJ"), MeshFormat::obj);
  EXPECT_EQ(format_from_path("a.b/part.Stl"), MeshFormat::stl);
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([] { format_from_path("mesh.txt"); }),
            "mesh.txt: unknown mesh format (the name must end in .obj, .ply, .stl, .off, .gltf or .glb)");
  EXPECT_EQ(message([] { format_from_path("dir.obj/mesh"); }),
            "dir.obj/mesh: unknown mesh format (the name must end in .obj, .ply, .stl, .off, .gltf or .glb)");
  EXPECT_EQ(message([] { read_mesh("/nonexistent/missing.obj"); }),
            "/nonexistent/missing.obj: cannot open: No such file or directory");
  testing::ScratchDir dir;
  EXPECT_EQ(message([&] { write_mesh(Mesh(), dir.file("out.xyz")); }),
            dir.file("out.xyz") +
                ": unknown mesh format (the name must end in .obj, .ply, .stl, .off, .gltf or .glb)");
  EXPECT_TRUE(dir.files().empty());
}

}  // namespace
}  // namespace warpkit
