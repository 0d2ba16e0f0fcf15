// PLY reading and lossless writing in all three encodings, with extra elements and properties,
// list properties, mixed float/double coordinates, and big-endian data.
#include <gtest/gtest.h>

#include <charconv>
#include <cstring>

#include "io/mesh_support_check.h"
#include "io/mesh_test_support.h"
#include "warpkit/core/rig.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit {
namespace {

// float properties hold the deformed value rounded to float: compare with float(expected).
// Normals in float: the float rounding of a unit vector, plus the library/test formula difference.
constexpr double kFloatNormalTolerance = 1e-7;

enum class Encoding { ascii, little, big };

const char* format_line(Encoding e) {
  return e == Encoding::ascii ? "ascii" : e == Encoding::little ? "binary_little_endian" : "binary_big_endian";
}

/// Builds records in any encoding: numbers as text (ascii) or bytes in the given byte order.
class PlyWriter {
 public:
  explicit PlyWriter(Encoding e) : e_(e) {}
  template <class T>
  PlyWriter& put(T v) {
    if (e_ == Encoding::ascii) {
      if (!line_.empty()) line_ += ' ';
      if constexpr (sizeof(T) == 1) line_ += std::to_string(static_cast<int>(v));
      else if constexpr (std::is_floating_point_v<T>) {
        char buf[32];
        line_.append(buf, std::to_chars(buf, buf + 32, v).ptr);
      } else line_ += std::to_string(v);
      return *this;
    }
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (std::size_t k = 0; k < sizeof(T); ++k) data_ += static_cast<char>(b[e_ == Encoding::big ? sizeof(T) - 1 - k : k]);
    return *this;
  }
  PlyWriter& end_record() {
    if (e_ == Encoding::ascii) {
      data_ += line_ + "\n";
      line_.clear();
    }
    return *this;
  }
  const std::string& data() const { return data_; }

