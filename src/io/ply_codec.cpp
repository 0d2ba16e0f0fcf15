// PLY property encodings (binary, either byte order, and ascii) and record layout (ply_codec.h).
#include "io/ply_codec.h"

#include <cmath>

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
