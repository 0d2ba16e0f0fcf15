// Binary PLY's bulk path (whole fixed-size vertex records converted a block at a time,
// decode_column / encode_column) against the per-property path it replaced, which still reads
// and writes records of variable size: the same vertex data with and without a list property
// must read to the same values and write the same value bytes, for every property type and both
// byte orders. Values are checked against the numbers the test wrote, decoded and encoded here
// with the test's own byte handling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "warpkit/core/errors.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit {
namespace {

struct Type {
  const char* name;
  std::size_t size;
  bool is_float;
  bool is_signed;
};
const Type kTypes[] = {{"char", 1, false, true},   {"uchar", 1, false, false},
                       {"short", 2, false, true},  {"ushort", 2, false, false},
                       {"int", 4, false, true},    {"uint", 4, false, false},
                       {"float", 4, true, true},   {"double", 8, true, true}};

constexpr int kVertices = 3000;  // more than two blocks of records

/// Value k of the file: small integers (exact in every type), negative only for signed types.
double value(int k, const Type& t) {
  const int v = (k * 37) % 100;
  return t.is_signed && k % 3 == 0 ? -v : v;
}

/// `v` in type t, `big`-endian or not, as the test encodes it.
std::string encode(double v, const Type& t, bool big) {
  unsigned char b[8];
  if (t.is_float && t.size == 4) {
    const float f = static_cast<float>(v);
    std::memcpy(b, &f, 4);
  } else if (t.is_float) {
    std::memcpy(b, &v, 8);
  } else {
    const auto i = static_cast<long long>(v);
    for (std::size_t k = 0; k < t.size; ++k) b[k] = static_cast<unsigned char>(i >> (8 * k));
  }
  std::string s(reinterpret_cast<const char*>(b), t.size);
  // The host is little-endian (x86, WebAssembly): reverse for big-endian files.
  if (big) std::reverse(s.begin(), s.end());
  return s;
}
double decode(const char* p, const Type& t, bool big) {
  std::string s(p, t.size);
  if (big) std::reverse(s.begin(), s.end());
  if (t.is_float && t.size == 4) {
    float f;
    std::memcpy(&f, s.data(), 4);
    return f;
  }
  if (t.is_float) {
    double d;
    std::memcpy(&d, s.data(), 8);
    return d;
  }
  unsigned long long u = 0;
  for (std::size_t k = 0; k < t.size; ++k) u |= static_cast<unsigned long long>(static_cast<unsigned char>(s[k])) << (8 * k);
  if (t.is_signed && (u >> (8 * t.size - 1)) & 1) return static_cast<double>(static_cast<long long>(u - (1ULL << (8 * t.size))));
  return static_cast<double>(u);
}

/// Vertex records: `uchar flag`, x y z of type t, with `list uchar int extra` (0 items) after
/// them when `variable` (which sends reading and writing down the per-property path).
std::string file(const Type& t, bool big, bool variable) {
  std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\ncomment bulk\nelement vertex " + std::to_string(kVertices) +
                  "\nproperty uchar flag\nproperty " + t.name + " x\nproperty " + t.name +
                  " y\nproperty " + t.name + " z\n" +
                  (variable ? "property list uchar int extra\n" : "") +
                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < kVertices; ++i) {
    s += static_cast<char>(i & 0x7f);
    for (int a = 0; a < 3; ++a) s += encode(value(3 * i + a, t), t, big);
    if (variable) s += '\0';
  }
  s += '\3' + encode(0, kTypes[4], big) + encode(1, kTypes[4], big) + encode(2, kTypes[4], big);
  return s;
}
std::size_t header_size(const std::string& s) { return s.find("end_header\n") + 11; }
std::size_t record_size(const Type& t, bool variable) { return 1 + 3 * t.size + (variable ? 1 : 0); }

TEST(PlyBulkTest, reads_every_type_and_byte_order_as_the_per_property_path) {
  for (const Type& t : kTypes)
    for (bool big : {false, true}) {
      SCOPED_TRACE(std::string(t.name) + (big ? " big-endian" : " little-endian"));
      const Mesh bulk = parse_mesh(file(t, big, false), MeshFormat::ply, "bulk.ply");
      const Mesh per = parse_mesh(file(t, big, true), MeshFormat::ply, "per.ply");
      ASSERT_EQ(bulk.positions.size(), 3u * kVertices);
      ASSERT_EQ(per.positions.size(), 3u * kVertices);
      for (int k = 0; k < 3 * kVertices; ++k) {
        ASSERT_EQ(bulk.positions[k], value(k, t)) << "value " << k;
        ASSERT_EQ(per.positions[k], value(k, t)) << "value " << k;
      }
    }
}

