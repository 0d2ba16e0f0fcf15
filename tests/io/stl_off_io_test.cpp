// STL (ascii, binary) and OFF (OFF, COFF, NOFF) reading and lossless writing.
#include <gtest/gtest.h>

#include <cstring>

#include "io/mesh_support_check.h"
#include "io/mesh_test_support.h"
#include "warpkit/core/rig.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit {
namespace {

// Binary STL holds floats: facet normals are computed in double and rounded to float.
constexpr double kFloatNormalTolerance = 1e-7;
// Ascii normals: the library's normalised cross product vs the test's cofactor formula.
constexpr double kNormalTolerance = 1e-14;

const char* const kAsciiStl =
    "solid part\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1.000000e+00 0 0\n"
    "      vertex 0 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0.000000e+00 -1.000000e+00 0.000000e+00\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 0 0\n"
    "      vertex 0 0 1\n"
    "    endloop\n"
    "  endfacet\n"
    "endsolid part\n";

void put_float(std::string& s, float f) {
  unsigned char b[4];
  std::memcpy(b, &f, 4);
  s.append(reinterpret_cast<const char*>(b), 4);
}

/// Two facets, a text header and attribute bytes 0x1234 on the second.
std::string binary_stl() {
  std::string s = "binary header written by a test";
  s.resize(80, ' ');
  s += std::string("\x02\x00\x00\x00", 4);
  const float facets[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}};
  for (int f = 0; f < 2; ++f) {
    for (float v : facets[f]) put_float(s, v);
    s += f == 0 ? std::string("\0\0", 2) : std::string("\x34\x12", 2);
  }
  return s;
}

