// OBJ reading and lossless writing: every feature of the format comes back byte for byte;
// a warp changes exactly the numbers it must.
#include <gtest/gtest.h>

#include <memory>

#include "io/mesh_support_check.h"
#include "io/mesh_test_support.h"
#include "warpkit/core/rig.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit {
namespace {

using testing::AffineMap;
using testing::ParabolicMap;

// Positions are written with shortest round-trip digits and re-read: exact.
// Normals: the library's cross-product cofactor vs the test's det·A⁻ᵀ differ by rounding only.
constexpr double kNormalTolerance = 1e-14;

/// Every OBJ feature warpkit keeps: comments, mtllib/usemtl, o/g/s, v with w and colours, vt with
/// 1-3 numbers, vn, all four f forms, relative indices, quads, l, p, free-form and unknown
/// statements, trailing whitespace, a final line without a newline.
const char* const kEveryFeature =
    "# exported by a tool\n"
    "mtllib cube.mtl\n"
    "o Cube\n"
    "v 0 0 0\n"
    "v 1.0 0 0 1.0\n"
    "v 1 1 0 0.5 0.25 1\n"
    "v 0 1 0 0.5 0.25 1 0.75\n"
    "v 0 0 1   \t\n"
    "v 1 0 1\n"
    "v 1 1 1\n"
    "v 0.000 1e0 +1\n"
    "vt 0 0\n"
    "vt 1\n"
    "vt 1 1 0\n"
    "vt 0 1\n"
    "vn 0 0 -1\n"
    "vn 0 0 1\n"
    "vn 0 -1 0\n"
    "vp 0.5 0.5\n"
    "g side bottom\n"
    "usemtl red\n"
    "s 1\n"
    "f 1/1/1 4/4/1 3/3/1 2/2/1\n"
    "f 5//2 6//2 7//2 8//2\n"
    "s off\n"
    "f -8/-4/-1 -7/-3/-1 -3/-2/-1 -4/-1/-1\n"
    "f 2 3 7 6\n"
    "f 1/1 5/2 8/3 4/4\n"
    "l 1 2 3\n"
    "l 5/1 6/2\n"
    "p 7 8\n"
    "curv 0 1 1 2\n"
    "unknown_statement with text   \n"
    "g\n"
    "#trailing comment\n"
    "f 3 4 8 7";

std::string with_crlf(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\n') out += '\r';
    out += c;
  }
  return out;
}