TEST(PlyBulkTest, writes_every_type_and_byte_order_as_the_per_property_path) {
  for (const Type& t : kTypes)
    for (bool big : {false, true}) {
      SCOPED_TRACE(std::string(t.name) + (big ? " big-endian" : " little-endian"));
      for (bool variable : {false, true}) {
        const std::string in = file(t, big, variable);
        Mesh m = parse_mesh(in, MeshFormat::ply, "m.ply");
        // Unchanged: byte for byte.
        EXPECT_EQ(serialize_mesh(m, MeshFormat::ply), in);
        // Every other value moved by an integral amount that stays in range of every type.
        for (int k = 0; k < 3 * kVertices; k += 2) m.positions[k] = value(k, t) + (t.is_signed ? -20 : 20);
        const std::string out = serialize_mesh(m, MeshFormat::ply);
        ASSERT_EQ(out.size(), in.size());
        const std::size_t h = header_size(in), r = record_size(t, variable);
        EXPECT_EQ(out.substr(0, h), in.substr(0, h));
        for (int i = 0; i < kVertices; ++i) {
          const char* rec = out.data() + h + i * r;
          ASSERT_EQ(rec[0], in[h + i * r]) << "flag of vertex " << i;
          for (int a = 0; a < 3; ++a)
            ASSERT_EQ(decode(rec + 1 + a * t.size, t, big), m.positions[3 * i + a])
                << "vertex " << i << " axis " << a << (variable ? " (per-property path)" : " (bulk path)");
        }
        const std::size_t tail = h + kVertices * r;
        EXPECT_EQ(out.substr(tail), in.substr(tail));
      }
    }
}

TEST(PlyBulkTest, float_rounding_and_loss_checks_as_the_per_property_path) {
  const Type& f = kTypes[6];
  for (bool big : {false, true}) {
    Mesh bulk = parse_mesh(file(f, big, false), MeshFormat::ply, "bulk.ply");
    Mesh per = parse_mesh(file(f, big, true), MeshFormat::ply, "per.ply");
    for (Mesh* m : {&bulk, &per})
      for (int k = 0; k < 3 * kVertices; ++k) m->positions[k] = 0.1 * k;  // rounded to float
    const std::string a = serialize_mesh(bulk, MeshFormat::ply), b = serialize_mesh(per, MeshFormat::ply);
    const std::size_t ha = header_size(a), hb = header_size(b);
    for (int i = 0; i < kVertices; ++i)
      for (int k = 0; k < 3; ++k)
        ASSERT_EQ(decode(a.data() + ha + i * 13 + 1 + 4 * k, f, big),
                  static_cast<float>(0.1 * (3 * i + k)))
            << "vertex " << i;
    for (int i = 0; i < kVertices; ++i)
      ASSERT_EQ(a.substr(ha + i * 13, 13), b.substr(hb + i * 14, 13)) << "vertex " << i;
    // Beyond the float range: the same LossError from both paths.
    bulk.positions[3 * 2500 + 1] = per.positions[3 * 2500 + 1] = 1e300;
    std::string bulk_error, per_error;
    try {
      serialize_mesh(bulk, MeshFormat::ply);
    } catch (const LossError& e) {
      bulk_error = e.what();
    }
    try {
      serialize_mesh(per, MeshFormat::ply);
    } catch (const LossError& e) {
      per_error = e.what();
    }
    EXPECT_EQ(bulk_error, "PLY float property vertex.y of bulk.ply cannot hold 1e+300 (beyond the float range); write .obj");
    EXPECT_EQ(per_error, "PLY float property vertex.y of per.ply cannot hold 1e+300 (beyond the float range); write .obj");
  }
  // An integer property cannot hold a fraction, from either path.
  const Type& i16 = kTypes[2];
  for (bool variable : {false, true}) {
    Mesh m = parse_mesh(file(i16, false, variable), MeshFormat::ply, "i.ply");
    m.positions[3 * 2100] = 0.5;
    EXPECT_THROW(serialize_mesh(m, MeshFormat::ply), LossError);
  }
}

TEST(PlyBulkTest, non_finite_value_reported_at_its_byte_in_any_block) {
  for (const Type& t : {kTypes[6], kTypes[7]})
    for (bool big : {false, true})
      for (int vertex : {0, 1023, 1024, 2999}) {
        std::string in = file(t, big, false);
        const std::size_t at = header_size(in) + vertex * record_size(t, false) + 1 + 2 * t.size;
        in.replace(at, t.size, encode(std::numeric_limits<double>::infinity(), t, big));
        try {
          parse_mesh(in, MeshFormat::ply, "m.ply");
          ADD_FAILURE() << "no error for vertex " << vertex;
        } catch (const InputError& e) {
          EXPECT_EQ(std::string(e.what()),
                    "m.ply: byte " + std::to_string(at) + ": vertex property z is not finite")
              << t.name << " vertex " << vertex;
        }
      }
}

TEST(PlyBulkTest, face_index_out_of_range_reported_at_its_byte) {
  for (bool big : {false, true}) {
    std::string in = file(kTypes[6], big, false);
    const std::size_t at = in.size() - 4;  // the face's third index
    in.replace(at, 4, encode(kVertices, kTypes[4], big));
    try {
      parse_mesh(in, MeshFormat::ply, "m.ply");
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), "m.ply: byte " + std::to_string(at) +
                                           ": face vertex index 3000 out of range (3000 vertices)");
    }
    in.replace(at, 4, encode(-1, kTypes[4], big));
    EXPECT_THROW(parse_mesh(in, MeshFormat::ply, "m.ply"), InputError);
  }
}

}  // namespace
}  // namespace warpkit