Vec3 corner(const Mesh& m, std::size_t c) {
  const std::uint32_t v = m.corner_positions[c];
  return Vec3(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
}

TEST(StlIoTest, reads_ascii_and_binary_alike) {
  const Mesh a = parse_mesh(kAsciiStl, MeshFormat::stl, "a.stl");
  const Mesh b = parse_mesh(binary_stl(), MeshFormat::stl, "b.stl");
  EXPECT_EQ(a.encoding, "ascii");
  EXPECT_EQ(b.encoding, "binary_little_endian");
  ASSERT_EQ(a.positions.size(), 18u);
  ASSERT_EQ(b.positions.size(), 18u);
  for (std::size_t k = 0; k < 18; ++k) EXPECT_EQ(a.positions[k], b.positions[k]) << "coordinate " << k;
  EXPECT_EQ(a.face_count(), 2u);
  EXPECT_EQ(b.corner_positions, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(b.extra_data, std::vector<std::string>{"STL attribute bytes (often colours)"});
}

TEST(StlIoTest, empty_rig_gives_back_the_same_bytes) {
  for (const std::string& bytes : {std::string(kAsciiStl), binary_stl()}) {
    Mesh m = parse_mesh(bytes, MeshFormat::stl, "part.stl");
    deform_mesh(m, Rig());
    EXPECT_EQ(serialize_mesh(m, MeshFormat::stl), bytes);
  }
}

TEST(StlIoTest, facet_normals_are_recomputed_from_the_deformed_triangles) {
  const testing::AffineMap map = testing::sample_affine();
  const MapWarp<testing::AffineMap> warp(map);
  for (const std::string& bytes : {std::string(kAsciiStl), binary_stl()}) {
    const bool binary = bytes[0] == 'b';
    const Mesh original = parse_mesh(bytes, MeshFormat::stl, "part.stl");
    Mesh m = original;
    deform_mesh(m, warp);
    const std::string written = serialize_mesh(m, MeshFormat::stl);
    const Mesh back = parse_mesh(written, MeshFormat::stl, "out.stl");
    for (std::size_t c = 0; c < 6; ++c) {
      const Vec3 q = map.apply(corner(original, c));
      for (int a = 0; a < 3; ++a)
        EXPECT_EQ(corner(back, c)[a], binary ? static_cast<double>(static_cast<float>(q[a])) : q[a]) << "corner " << c;
    }
    // The facet normal of an affinely mapped triangle is cof(A)·n of the original one.
    const Vec3 original_normals[2] = {Vec3(0, 0, 1), Vec3(0, -1, 0)};
    for (int f = 0; f < 2; ++f) {
      const Vec3 expected = testing::cofactor_normal(map.a, original_normals[f]);
      Vec3 got;
      if (binary) {
        for (int a = 0; a < 3; ++a) {
          float v;
          std::memcpy(&v, written.data() + 84 + 50 * f + 4 * a, 4);
          got[a] = v;
        }
      } else {
        const std::vector<std::string> lines = testing::split_lines(written);
        std::sscanf(lines[1 + 7 * f].c_str(), " facet normal %lf %lf %lf", &got[0], &got[1], &got[2]);
      }
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(got[a], expected[a], binary ? kFloatNormalTolerance : kNormalTolerance) << "facet " << f;
    }
    if (binary) {
      EXPECT_EQ(written.substr(0, 84), bytes.substr(0, 84)) << "header and count";
      EXPECT_EQ(written.substr(84 + 48, 2), bytes.substr(84 + 48, 2));
      EXPECT_EQ(written.substr(84 + 98, 2), bytes.substr(84 + 98, 2)) << "attribute bytes";
    } else {
      testing::expect_same_lines_except(bytes, written, {"  facet normal", "      vertex"});
    }
  }
}

const char* const kOff =
    "OFF\n"
    "# a cube's corner\n"
    "4 2 0\n"
    "0 0 0\n"
    "1 0 0   # trailing comment\n"
    "1 1 0\n"
    "0 1 0.5\n"
    "3 0 1 2\n"
    "4 0 1 2 3 255 0 0\n";

const char* const kCoff =
    "COFF 3 1 3\n"
    "0 0 0 255 0 0 255\n"
    "1 0 0 0 255 0 255\n"
    "0 1 0 0 0 255 255\n"
    "3 0 1 2 0.5 0.5 0.5 1\n";

const char* const kNoff =
    "NOFF\r\n"
    "3 1 0\r\n"
    "0 0 0 0 0 1\r\n"
    "1 0 0 0 0.6 0.8\r\n"
    "0 1 0 1 0 0\r\n"
    "3 0 1 2\r\n";

TEST(OffIoTest, reads_variants) {
  const Mesh m = parse_mesh(kOff, MeshFormat::off, "a.off");
  EXPECT_EQ(m.vertex_count(), 4u);
  EXPECT_EQ(m.face_count(), 2u);
  EXPECT_EQ(m.corner_positions, (std::vector<std::uint32_t>{0, 1, 2, 0, 1, 2, 3}));
  EXPECT_EQ(m.colored_faces, 1u);
  EXPECT_EQ(m.comments, (std::vector<std::string>{"a cube's corner", "trailing comment"}));
  EXPECT_EQ(m.positions[11], 0.5);
  const Mesh c = parse_mesh(kCoff, MeshFormat::off, "c.off");
  EXPECT_EQ(c.colored_vertices, 3u);
  EXPECT_EQ(c.colored_faces, 1u);
  const Mesh n = parse_mesh(kNoff, MeshFormat::off, "n.off");
  EXPECT_EQ(n.normal_binding, AttributeBinding::per_vertex);
  EXPECT_EQ(n.normals[4], 0.6);
}

TEST(OffIoTest, empty_rig_gives_back_the_same_bytes) {
  for (const char* bytes : {kOff, kCoff, kNoff}) {
    Mesh m = parse_mesh(bytes, MeshFormat::off, "a.off");
    deform_mesh(m, Rig());
    EXPECT_EQ(serialize_mesh(m, MeshFormat::off), bytes);
  }
}

TEST(OffIoTest, affine_warp_moves_positions_and_normals) {
  const testing::AffineMap map = testing::sample_affine();
  const MapWarp<testing::AffineMap> warp(map);
  for (const char* bytes : {kOff, kCoff, kNoff}) {
    const Mesh original = parse_mesh(bytes, MeshFormat::off, "a.off");
    Mesh m = original;
    deform_mesh(m, warp);
    const std::string written = serialize_mesh(m, MeshFormat::off);
    const Mesh back = parse_mesh(written, MeshFormat::off, "out.off");
    for (std::size_t i = 0; i < original.vertex_count(); ++i) {
      const Vec3 q = map.apply(Vec3(original.positions[3 * i], original.positions[3 * i + 1], original.positions[3 * i + 2]));
      for (int a = 0; a < 3; ++a) EXPECT_EQ(back.positions[3 * i + a], q[a]) << "vertex " << i;
    }
    for (std::size_t i = 0; i < original.normal_count(); ++i) {
      const Vec3 expected = testing::cofactor_normal(
          map.a, Vec3(original.normals[3 * i], original.normals[3 * i + 1], original.normals[3 * i + 2]));
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(back.normals[3 * i + a], expected[a], kNormalTolerance) << "normal " << i;
    }
    // Colours, comments and face lines keep their text: only the leading numbers change.
    const std::vector<std::string> a = testing::split_lines(bytes), b = testing::split_lines(written);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::size_t hash = a[i].find('#');
      if (hash != std::string::npos) EXPECT_EQ(a[i].substr(hash), b[i].substr(b[i].find('#'))) << "line " << i + 1;
    }
    EXPECT_EQ(a.back(), b.back());
    EXPECT_EQ(a[a.size() - 2], b[b.size() - 2]);
  }
}

}  // namespace
}  // namespace warpkit