 private:
  Encoding e_;
  std::string line_, data_;
};

struct SampleVertex {
  float x, y;
  double z;
  float nx, ny, nz;
  unsigned char r, g, b;
  float quality, u, v;
};
const SampleVertex kVertices[4] = {
    {0.f, 0.f, 0.5, 0.f, 0.f, 1.f, 255, 0, 0, 0.25f, 0.f, 0.f},
    {1.f, 0.f, 0.5, 0.f, 0.6f, 0.8f, 0, 255, 0, 0.5f, 1.f, 0.f},
    {1.f, 1.f, 0.5, 0.f, 0.f, -1.f, 0, 0, 255, 0.75f, 1.f, 1.f},
    {0.f, 1.f, 0.1, 1.f, 0.f, 0.f, 9, 9, 9, 1.f, 0.f, 1.f},
};

/// Fixed-size vertex records, an extra face property, an extra element.
std::string sample_ply(Encoding e) {
  std::string h = std::string("ply\nformat ") + format_line(e) + " 1.0\ncomment made by hand\nobj_info generator test\n" +
                  "element vertex 4\nproperty float x\nproperty float y\nproperty double z\n"
                  "property float nx\nproperty float ny\nproperty float nz\n"
                  "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                  "property float quality\nproperty float s\nproperty float t\n"
                  "element face 2\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
                  "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  PlyWriter w(e);
  for (const SampleVertex& v : kVertices)
    w.put(v.x).put(v.y).put(v.z).put(v.nx).put(v.ny).put(v.nz).put(v.r).put(v.g).put(v.b).put(v.quality).put(v.u).put(v.v).end_record();
  w.put<unsigned char>(3).put<int>(0).put<int>(1).put<int>(2).put<unsigned char>(7).end_record();
  w.put<unsigned char>(4).put<int>(0).put<int>(1).put<int>(2).put<int>(3).put<unsigned char>(8).end_record();
  w.put<int>(0).put<int>(2).end_record();
  return h + w.data();
}

/// Variable-size vertex records: a list property before the coordinates.
std::string list_vertex_ply(Encoding e) {
  std::string h = std::string("ply\nformat ") + format_line(e) + " 1.0\n" +
                  "element vertex 3\nproperty list uchar float weights\nproperty double x\nproperty double y\n"
                  "property double z\nelement face 1\nproperty list uchar uint vertex_index\nend_header\n";
  PlyWriter w(e);
  const double xyz[3][3] = {{0.1, 0.2, 0.3}, {1.0 / 3.0, 2.5, -1e-300}, {-7.0, 8.0, 9.0}};
  for (int i = 0; i < 3; ++i) {
    w.put<unsigned char>(static_cast<unsigned char>(i));
    for (int k = 0; k < i; ++k) w.put<float>(0.5f * static_cast<float>(k));
    w.put(xyz[i][0]).put(xyz[i][1]).put(xyz[i][2]).end_record();
  }
  w.put<unsigned char>(3).put<unsigned>(0).put<unsigned>(1).put<unsigned>(2).end_record();
  return h + w.data();
}

const Encoding kEncodings[3] = {Encoding::ascii, Encoding::little, Encoding::big};

TEST(PlyIoTest, reads_every_encoding_the_same) {
  for (Encoding e : kEncodings) {
    const Mesh m = parse_mesh(sample_ply(e), MeshFormat::ply, "sample.ply");
    EXPECT_EQ(m.encoding, format_line(e));
    ASSERT_EQ(m.vertex_count(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
      const SampleVertex& v = kVertices[i];
      EXPECT_EQ(m.positions[3 * i], v.x) << "vertex " << i;
      EXPECT_EQ(m.positions[3 * i + 1], v.y) << "vertex " << i;
      EXPECT_EQ(m.positions[3 * i + 2], v.z) << "vertex " << i;
      EXPECT_EQ(m.normals[3 * i + 1], v.ny) << "vertex " << i;
      EXPECT_EQ(m.uvs[2 * i + 1], v.v) << "vertex " << i;
    }
    EXPECT_EQ(m.normal_binding, AttributeBinding::per_vertex);
    EXPECT_EQ(m.uv_binding, AttributeBinding::per_vertex);
    EXPECT_EQ(m.face_count(), 2u);
    EXPECT_EQ(m.corner_positions, (std::vector<std::uint32_t>{0, 1, 2, 0, 1, 2, 3}));
    EXPECT_EQ(m.colored_vertices, 4u);
    EXPECT_EQ(m.comments, (std::vector<std::string>{"made by hand", "generator test"}));
    EXPECT_EQ(m.extra_data, (std::vector<std::string>{"PLY property vertex.quality", "PLY property face.flags", "PLY element edge"}));

    const Mesh l = parse_mesh(list_vertex_ply(e), MeshFormat::ply, "list.ply");
    EXPECT_EQ(l.positions[3], 1.0 / 3.0);
    EXPECT_EQ(l.positions[5], -1e-300);
    EXPECT_EQ(l.corner_positions, (std::vector<std::uint32_t>{0, 1, 2}));
  }
}

TEST(PlyIoTest, empty_rig_gives_back_the_same_bytes) {
  for (Encoding e : kEncodings) {
    for (const std::string& bytes : {sample_ply(e), list_vertex_ply(e)}) {
      Mesh m = parse_mesh(bytes, MeshFormat::ply, "sample.ply");
      deform_mesh(m, Rig());
      EXPECT_EQ(serialize_mesh(m, MeshFormat::ply), bytes) << format_line(e);
    }
  }
}

TEST(PlyIoTest, affine_warp_writes_positions_and_normals_in_their_own_types) {
  const testing::AffineMap map = testing::sample_affine();
  const MapWarp<testing::AffineMap> warp(map);
  for (Encoding e : kEncodings) {
    const std::string bytes = sample_ply(e);
    const Mesh original = parse_mesh(bytes, MeshFormat::ply, "sample.ply");
    Mesh m = original;
    deform_mesh(m, warp);
    const std::string written = serialize_mesh(m, MeshFormat::ply);
    const Mesh back = parse_mesh(written, MeshFormat::ply, "out.ply");
    for (std::size_t i = 0; i < 4; ++i) {
      const Vec3 p(original.positions[3 * i], original.positions[3 * i + 1], original.positions[3 * i + 2]);
      const Vec3 q = map.apply(p);
      // x, y are float properties, z is double.
      EXPECT_EQ(back.positions[3 * i], static_cast<float>(q.x())) << format_line(e) << " vertex " << i;
      EXPECT_EQ(back.positions[3 * i + 1], static_cast<float>(q.y())) << format_line(e) << " vertex " << i;
      EXPECT_EQ(back.positions[3 * i + 2], q.z()) << format_line(e) << " vertex " << i;
      const Vec3 n(original.normals[3 * i], original.normals[3 * i + 1], original.normals[3 * i + 2]);
      const Vec3 expected = testing::cofactor_normal(map.a, n);
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(back.normals[3 * i + a], expected[a], kFloatNormalTolerance) << format_line(e) << " vertex " << i;
      EXPECT_EQ(back.uvs[2 * i], original.uvs[2 * i]) << "uvs are not moved";
    }
    // Header and everything after the vertex records is unchanged.
    const std::size_t data = bytes.find("end_header\n") + 11;
    EXPECT_EQ(written.substr(0, data), bytes.substr(0, data));
    if (e != Encoding::ascii) {
      const std::size_t vertex_bytes = 4 * (4 + 4 + 8 + 12 + 3 + 12);
      EXPECT_EQ(written.size(), bytes.size());
      EXPECT_EQ(written.substr(data + vertex_bytes), bytes.substr(data + vertex_bytes));
      // Colour and quality bytes inside the vertex records too.
      for (std::size_t i = 0; i < 4; ++i) {
        const std::size_t record = data + i * 43;
        EXPECT_EQ(written.substr(record + 28, 15), bytes.substr(record + 28, 15)) << "vertex " << i;
      }
    } else {
      const std::vector<std::string> a = testing::split_lines(bytes), b = testing::split_lines(written);
      ASSERT_EQ(a.size(), b.size());
      const std::size_t header_lines = 24;
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (i >= header_lines && i < header_lines + 4) {  // vertex lines: colours, quality and uvs keep their text
          const auto tail = [](const std::string& s) {
            std::size_t p = 0;
            for (int k = 0; k < 6; ++k) p = s.find(' ', p) + 1;
            return s.substr(p);
          };
          EXPECT_EQ(tail(a[i]), tail(b[i])) << "line " << i + 1;
        } else {
          EXPECT_EQ(a[i], b[i]) << "line " << i + 1;
        }
      }
    }
  }
}

TEST(PlyIoTest, variable_size_vertex_records_are_rewritten_in_place) {
  const testing::AffineMap map = testing::sample_affine();
  const MapWarp<testing::AffineMap> warp(map);
  for (Encoding e : kEncodings) {
    const Mesh original = parse_mesh(list_vertex_ply(e), MeshFormat::ply, "list.ply");
    Mesh m = original;
    deform_mesh(m, warp);
    const Mesh back = parse_mesh(serialize_mesh(m, MeshFormat::ply), MeshFormat::ply, "out.ply");
    for (std::size_t i = 0; i < 3; ++i) {
      const Vec3 q = map.apply(Vec3(original.positions[3 * i], original.positions[3 * i + 1], original.positions[3 * i + 2]));
      for (int a = 0; a < 3; ++a) EXPECT_EQ(back.positions[3 * i + a], q[a]) << format_line(e) << " vertex " << i;
    }
  }
}

TEST(PlyIoTest, big_endian_and_little_endian_write_the_same_values) {
  const MapWarp<testing::AffineMap> warp(testing::sample_affine());
  Mesh little = parse_mesh(sample_ply(Encoding::little), MeshFormat::ply, "le.ply");
  Mesh big = parse_mesh(sample_ply(Encoding::big), MeshFormat::ply, "be.ply");
  deform_mesh(little, warp);
  deform_mesh(big, warp);
  const Mesh a = parse_mesh(serialize_mesh(little, MeshFormat::ply), MeshFormat::ply, "a.ply");
  const Mesh b = parse_mesh(serialize_mesh(big, MeshFormat::ply), MeshFormat::ply, "b.ply");
  for (std::size_t k = 0; k < a.positions.size(); ++k) EXPECT_EQ(a.positions[k], b.positions[k]) << "coordinate " << k;
  for (std::size_t k = 0; k < a.normals.size(); ++k) EXPECT_EQ(a.normals[k], b.normals[k]) << "normal coordinate " << k;
}

}  // namespace
}  // namespace warpkit
