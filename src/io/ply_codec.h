#pragma once
/// \file ply_codec.h (internal)
/// PLY property values in their binary and ascii encodings, and the layout of records: what the
/// PLY reader (ply_reader.cpp) and writer (ply_writer.cpp) share.

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/mesh_source.h"

namespace warpkit::mesh_io_detail {

inline std::size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::int8:
    case PlyType::uint8:
      return 1;
    case PlyType::int16:
    case PlyType::uint16:
      return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32:
      return 4;
    case PlyType::float64:
      return 8;
  }
  return 1;
}
inline bool is_integer(PlyType t) { return t != PlyType::float32 && t != PlyType::float64; }

/// The type's name as written in headers ("uchar", "float", …).
const char* type_name(PlyType t);
/// A header's type name (either spelling: "uchar" or "uint8"); false if unknown.
bool parse_type(std::string_view s, PlyType& t);

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
constexpr bool kHostBigEndian = true;
#else
constexpr bool kHostBigEndian = false;
#endif

/// The n-byte unsigned integer at p in the file's byte order (memcpy + swap: no alignment needed).
inline std::uint64_t load_bits(const unsigned char* p, std::size_t n, bool big) {
  const bool swap = big != kHostBigEndian;
  switch (n) {
    case 1:
      return p[0];
    case 2: {
      std::uint16_t u;
      std::memcpy(&u, p, 2);
      return swap ? __builtin_bswap16(u) : u;
    }
    case 4: {
      std::uint32_t u;
      std::memcpy(&u, p, 4);
      return swap ? __builtin_bswap32(u) : u;
    }
    default: {
      std::uint64_t u;
      std::memcpy(&u, p, 8);
      return swap ? __builtin_bswap64(u) : u;
    }
  }
}
inline void store_bits(char* p, std::uint64_t u, std::size_t n, bool big) {
  for (std::size_t k = 0; k < n; ++k)
    p[big ? n - 1 - k : k] = static_cast<char>((u >> (8 * k)) & 0xff);
}

inline double load_value(const unsigned char* p, PlyType t, bool big) {
  const std::uint64_t u = load_bits(p, type_size(t), big);
  switch (t) {
    case PlyType::int8:
      return static_cast<std::int8_t>(u);
    case PlyType::uint8:
      return static_cast<std::uint8_t>(u);
    case PlyType::int16:
      return static_cast<std::int16_t>(u);
    case PlyType::uint16:
      return static_cast<std::uint16_t>(u);
    case PlyType::int32:
      return static_cast<std::int32_t>(u);
    case PlyType::uint32:
      return static_cast<std::uint32_t>(u);
    case PlyType::float32: {
      const auto bits = static_cast<std::uint32_t>(u);
      float f;
      std::memcpy(&f, &bits, 4);
      return f;
    }
    case PlyType::float64: {
      double d;
      std::memcpy(&d, &u, 8);
      return d;
    }
  }
  return 0;
}

/// A changed value in the property's own type. \throw LossError for an integer property that
/// cannot hold it exactly.
void check_integer(const Mesh& mesh, const PlyProperty& prop, double v);
/// Stores `v` at p in the property's binary type and byte order (checked as check_integer does).
void store_value(const Mesh& mesh, char* p, const PlyProperty& prop, bool big, double v);
/// `v` as ascii text of the property's type (checked as check_integer does).
std::string value_text(const Mesh& mesh, const PlyProperty& prop, double v);

/// Bulk conversion of whole fixed-size binary records (the fast path of reading and writing;
/// load_value and store_value are the per-property path it must agree with bit for bit).
/// decode_column: the property of type `t` at byte `offset` of `count` records of `stride` bytes
/// from `records`, as doubles into out[k · out_stride]. Returns false when a value is not finite
/// (out is then filled anyway; the caller reports the first such value by the per-property path).
bool decode_column(const unsigned char* records, std::size_t stride, std::size_t offset,
                   std::size_t count, PlyType t, bool big, double* out, std::size_t out_stride);
/// encode_column: in[k · in_stride] stored into the property `prop` at byte `offset` of each
/// of `count` records of `stride` bytes at `records`, as store_value stores it (and checked
/// as it checks: LossError).
void encode_column(const Mesh& mesh, const PlyProperty& prop, bool big, const double* in,
                   std::size_t in_stride, std::size_t count, char* records, std::size_t stride,
                   std::size_t offset);

/// Byte offsets (binary) or token indices (ascii) of the slots of a variable-size vertex record.
void walk_binary_record(const MeshSource& s, std::size_t record, std::size_t* slot_offset);
void walk_ascii_record(const MeshSource& s, std::size_t record, int* slot_token);
/// Where the data after the header starts (as the parser found it).
std::size_t data_begin(const MeshSource& s);
/// One record of `el` starting at `at`: its end (binary: past its bytes; ascii: past its last
/// token) and, per property, where it starts and ends (ascii: its tokens, lists with their items).
std::size_t walk_record(const MeshSource& s, const PlyElement& el, std::size_t at,
                        std::vector<std::pair<std::size_t, std::size_t>>* spans);
/// Start of the next record after a record ending at `end` (ascii: past the whitespace).
std::size_t next_record(const MeshSource& s, std::size_t end);

}  // namespace warpkit::mesh_io_detail