TEST(ObjIoTest, reads_every_feature) {
  const Mesh m = parse_mesh(kEveryFeature, MeshFormat::obj, "cube.obj");
  EXPECT_EQ(m.vertex_count(), 8u);
  EXPECT_EQ(m.uv_count(), 4u);
  EXPECT_EQ(m.normal_count(), 3u);
  EXPECT_EQ(m.face_count(), 6u);
  EXPECT_EQ(m.corner_count(), 24u);
  EXPECT_EQ(m.lines, 2u);
  EXPECT_EQ(m.points, 1u);
  EXPECT_EQ(m.colored_vertices, 2u);
  EXPECT_EQ(m.objects, std::vector<std::string>{"Cube"});
  EXPECT_EQ(m.groups, (std::vector<std::string>{"side", "bottom"}));
  EXPECT_EQ(m.materials, std::vector<std::string>{"red"});
  EXPECT_EQ(m.material_libraries, std::vector<std::string>{"cube.mtl"});
  EXPECT_EQ(m.smoothing_statements, 2u);
  EXPECT_EQ(m.comments, (std::vector<std::string>{"exported by a tool", "trailing comment"}));
  EXPECT_EQ(m.extra_data, (std::vector<std::string>{"vertex weights (v x y z w)", "3D texture coordinates (vt u v w)",
                                                    "OBJ statement 'vp'", "OBJ statement 'curv'",
                                                    "OBJ statement 'unknown_statement'"}));
  EXPECT_EQ(m.normal_binding, AttributeBinding::per_corner);
  EXPECT_EQ(m.uv_binding, AttributeBinding::per_corner);
  // Relative indices (face 2) resolve against what is defined so far.
  const std::vector<std::uint32_t> positions2(m.corner_positions.begin() + 8, m.corner_positions.begin() + 12);
  const std::vector<std::uint32_t> uvs2(m.corner_uvs.begin() + 8, m.corner_uvs.begin() + 12);
  const std::vector<std::uint32_t> normals2(m.corner_normals.begin() + 8, m.corner_normals.begin() + 12);
  EXPECT_EQ(positions2, (std::vector<std::uint32_t>{0, 1, 5, 4}));
  EXPECT_EQ(uvs2, (std::vector<std::uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(normals2, (std::vector<std::uint32_t>{2, 2, 2, 2}));
  // f v/vt and f v: no normal; f v//vn: no uv; vt with one number has v = 0.
  EXPECT_EQ(m.corner_normals[16], kNoIndex);
  EXPECT_EQ(m.corner_uvs[4], kNoIndex);
  EXPECT_EQ(m.uvs[2], 1.0);
  EXPECT_EQ(m.uvs[3], 0.0);
  const double last[3] = {0.0, 1.0, 1.0};
  for (int a = 0; a < 3; ++a) EXPECT_EQ(m.positions[21 + a], last[a]) << "coordinate " << a;
}

TEST(ObjIoTest, empty_rig_gives_back_the_same_bytes) {
  for (const std::string& text : {std::string(kEveryFeature), with_crlf(kEveryFeature), std::string(kEveryFeature) + "\n"}) {
    Mesh m = parse_mesh(text, MeshFormat::obj, "cube.obj");
    deform_mesh(m, Rig());
    EXPECT_EQ(serialize_mesh(m, MeshFormat::obj), text);
  }
}

TEST(ObjIoTest, affine_warp_moves_positions_and_normals_exactly) {
  const AffineMap map = testing::sample_affine();
  const MapWarp<AffineMap> warp(map);
  for (const std::string& text : {std::string(kEveryFeature), with_crlf(kEveryFeature)}) {
    const Mesh original = parse_mesh(text, MeshFormat::obj, "cube.obj");
    Mesh m = original;
    deform_mesh(m, warp);
    EXPECT_EQ(m.normal_count(), original.normal_count()) << "a constant Jacobian never splits a normal";
    const std::string written = serialize_mesh(m, MeshFormat::obj);
    const Mesh back = parse_mesh(written, MeshFormat::obj, "out.obj");
    ASSERT_EQ(back.vertex_count(), original.vertex_count());
    for (std::size_t i = 0; i < original.vertex_count(); ++i) {
      const Vec3 p(original.positions[3 * i], original.positions[3 * i + 1], original.positions[3 * i + 2]);
      const Vec3 expected = map.apply(p);
      for (int a = 0; a < 3; ++a) EXPECT_EQ(back.positions[3 * i + a], expected[a]) << "vertex " << i << " axis " << a;
    }
    for (std::size_t i = 0; i < original.normal_count(); ++i) {
      const Vec3 n(original.normals[3 * i], original.normals[3 * i + 1], original.normals[3 * i + 2]);
      const Vec3 expected = testing::cofactor_normal(map.a, n);
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(back.normals[3 * i + a], expected[a], kNormalTolerance) << "normal " << i;
    }
    // Everything but the v and vn lines is unchanged, in order.
    testing::expect_same_lines_except(text, written, {"v ", "vn "});
  }
}

TEST(ObjIoTest, shared_normal_is_split_where_the_jacobian_differs) {
  const ParabolicMap map;
  const MapWarp<ParabolicMap> warp(map);
  const Mesh original = parse_mesh(kEveryFeature, MeshFormat::obj, "cube.obj");
  Mesh m = original;
  deform_mesh(m, warp);
  // vn 1 and vn 2 are each used at x = 0 (J = I: unchanged) and x = 1 (tilted): one new normal
  // each. vn 3 = (0, −1, 0) is the same for every x: no split.
  EXPECT_EQ(m.normal_count(), 5u);
  const Mesh back = parse_mesh(serialize_mesh(m, MeshFormat::obj), MeshFormat::obj, "out.obj");
  ASSERT_EQ(back.corner_count(), original.corner_count());
  for (std::size_t c = 0; c < original.corner_count(); ++c) {
    if (original.corner_normals[c] == kNoIndex) {
      EXPECT_EQ(back.corner_normals[c], kNoIndex) << "corner " << c;
      continue;
    }
    const std::uint32_t v = original.corner_positions[c];
    const Vec3 p(original.positions[3 * v], original.positions[3 * v + 1], original.positions[3 * v + 2]);
    const std::uint32_t k = original.corner_normals[c];
    const Vec3 n(original.normals[3 * k], original.normals[3 * k + 1], original.normals[3 * k + 2]);
    const Vec3 expected = testing::cofactor_normal(map.jacobian(p), n);
    const std::uint32_t kb = back.corner_normals[c];
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(back.normals[3 * kb + a], expected[a], kNormalTolerance) << "corner " << c;
    const Vec3 q = map.apply(p);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(back.positions[3 * v + a], q[a]) << "corner " << c;
  }
}

TEST(ObjIoTest, byte_order_mark_is_skipped_and_kept) {
  const std::string text = "\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  Mesh m = parse_mesh(text, MeshFormat::obj, "bom.obj");
  EXPECT_EQ(m.vertex_count(), 3u);
  EXPECT_TRUE(m.extra_data.empty());
  EXPECT_EQ(serialize_mesh(m, MeshFormat::obj), text);
  m.positions[0] = 0.5;
  EXPECT_EQ(serialize_mesh(m, MeshFormat::obj), "\xEF\xBB\xBFv 0.5 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
}

TEST(ObjIoTest, forward_references_are_checked_at_the_end) {
  const Mesh m = parse_mesh("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", MeshFormat::obj, "late.obj");
  EXPECT_EQ(m.face_count(), 1u);
}

}  // namespace
}  // namespace warpkit
