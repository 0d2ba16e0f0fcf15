// PLY property encodings (binary, either byte order, and ascii) and record layout (ply_codec.h).
#include "io/ply_codec.h"

#include <cmath>
#include <limits>
#include <type_traits>

#include "core/branch_hint.h"

namespace warpkit::mesh_io_detail {

const char* type_name(PlyType t) {
  switch (t) {
    case PlyType::int8:
      return "char";
    case PlyType::uint8:
      return "uchar";
    case PlyType::int16:
      return "short";
    case PlyType::uint16:
      return "ushort";
    case PlyType::int32:
      return "int";
    case PlyType::uint32:
      return "uint";
    case PlyType::float32:
      return "float";
    case PlyType::float64:
      return "double";
  }
  return "?";
}

bool parse_type(std::string_view s, PlyType& t) {
  static const struct {
    const char* name;
    PlyType type;
  } kTypes[] = {
      {"char", PlyType::int8},      {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
      {"uint8", PlyType::uint8},    {"short", PlyType::int16},     {"int16", PlyType::int16},
      {"ushort", PlyType::uint16},  {"uint16", PlyType::uint16},   {"int", PlyType::int32},
      {"int32", PlyType::int32},    {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
      {"float", PlyType::float32},  {"float32", PlyType::float32}, {"double", PlyType::float64},
      {"float64", PlyType::float64}};
  for (const auto& k : kTypes)
    if (s == k.name) {
      t = k.type;
      return true;
    }
  return false;
}

namespace {

/// Range of an integer type, for checking values written into one.
void integer_range(PlyType t, double& lo, double& hi) {
  switch (t) {
    case PlyType::int8:
      lo = -128, hi = 127;
      break;
    case PlyType::uint8:
      lo = 0, hi = 255;
      break;
    case PlyType::int16:
      lo = -32768, hi = 32767;
      break;
    case PlyType::uint16:
      lo = 0, hi = 65535;
      break;
    case PlyType::int32:
      lo = -2147483648.0, hi = 2147483647.0;
      break;
    default:
      lo = 0, hi = 4294967295.0;
      break;
  }
}

}  // namespace

void check_integer(const Mesh& mesh, const PlyProperty& prop, double v) {
  double lo, hi;
  integer_range(prop.type, lo, hi);
  if (!(v == std::floor(v)) || v < lo || v > hi) {
    std::string text;
    append_number(text, v);
    throw LossError("PLY vertex property " + prop.name + " of " + mesh.source_name + " is " +
                    type_name(prop.type) + " and cannot hold " + text +
                    "; write .obj or convert the file to float properties");
  }
}

void store_value(const Mesh& mesh, char* p, const PlyProperty& prop, bool big, double v) {
  std::uint64_t u = 0;
  switch (prop.type) {
    case PlyType::float32: {
      const float f = checked_float(v, mesh, "PLY float property vertex.", &prop.name);
      std::uint32_t b;
      std::memcpy(&b, &f, 4);
      u = b;
      break;
    }
    case PlyType::float64:
      std::memcpy(&u, &v, 8);
      break;
    default:
      check_integer(mesh, prop, v);
      u = static_cast<std::uint64_t>(static_cast<std::int64_t>(v));
      break;
  }
  store_bits(p, u, type_size(prop.type), big);
}

std::string value_text(const Mesh& mesh, const PlyProperty& prop, double v) {
  std::string text;
  if (prop.type == PlyType::float32) {
    append_number(text, checked_float(v, mesh, "PLY float property vertex.", &prop.name));
  } else if (prop.type == PlyType::float64) {
    append_number(text, v);
  } else {
    check_integer(mesh, prop, v);
    text = std::to_string(static_cast<long long>(v));
  }
  return text;
}

namespace {

template <class U>
U byte_swap(U u) {
  if constexpr (sizeof(U) == 1) return u;
  if constexpr (sizeof(U) == 2) return static_cast<U>(__builtin_bswap16(u));
  if constexpr (sizeof(U) == 4) return __builtin_bswap32(u);
  if constexpr (sizeof(U) == 8) return __builtin_bswap64(u);
}
template <std::size_t N>
struct Bits;
template <>
struct Bits<1> {
  using type = std::uint8_t;
};
template <>
struct Bits<2> {
  using type = std::uint16_t;
};
template <>
struct Bits<4> {
  using type = std::uint32_t;
};
template <>
struct Bits<8> {
  using type = std::uint64_t;
};

/// The tight loop of decode_column for one value type; `Swap`: the file's byte order is not the
/// host's.
template <class T, bool Swap>
bool decode_loop(const unsigned char* p, std::size_t stride, std::size_t count, double* out,
                 std::size_t out_stride) {
  using U = typename Bits<sizeof(T)>::type;
  bool finite = true;
  for (std::size_t k = 0; k < count; ++k, p += stride) {
    U u;
    std::memcpy(&u, p, sizeof u);
    if constexpr (Swap) u = byte_swap(u);
    T v;
    std::memcpy(&v, &u, sizeof v);
    const double d = static_cast<double>(v);
    if constexpr (!std::is_integral_v<T>) finite &= std::isfinite(d);
    out[k * out_stride] = d;
  }
  return finite;
}

template <class T>
bool decode_typed(const unsigned char* p, std::size_t stride, std::size_t count, bool swap,
                  double* out, std::size_t out_stride) {
  return swap ? decode_loop<T, true>(p, stride, count, out, out_stride)
              : decode_loop<T, false>(p, stride, count, out, out_stride);
}

template <class T, bool Swap>
void encode_loop(const Mesh& mesh, const PlyProperty& prop, const double* in,
                 std::size_t in_stride, std::size_t count, char* p, std::size_t stride) {
  using U = typename Bits<sizeof(T)>::type;
  for (std::size_t k = 0; k < count; ++k, p += stride) {
    const double v = in[k * in_stride];
    T t;
    if constexpr (std::is_same_v<T, float>) {
      t = static_cast<float>(v);
      if (WARPKIT_UNLIKELY(std::isinf(t) && !std::isinf(v)))
        checked_float(v, mesh, "PLY float property vertex.", &prop.name);  // throws
    } else if constexpr (std::is_same_v<T, double>) {
      t = v;
    } else {
      // In range and integral (NaN fails both): else check_integer's LossError.
      if (WARPKIT_UNLIKELY(!(v >= static_cast<double>(std::numeric_limits<T>::min()) &&
                             v <= static_cast<double>(std::numeric_limits<T>::max()) &&
                             v == std::floor(v))))
        check_integer(mesh, prop, v);  // throws
      t = static_cast<T>(v);
    }
    U u;
    std::memcpy(&u, &t, sizeof u);
    if constexpr (Swap) u = byte_swap(u);
    std::memcpy(p, &u, sizeof u);
  }
}

template <class T>
void encode_typed(const Mesh& mesh, const PlyProperty& prop, bool swap, const double* in,
                  std::size_t in_stride, std::size_t count, char* p, std::size_t stride) {
  if (swap)
    encode_loop<T, true>(mesh, prop, in, in_stride, count, p, stride);
  else
    encode_loop<T, false>(mesh, prop, in, in_stride, count, p, stride);
}

}  // namespace

bool decode_column(const unsigned char* records, std::size_t stride, std::size_t offset,
                   std::size_t count, PlyType t, bool big, double* out, std::size_t out_stride) {
  const unsigned char* p = records + offset;
  const bool swap = big != kHostBigEndian;
  switch (t) {
    case PlyType::int8:
      return decode_typed<std::int8_t>(p, stride, count, swap, out, out_stride);
    case PlyType::uint8:
      return decode_typed<std::uint8_t>(p, stride, count, swap, out, out_stride);
    case PlyType::int16:
      return decode_typed<std::int16_t>(p, stride, count, swap, out, out_stride);
    case PlyType::uint16:
      return decode_typed<std::uint16_t>(p, stride, count, swap, out, out_stride);
    case PlyType::int32:
      return decode_typed<std::int32_t>(p, stride, count, swap, out, out_stride);
    case PlyType::uint32:
      return decode_typed<std::uint32_t>(p, stride, count, swap, out, out_stride);
    case PlyType::float32:
      return decode_typed<float>(p, stride, count, swap, out, out_stride);
    case PlyType::float64:
      return decode_typed<double>(p, stride, count, swap, out, out_stride);
  }
  return true;
}

void encode_column(const Mesh& mesh, const PlyProperty& prop, bool big, const double* in,
                   std::size_t in_stride, std::size_t count, char* records, std::size_t stride,
                   std::size_t offset) {
  char* p = records + offset;
  const bool swap = big != kHostBigEndian;
  switch (prop.type) {
    case PlyType::int8:
      return encode_typed<std::int8_t>(mesh, prop, swap, in, in_stride, count, p, stride);
    case PlyType::uint8:
      return encode_typed<std::uint8_t>(mesh, prop, swap, in, in_stride, count, p, stride);
    case PlyType::int16:
      return encode_typed<std::int16_t>(mesh, prop, swap, in, in_stride, count, p, stride);
    case PlyType::uint16:
      return encode_typed<std::uint16_t>(mesh, prop, swap, in, in_stride, count, p, stride);
    case PlyType::int32:
      return encode_typed<std::int32_t>(mesh, prop, swap, in, in_stride, count, p, stride);
    case PlyType::uint32:
      return encode_typed<std::uint32_t>(mesh, prop, swap, in, in_stride, count, p, stride);
    case PlyType::float32:
      return encode_typed<float>(mesh, prop, swap, in, in_stride, count, p, stride);
    case PlyType::float64:
      return encode_typed<double>(mesh, prop, swap, in, in_stride, count, p, stride);
  }
}

void walk_binary_record(const MeshSource& s, std::size_t record, std::size_t* slot_offset) {
  const auto* base = reinterpret_cast<const unsigned char*>(s.bytes.data());
  const PlyElement& el = s.elements[s.vertex_element];
  std::size_t at = record;
  for (std::size_t pi = 0; pi < el.properties.size(); ++pi) {
    const PlyProperty& prop = el.properties[pi];
    for (int slot = 0; slot < kSlotCount; ++slot)
      if (s.slot_property[slot] == static_cast<int>(pi)) slot_offset[slot] = at;
    if (!prop.is_list) {
      at += type_size(prop.type);
    } else {
      const auto n = static_cast<std::size_t>(load_value(base + at, prop.count_type, s.big_endian));
      at += type_size(prop.count_type) + n * type_size(prop.type);
    }
  }
}

void walk_ascii_record(const MeshSource& s, std::size_t record, int* slot_token) {
  const PlyElement& el = s.elements[s.vertex_element];
  const char* p = s.bytes.data() + record;
  const char* end = s.bytes.data() + s.bytes.size();
  int token = 0;
  const auto next = [&]() {
    while (p < end && is_blank(*p)) ++p;
    const char* b = p;
    while (p < end && !is_blank(*p)) ++p;
    return std::string_view(b, static_cast<std::size_t>(p - b));
  };
  for (std::size_t pi = 0; pi < el.properties.size(); ++pi) {
    const PlyProperty& prop = el.properties[pi];
    for (int slot = 0; slot < kSlotCount; ++slot)
      if (s.slot_property[slot] == static_cast<int>(pi)) slot_token[slot] = token;
    const std::string_view t = next();
    ++token;
    if (prop.is_list) {
      long long n = 0;
      parse_int(t.data(), t.data() + t.size(), n);
      for (long long q = 0; q < n; ++q) next();
      token += static_cast<int>(n);
    }
  }
}

std::size_t data_begin(const MeshSource& s) {
  LineReader reader(s.bytes);
  Line line;
  while (reader.next(line)) {
    const char* p = skip_space(line.begin, line.end);
    if (std::string_view(p, static_cast<std::size_t>(token_end(p, line.end) - p)) == "end_header")
      return reader.offset(reader.position());
  }
  return s.bytes.size();
}

std::size_t walk_record(const MeshSource& s, const PlyElement& el, std::size_t at,
                        std::vector<std::pair<std::size_t, std::size_t>>* spans) {
  const auto* base = reinterpret_cast<const unsigned char*>(s.bytes.data());
  const std::size_t size = s.bytes.size();
  if (spans) spans->clear();
  for (const PlyProperty& prop : el.properties) {
    if (s.binary) {
      const std::size_t begin = at;
      if (!prop.is_list) {
        at += type_size(prop.type);
      } else {
        const auto n =
            static_cast<std::size_t>(load_value(base + at, prop.count_type, s.big_endian));
        at += type_size(prop.count_type) + n * type_size(prop.type);
      }
      if (spans) spans->emplace_back(begin, at);
      continue;
    }
    const auto token = [&]() {
      while (at < size && is_blank(s.bytes[at])) ++at;
      const std::size_t begin = at;
      while (at < size && !is_blank(s.bytes[at])) ++at;
      return begin;
    };
    const std::size_t begin = token();
    if (prop.is_list) {
      long long n = 0;
      parse_int(s.bytes.data() + begin, s.bytes.data() + at, n);
      for (long long q = 0; q < n; ++q) token();
    }
    if (spans) spans->emplace_back(begin, at);
  }
  return at;
}

std::size_t next_record(const MeshSource& s, std::size_t end) {
  if (!s.binary)
    while (end < s.bytes.size() && is_blank(s.bytes[end])) ++end;
  return end;
}

}  // namespace warpkit::mesh_io_detail
