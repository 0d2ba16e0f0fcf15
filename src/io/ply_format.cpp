// PLY (ascii, binary_little_endian, binary_big_endian) reading and lossless writing.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "io/mesh_source.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit::mesh_io_detail {
namespace {

std::size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::int8: case PlyType::uint8: return 1;
    case PlyType::int16: case PlyType::uint16: return 2;
    case PlyType::int32: case PlyType::uint32: case PlyType::float32: return 4;
    case PlyType::float64: return 8;
  }
  return 1;
}
bool is_integer(PlyType t) { return t != PlyType::float32 && t != PlyType::float64; }

const char* type_name(PlyType t) {
  switch (t) {
    case PlyType::int8: return "char";
    case PlyType::uint8: return "uchar";
    case PlyType::int16: return "short";
    case PlyType::uint16: return "ushort";
    case PlyType::int32: return "int";
    case PlyType::uint32: return "uint";
    case PlyType::float32: return "float";
    case PlyType::float64: return "double";
  }
  return "?";
}

bool parse_type(std::string_view s, PlyType& t) {
  static const struct { const char* name; PlyType type; } kTypes[] = {
      {"char", PlyType::int8},     {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
      {"uint8", PlyType::uint8},   {"short", PlyType::int16},     {"int16", PlyType::int16},
      {"ushort", PlyType::uint16}, {"uint16", PlyType::uint16},   {"int", PlyType::int32},
      {"int32", PlyType::int32},   {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
      {"float", PlyType::float32}, {"float32", PlyType::float32}, {"double", PlyType::float64},
      {"float64", PlyType::float64}};
  for (const auto& k : kTypes)
    if (s == k.name) {
      t = k.type;
      return true;
    }
  return false;
}

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
constexpr bool kHostBigEndian = true;
#else
constexpr bool kHostBigEndian = false;
#endif

/// The n-byte unsigned integer at p in the file's byte order (memcpy + swap: no alignment needed).
inline std::uint64_t load_bits(const unsigned char* p, std::size_t n, bool big) {
  const bool swap = big != kHostBigEndian;
  switch (n) {
    case 1: return p[0];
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
void store_bits(char* p, std::uint64_t u, std::size_t n, bool big) {
  for (std::size_t k = 0; k < n; ++k) p[big ? n - 1 - k : k] = static_cast<char>((u >> (8 * k)) & 0xff);
}

double load_value(const unsigned char* p, PlyType t, bool big) {
  const std::uint64_t u = load_bits(p, type_size(t), big);
  switch (t) {
    case PlyType::int8: return static_cast<std::int8_t>(u);
    case PlyType::uint8: return static_cast<std::uint8_t>(u);
    case PlyType::int16: return static_cast<std::int16_t>(u);
    case PlyType::uint16: return static_cast<std::uint16_t>(u);
    case PlyType::int32: return static_cast<std::int32_t>(u);
    case PlyType::uint32: return static_cast<std::uint32_t>(u);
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

/// Range of an integer type, for checking values written into one.
void integer_range(PlyType t, double& lo, double& hi) {
  switch (t) {
    case PlyType::int8: lo = -128, hi = 127; break;
    case PlyType::uint8: lo = 0, hi = 255; break;
    case PlyType::int16: lo = -32768, hi = 32767; break;
    case PlyType::uint16: lo = 0, hi = 65535; break;
    case PlyType::int32: lo = -2147483648.0, hi = 2147483647.0; break;
    default: lo = 0, hi = 4294967295.0; break;
  }
}

/// A changed value in the property's own type. \throw LossError for an integer property that
/// cannot hold it exactly.
void check_integer(const Mesh& mesh, const PlyProperty& prop, double v) {
  double lo, hi;
  integer_range(prop.type, lo, hi);
  if (!(v == std::floor(v)) || v < lo || v > hi) {
    std::string text;
    append_number(text, v);
    throw LossError("PLY vertex property " + prop.name + " of " + mesh.source_name + " is " + type_name(prop.type) +
                    " and cannot hold " + text + "; write .obj or convert the file to float properties");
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
    case PlyType::float64: std::memcpy(&u, &v, 8); break;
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

class PlyParser {
 public:
  PlyParser(Mesh& mesh, MeshSource& source) : mesh_(mesh), source_(source), file_(mesh.source_name) {}

  void run() {
    const std::string& bytes = source_.bytes;
    if (bytes.empty()) throw InputError::in_file(file_, "empty file");
    header();
    check_sizes();
    if (source_.binary)
      binary_data();
    else
      ascii_data();
    if (mesh_.face_offsets.size() == 1) mesh_.face_offsets.clear();
    if (source_.slot_property[kNx] >= 0) mesh_.normal_binding = AttributeBinding::per_vertex;
    if (source_.slot_property[kU] >= 0) mesh_.uv_binding = AttributeBinding::per_vertex;
  }

 private:
  [[noreturn]] void fail_line(std::size_t line, const std::string& m) const { throw InputError::at_line(file_, line, m); }
  [[noreturn]] void fail_byte(std::size_t offset, const std::string& m) const { throw InputError::at_byte(file_, offset, m); }

  void header() {
    LineReader reader(source_.bytes);
    Line line;
    reader.next(line);
    const std::string_view first(line.begin, static_cast<std::size_t>(line.end - line.begin));
    if (first.find('\0') != std::string_view::npos) fail_line(1, "NUL byte: not a text PLY");
    if (first != "ply") fail_line(1, "expected \"ply\", got " + quoted(first));
    bool format_seen = false, ended = false;
    while (reader.next(line)) {
      if (std::memchr(line.begin, '\0', static_cast<std::size_t>(line.end - line.begin)))
        fail_line(line.number, "NUL byte: not a text PLY");
      const char* p = skip_space(line.begin, line.end);
      const char* e = line.end;
      const char* te = token_end(p, e);
      const std::string_view key(p, static_cast<std::size_t>(te - p));
      std::vector<std::string_view> words;
      for (const char* q = skip_space(te, e); q < e; q = skip_space(q, e)) {
        const char* qe = token_end(q, e);
        words.emplace_back(q, static_cast<std::size_t>(qe - q));
        q = qe;
      }
      const std::size_t n = line.number;
      if (key == "end_header") {
        ended = true;
        break;
      } else if (key == "comment" || key == "obj_info") {
        mesh_.comments.emplace_back(skip_space(te, e), e);
      } else if (key == "format") {
        if (words.size() != 2) fail_line(n, "expected \"format ascii|binary_little_endian|binary_big_endian 1.0\"");
        if (words[0] == "ascii") {
          source_.binary = false;
        } else if (words[0] == "binary_little_endian") {
          source_.binary = true;
        } else if (words[0] == "binary_big_endian") {
          source_.binary = source_.big_endian = true;
        } else {
          fail_line(n, "unknown format " + quoted(words[0]));
        }
        if (words[1] != "1.0") fail_line(n, "unsupported PLY version " + quoted(words[1]));
        format_seen = true;
      } else if (key == "element") {
        unsigned long long count = 0;
        if (words.size() != 2) fail_line(n, "expected \"element NAME COUNT\"");
        const auto r = std::from_chars(words[1].data(), words[1].data() + words[1].size(), count);
        if (r.ec != std::errc() || r.ptr != words[1].data() + words[1].size())
          fail_line(n, "bad element count " + quoted(words[1]));
        source_.elements.push_back({std::string(words[0]), count, {}, n});
      } else if (key == "property") {
        if (source_.elements.empty()) fail_line(n, "property before any element");
        PlyProperty prop;
        if (!words.empty() && words[0] == "list") {
          if (words.size() != 4) fail_line(n, "expected \"property list COUNT_TYPE ITEM_TYPE NAME\"");
          if (!parse_type(words[1], prop.count_type)) fail_line(n, "unknown property type " + quoted(words[1]));
          if (!parse_type(words[2], prop.type)) fail_line(n, "unknown property type " + quoted(words[2]));
          if (!is_integer(prop.count_type)) fail_line(n, "list length type " + quoted(words[1]) + " is not an integer type");
          prop.is_list = true;
          prop.name = std::string(words[3]);
        } else {
          if (words.size() != 2) fail_line(n, "expected \"property TYPE NAME\"");
          if (!parse_type(words[0], prop.type)) fail_line(n, "unknown property type " + quoted(words[0]));
          prop.name = std::string(words[1]);
        }
        source_.elements.back().properties.push_back(std::move(prop));
      } else if (p == e) {
        fail_line(n, "empty header line");
      } else {
        fail_line(n, "unknown header keyword " + quoted(key));
      }
    }
    if (!ended) throw InputError::in_file(file_, "header has no end_header");
    if (!format_seen) fail_line(line.number, "header has no format line");
    data_begin_ = reader.offset(reader.position());
    header_end_line_ = line.number;
    classify();
  }

  /// Finds the vertex and face elements and the properties warpkit reads; lists the rest.
  void classify() {
    bool vertex_found = false;
    for (std::size_t k = 0; k < source_.elements.size(); ++k) {
      PlyElement& el = source_.elements[k];
      if (el.properties.empty() && el.count > 0) fail_line(el.line, "element " + el.name + " has no properties");
      if (el.name == "vertex" && !vertex_found) {
        vertex_found = true;
        source_.vertex_element = k;
        vertex_count_ = el.count;
        for (std::size_t i = 0; i < el.properties.size(); ++i) {
          const std::string& name = el.properties[i].name;
          static const char* const kSlotNames[kSlotCount][3] = {
              {"x", "", ""}, {"y", "", ""}, {"z", "", ""}, {"nx", "", ""}, {"ny", "", ""}, {"nz", "", ""},
              {"u", "s", "texture_u"}, {"v", "t", "texture_v"}};
          int slot = -1;
          for (int s = 0; s < kSlotCount && slot < 0; ++s)
            for (const char* alias : kSlotNames[s])
              if (*alias && name == alias) slot = s;
          if (slot >= 0 && source_.slot_property[slot] < 0) {
            if (el.properties[i].is_list) fail_line(el.line, "vertex property " + name + " must not be a list");
            source_.slot_property[slot] = static_cast<int>(i);
          } else if (name == "red" || name == "green" || name == "blue" || name == "alpha" ||
                     name == "diffuse_red" || name == "diffuse_green" || name == "diffuse_blue") {
            vertex_colours_ = true;
          } else {
            mesh_.extra_data.push_back("PLY property vertex." + name);
          }
        }
        for (int s : {kX, kY, kZ})
          if (source_.slot_property[s] < 0)
            fail_line(el.line, std::string("element vertex has no property ") + "xyz"[s]);
        // Normals and uvs only as complete sets; a lone nx is extra data.
        for (int group : {kNx, kU}) {
          const int last = group == kNx ? kNz : kV;
          bool all = true;
          for (int s = group; s <= last; ++s) all &= source_.slot_property[s] >= 0;
          if (!all)
            for (int s = group; s <= last; ++s)
              if (source_.slot_property[s] >= 0) {
                mesh_.extra_data.push_back("PLY property vertex." + el.properties[source_.slot_property[s]].name);
                source_.slot_property[s] = -1;
              }
        }
      } else if (el.name == "face" && face_element_ < 0) {
        face_element_ = static_cast<int>(k);
        for (std::size_t i = 0; i < el.properties.size(); ++i) {
          const PlyProperty& prop = el.properties[i];
          if ((prop.name == "vertex_indices" || prop.name == "vertex_index") && prop.is_list && face_list_ < 0) {
            if (!is_integer(prop.type)) fail_line(el.line, "face vertex_indices must be an integer list");
            face_list_ = static_cast<int>(i);
          } else if (prop.name == "red" || prop.name == "green" || prop.name == "blue" || prop.name == "alpha") {
            face_colours_ = true;
          } else {
            mesh_.extra_data.push_back("PLY property face." + prop.name);
          }
        }
        if (face_list_ < 0) fail_line(el.line, "element face has no vertex_indices list");
      } else {
        mesh_.extra_data.push_back("PLY element " + el.name);
      }
    }
    if (!vertex_found) fail_line(header_end_line_, "header declares no vertex element");
  }

  /// Rejects counts the file cannot hold before anything is allocated for them.
  void check_sizes() {
    const std::size_t left = source_.bytes.size() - data_begin_;
    unsigned long long needed = 0;
    for (const PlyElement& el : source_.elements) {
      unsigned long long record = 0;
      for (const PlyProperty& p : el.properties)
        record += source_.binary ? type_size(p.is_list ? p.count_type : p.type) : 2;  // ascii: digit + separator
      const unsigned long long total = el.count * record;
      if ((record && el.count > left) || (record && total / record != el.count) || needed + total > left + 1) {
        fail_line(el.line, "element " + el.name + " declares " + std::to_string(el.count) + " records (at least " +
                               (record && total / record == el.count ? std::to_string(total) : std::string("2^64")) +
                               " bytes) but only " + std::to_string(left) + " bytes follow the header");
      }
      needed += total;
    }
  }

  void begin_vertices(const PlyElement& el) {
    if (el.count >= kNoIndex) fail_line(el.line, "more than 4294967294 vertices");
    mesh_.positions.resize(3 * el.count);
    if (source_.slot_property[kNx] >= 0) mesh_.normals.resize(3 * el.count);
    if (source_.slot_property[kU] >= 0) mesh_.uvs.resize(2 * el.count);
    if (vertex_colours_) mesh_.colored_vertices = el.count;
  }
  void begin_faces(const PlyElement& el) {
    mesh_.face_offsets.reserve(el.count + 1);
    // Most faces are triangles; the file size bounds the count, so this never over-allocates much.
    mesh_.corner_positions.reserve(3 * el.count);
    mesh_.face_offsets.push_back(0);
    if (face_colours_) mesh_.colored_faces = el.count;
  }

  /// Stores vertex i's slot value; `where` locates it for messages.
  template <class Fail>
  void vertex_value(std::size_t i, int slot, double v, const Fail& fail) {
    if (!std::isfinite(v)) fail(std::string("vertex property ") + vertex_props()[source_.slot_property[slot]].name + " is not finite");
    if (slot <= kZ) mesh_.positions[3 * i + slot] = v;
    else if (slot <= kNz) mesh_.normals[3 * i + slot - kNx] = v;
    else mesh_.uvs[2 * i + slot - kU] = v;
  }
  const std::vector<PlyProperty>& vertex_props() const { return source_.elements[source_.vertex_element].properties; }

  template <class Fail>
  void face_size_check(long long n, const Fail& fail) const {
    if (n < 3) fail("face needs at least 3 vertices, got " + std::to_string(n));
    if (static_cast<unsigned long long>(n) > kMaxFaceCorners)
      fail("face has " + std::to_string(n) + " vertices (at most " + std::to_string(kMaxFaceCorners) + ")");
  }
  template <class Fail>
  void face_index(long long index, const Fail& fail) {
    if (index < 0 || static_cast<unsigned long long>(index) >= vertex_count_) [[unlikely]]
      fail("face vertex index " + std::to_string(index) + " out of range (" + std::to_string(vertex_count_) + " vertices)");
    mesh_.corner_positions.push_back(static_cast<std::uint32_t>(index));
  }

  void binary_data() {
    const auto* base = reinterpret_cast<const unsigned char*>(source_.bytes.data());
    const std::size_t size = source_.bytes.size();
    std::size_t at = data_begin_;
    const bool big = source_.big_endian;
    for (std::size_t k = 0; k < source_.elements.size(); ++k) {
      const PlyElement& el = source_.elements[k];
      const bool is_vertex = k == source_.vertex_element;
      const bool is_face = static_cast<int>(k) == face_element_;
      bool fixed = true;
      std::size_t stride = 0;
      for (const PlyProperty& p : el.properties) {
        fixed &= !p.is_list;
        stride += type_size(p.type);
      }
      if (is_vertex) begin_vertices(el);
      if (is_face) begin_faces(el);
      if (fixed && !is_vertex) {  // skipped wholesale (sizes were checked against the file)
        at += el.count * stride;
        if (at > size) fail_byte(size, "file ends inside element " + el.name);
        continue;
      }
      if (is_vertex && fixed) {
        source_.vertex_data_begin = at;
        source_.vertex_stride = stride;
        if (el.count * stride > size - at)
          fail_byte(size, "file ends inside element vertex (" + std::to_string(el.count) + " records of " +
                              std::to_string(stride) + " bytes need " + std::to_string(el.count * stride) + ", " +
                              std::to_string(size - at) + " left)");
        std::size_t offset[kSlotCount] = {};
        int slots[kSlotCount], used = 0;
        for (int s = 0; s < kSlotCount; ++s) {
          const int pi = source_.slot_property[s];
          if (pi < 0) continue;
          std::size_t o = 0;
          for (int q = 0; q < pi; ++q) o += type_size(el.properties[q].type);
          offset[used] = o;
          slots[used++] = s;
        }
        for (std::size_t i = 0; i < el.count; ++i, at += stride) {
          for (int u = 0; u < used; ++u) {
            const PlyProperty& prop = el.properties[source_.slot_property[slots[u]]];
            const std::size_t where = at + offset[u];
            vertex_value(i, slots[u], load_value(base + where, prop.type, big),
                         [&](const std::string& m) { fail_byte(where, m); });
          }
        }
        continue;
      }
      if (is_face && el.properties.size() == 1 && type_size(el.properties[0].count_type) == 1 &&
          type_size(el.properties[0].type) == 4) {
        face_records(el, at);
        continue;
      }
      if (is_vertex) source_.vertex_record.resize(el.count);
      for (std::size_t i = 0; i < el.count; ++i) {
        if (is_vertex) source_.vertex_record[i] = at;
        for (std::size_t pi = 0; pi < el.properties.size(); ++pi) {
          const PlyProperty& prop = el.properties[pi];
          const auto need = [&](std::size_t bytes) {
            if (bytes > size - at)
              fail_byte(size, "file ends inside element " + el.name + " record " + std::to_string(i) + " (of " +
                                  std::to_string(el.count) + ")");
          };
          if (!prop.is_list) {
            need(type_size(prop.type));
            if (is_vertex) {
              for (int s = 0; s < kSlotCount; ++s)
                if (source_.slot_property[s] == static_cast<int>(pi)) {
                  const std::size_t where = at;
                  vertex_value(i, s, load_value(base + at, prop.type, big), [&](const std::string& m) { fail_byte(where, m); });
                }
            }
            at += type_size(prop.type);
            continue;
          }
          need(type_size(prop.count_type));
          const double count = load_value(base + at, prop.count_type, big);
          const std::size_t count_at = at;
          at += type_size(prop.count_type);
          if (count < 0) fail_byte(count_at, "negative list length " + std::to_string(static_cast<long long>(count)));
          const auto n = static_cast<unsigned long long>(count);
          const bool indices = is_face && static_cast<int>(pi) == face_list_;
          if (indices) face_size_check(static_cast<long long>(n), [&](const std::string& m) { fail_byte(count_at, m); });
          if (n > (size - at) / type_size(prop.type))
            fail_byte(count_at, "list of " + std::to_string(n) + " items runs past the end of the file");
          if (indices) {
            for (unsigned long long q = 0; q < n; ++q) {
              const std::size_t where = at + q * type_size(prop.type);
              face_index(static_cast<long long>(load_value(base + where, prop.type, big)),
                         [&](const std::string& m) { fail_byte(where, m); });
            }
            if (mesh_.corner_positions.size() >= kNoIndex) fail_byte(count_at, "more than 4294967294 face corners");
            mesh_.face_offsets.push_back(static_cast<std::uint32_t>(mesh_.corner_positions.size()));
          }
          at += n * type_size(prop.type);
        }
      }
    }
  }

  /// The common binary face element: only `list uchar int|uint vertex_indices`.
  void face_records(const PlyElement& el, std::size_t& at) {
    const auto* base = reinterpret_cast<const unsigned char*>(source_.bytes.data());
    const std::size_t size = source_.bytes.size();
    const bool big = source_.big_endian;
    const bool is_signed = el.properties[0].type == PlyType::int32;
    for (std::size_t i = 0; i < el.count; ++i) {
      if (at >= size) fail_byte(size, "file ends inside element face record " + std::to_string(i) + " (of " + std::to_string(el.count) + ")");
      const std::size_t count_at = at;
      const unsigned n = base[at++];
      face_size_check(n, [&](const std::string& m) { fail_byte(count_at, m); });
      if (4 * n > size - at) fail_byte(count_at, "list of " + std::to_string(n) + " items runs past the end of the file");
      for (unsigned q = 0; q < n; ++q, at += 4) {
        const auto bits = static_cast<std::uint32_t>(load_bits(base + at, 4, big));
        const long long index = is_signed ? static_cast<long long>(static_cast<std::int32_t>(bits)) : static_cast<long long>(bits);
        const std::size_t where = at;
        face_index(index, [&](const std::string& m) { fail_byte(where, m); });
      }
      if (mesh_.corner_positions.size() >= kNoIndex) fail_byte(count_at, "more than 4294967294 face corners");
      mesh_.face_offsets.push_back(static_cast<std::uint32_t>(mesh_.corner_positions.size()));
    }
  }

  /// Ascii data: whitespace-separated tokens; records usually one per line.
  bool next_token(const char*& b, const char*& e) {
    const char* end = source_.bytes.data() + source_.bytes.size();
    while (p_ < end && is_blank(*p_)) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
    if (p_ == end) return false;
    token_line_ = line_;
    b = p_;
    while (p_ < end && !is_blank(*p_)) ++p_;
    e = p_;
    return true;
  }

  void ascii_data() {
    check_no_nul(source_.bytes, data_begin_, file_, "PLY");
    p_ = source_.bytes.data() + data_begin_;
    line_ = header_end_line_ + 1;
    const auto fail = [&](const std::string& m) { fail_line(line_, m); };
    for (std::size_t k = 0; k < source_.elements.size(); ++k) {
      const PlyElement& el = source_.elements[k];
      const bool is_vertex = k == source_.vertex_element;
      const bool is_face = static_cast<int>(k) == face_element_;
      if (is_vertex) {
        begin_vertices(el);
        source_.vertex_record.resize(el.count);
      }
      if (is_face) begin_faces(el);
      for (std::size_t i = 0; i < el.count; ++i) {
        for (std::size_t pi = 0; pi < el.properties.size(); ++pi) {
          const PlyProperty& prop = el.properties[pi];
          const char *b, *e;
          const auto token = [&]() {
            if (!next_token(b, e))
              fail_line(token_line_, "file ends inside element " + el.name + " record " + std::to_string(i) + " (of " + std::to_string(el.count) + ")");
          };
          const auto number = [&](PlyType type) {
            token();
            if (is_integer(type)) {
              long long v;
              if (!parse_int(b, e, v)) fail("expected an integer, got " + quoted(std::string_view(b, static_cast<std::size_t>(e - b))));
              return static_cast<double>(v);
            }
            double v;
            if (!parse_double(b, e, v)) fail("expected a number, got " + quoted(std::string_view(b, static_cast<std::size_t>(e - b))));
            // A float property holds a float, whatever digits the text has (as in binary files).
            if (type == PlyType::float32 && std::isfinite(v)) v = static_cast<float>(v);
            return v;
          };
          if (!prop.is_list) {
            const double v = number(prop.type);
            if (is_vertex) {
              if (pi == 0) source_.vertex_record[i] = static_cast<std::size_t>(b - source_.bytes.data());
              for (int s = 0; s < kSlotCount; ++s)
                if (source_.slot_property[s] == static_cast<int>(pi)) vertex_value(i, s, v, fail);
            }
            continue;
          }
          const double count = number(prop.count_type);
          if (is_vertex && pi == 0) source_.vertex_record[i] = static_cast<std::size_t>(b - source_.bytes.data());
          if (count < 0) fail("negative list length " + std::to_string(static_cast<long long>(count)));
          const bool indices = is_face && static_cast<int>(pi) == face_list_;
          if (indices) face_size_check(static_cast<long long>(count), fail);
          const auto n = static_cast<unsigned long long>(count);
          const std::size_t left = source_.bytes.size() - static_cast<std::size_t>(p_ - source_.bytes.data());
          if (n > left) fail("list of " + std::to_string(n) + " items runs past the end of the file");
          for (unsigned long long q = 0; q < n; ++q) {
            const double v = number(prop.type);
            if (indices) face_index(static_cast<long long>(v), fail);
          }
          if (indices) {
            if (mesh_.corner_positions.size() >= kNoIndex) fail("more than 4294967294 face corners");
            mesh_.face_offsets.push_back(static_cast<std::uint32_t>(mesh_.corner_positions.size()));
          }
        }
      }
    }
  }

  Mesh& mesh_;
  MeshSource& source_;
  const std::string& file_;
  std::size_t data_begin_ = 0;
  std::size_t header_end_line_ = 0;
  std::uint64_t vertex_count_ = 0;
  int face_element_ = -1;
  int face_list_ = -1;
  bool vertex_colours_ = false, face_colours_ = false;
  const char* p_ = nullptr;
  std::size_t line_ = 0;        ///< ascii: line of the read position
  std::size_t token_line_ = 0;  ///< ascii: line of the last token read
};

/// Byte offsets (binary) or token indices (ascii) of the slots of a variable-size vertex record.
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

/// Where the data after the header starts (as the parser found it).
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

/// One record of `el` starting at `at`: its end (binary: past its bytes; ascii: past its last
/// token) and, per property, where it starts and ends (ascii: its tokens, lists with their items).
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
        const auto n = static_cast<std::size_t>(load_value(base + at, prop.count_type, s.big_endian));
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

/// Start of the next record after a record ending at `end` (ascii: past the whitespace).
std::size_t next_record(const MeshSource& s, std::size_t end) {
  if (!s.binary)
    while (end < s.bytes.size() && is_blank(s.bytes[end])) ++end;
  return end;
}

/// A refined mesh (refine.h): the header with the new vertex and face counts, the original
/// vertices (changed values rewritten), the new vertices after them, each refined face's record
/// replaced by its pieces' records (the face's other properties, e.g. colours, copied to each),
/// comments and other elements kept. Encoding kept. \pre ply_refinable(mesh).
std::string write_ply_refined(const Mesh& mesh) {
  const MeshSource& s = *mesh.source;
  const std::string& bytes = s.bytes;
  const std::size_t original = s.position_values / 3;
  std::size_t face_el = 0;
  while (s.elements[face_el].name != "face") ++face_el;
  const PlyElement& faces = s.elements[face_el];
  std::size_t list = 0;
  while (!(faces.properties[list].is_list &&
           (faces.properties[list].name == "vertex_indices" || faces.properties[list].name == "vertex_index")))
    ++list;
  std::vector<std::uint32_t> first(s.face_count + 1, 0);
  for (std::uint32_t origin : mesh.face_origin) ++first[origin + 1];
  for (std::size_t f = 0; f < s.face_count; ++f) first[f + 1] += first[f];
  const auto slot_value = [&](std::size_t i, int slot) {
    return slot <= kZ ? mesh.positions[3 * i + slot] : slot <= kNz ? mesh.normals[3 * i + slot - kNx] : mesh.uvs[2 * i + slot - kU];
  };
  int slot_of[64];
  const PlyElement& vertices = s.elements[s.vertex_element];
  for (std::size_t pi = 0; pi < vertices.properties.size(); ++pi) {
    slot_of[pi] = -1;
    for (int slot = 0; slot < kSlotCount; ++slot)
      if (s.slot_property[slot] == static_cast<int>(pi)) slot_of[pi] = slot;
  }

  std::string out;
  out.reserve(bytes.size() + 48 * (mesh.vertex_count() - original) + 24 * mesh.corner_count());
  // Header: the counts of `element vertex N` and `element face M` rewritten.
  const std::size_t header_end = data_begin(s);
  {
    LineReader reader(std::string_view(bytes).substr(0, header_end));
    Line line;
    std::size_t cursor = 0, element = 0;
    while (reader.next(line)) {
      const char* p = skip_space(line.begin, line.end);
      if (std::string_view(p, static_cast<std::size_t>(token_end(p, line.end) - p)) != "element") continue;
      const std::size_t k = element++;
      if (k != s.vertex_element && k != face_el) continue;
      static const int kCountToken[1] = {2};
      const std::string count[1] = {std::to_string(k == face_el ? mesh.face_count() : mesh.vertex_count())};
      cursor = replace_tokens(bytes, cursor, reader.offset(line.begin), kCountToken, count, 1, out);
    }
    out.append(bytes, cursor, header_end - cursor);
  }
  const std::string eol = bytes.find("\r\n") != std::string::npos ? "\r\n" : "\n";
  std::vector<std::pair<std::size_t, std::size_t>> spans;
  std::size_t at = next_record(s, header_end);
  out.append(bytes, header_end, at - header_end);
  std::string buffer;
  for (std::size_t k = 0; k < s.elements.size(); ++k) {
    const PlyElement& el = s.elements[k];
    for (std::size_t i = 0; i < el.count; ++i) {
      const std::size_t end = walk_record(s, el, at, &spans);
      const std::size_t next = next_record(s, end);
      if (k == s.vertex_element) {
        // Changed values rewritten in their place, the rest as read.
        std::size_t cursor = at;
        for (std::size_t pi = 0; pi < el.properties.size(); ++pi) {
          const int slot = slot_of[pi];
          const double old = s.binary ? load_value(reinterpret_cast<const unsigned char*>(bytes.data()) + spans[pi].first,
                                                   el.properties[pi].type, s.big_endian)
                                      : (slot <= kZ ? s.positions[3 * i + slot] : slot <= kNz ? s.normals[3 * i + slot - kNx] : 0.0);
          if (slot >= kU && !s.binary) continue;  // uvs are never changed by a warp
          if (same_bits(slot_value(i, slot), old)) continue;
          out.append(bytes, cursor, spans[pi].first - cursor);
          if (s.binary) {
            buffer.assign(spans[pi].second - spans[pi].first, '\0');
            store_value(mesh, buffer.data(), el.properties[pi], s.big_endian, slot_value(i, slot));
            out += buffer;
          } else {
            out += value_text(mesh, el.properties[pi], slot_value(i, slot));
          }
          cursor = spans[pi].second;
        }
        out.append(bytes, cursor, next - cursor);
        if (i + 1 == el.count) {
          if (!s.binary && (out.empty() || out.back() != '\n')) out += eol;
          for (std::size_t v = original; v < mesh.vertex_count(); ++v) {
            for (std::size_t pi = 0; pi < el.properties.size(); ++pi) {
              if (s.binary) {
                buffer.assign(type_size(el.properties[pi].type), '\0');
                store_value(mesh, buffer.data(), el.properties[pi], s.big_endian, slot_value(v, slot_of[pi]));
                out += buffer;
              } else {
                if (pi) out += ' ';
                out += value_text(mesh, el.properties[pi], slot_value(v, slot_of[pi]));
              }
            }
            if (!s.binary) out += eol;
          }
        }
      } else if (k == face_el && first[i + 1] - first[i] != 1) {
        for (std::uint32_t g = first[i]; g < first[i + 1]; ++g) {
          const std::uint32_t corners = mesh.face_offsets[g + 1] - mesh.face_offsets[g];
          for (std::size_t pi = 0; pi < el.properties.size(); ++pi) {
            const PlyProperty& prop = el.properties[pi];
            if (pi != list) {
              if (!s.binary && pi) out += ' ';
              out.append(bytes, spans[pi].first, spans[pi].second - spans[pi].first);
              continue;
            }
            PlyProperty count_prop = prop;
            count_prop.type = prop.count_type;
            if (s.binary) {
              buffer.assign(type_size(prop.count_type) + corners * type_size(prop.type), '\0');
              store_value(mesh, buffer.data(), count_prop, s.big_endian, corners);
              for (std::uint32_t c = 0; c < corners; ++c)
                store_value(mesh, buffer.data() + type_size(prop.count_type) + c * type_size(prop.type), prop, s.big_endian,
                            mesh.corner_positions[mesh.face_offsets[g] + c]);
              out += buffer;
            } else {
              if (pi) out += ' ';
              out += std::to_string(corners);
              for (std::uint32_t c = 0; c < corners; ++c) out += ' ' + std::to_string(mesh.corner_positions[mesh.face_offsets[g] + c]);
            }
          }
          if (!s.binary) out += g + 1 < first[i + 1] ? eol : bytes.substr(end, next - end);
        }
      } else {
        out.append(bytes, at, next - at);
      }
      at = next;
    }
  }
  out.append(bytes, at, std::string::npos);
  return out;
}

}  // namespace

void parse_ply(Mesh& mesh, MeshSource& source) { PlyParser(mesh, source).run(); }

bool ply_refinable(const Mesh& mesh) {
  const MeshSource& s = *mesh.source;
  const PlyElement& vertices = s.elements[s.vertex_element];
  if (vertices.properties.size() > 64 || mesh.colored_vertices > 0) return false;
  for (std::size_t pi = 0; pi < vertices.properties.size(); ++pi) {
    bool slot = false;
    for (int k = 0; k < kSlotCount; ++k) slot |= s.slot_property[k] == static_cast<int>(pi);
    if (!slot || vertices.properties[pi].is_list) return false;  // a property refinement cannot interpolate
  }
  const std::size_t n = mesh.vertex_count();
  if (mesh.normal_binding == AttributeBinding::per_vertex ? mesh.normals.size() != 3 * n : !mesh.normals.empty()) return false;
  if (mesh.uv_binding == AttributeBinding::per_vertex ? mesh.uvs.size() != 2 * n : !mesh.uvs.empty()) return false;
  for (const PlyElement& el : s.elements) {
    if (el.name != "face") continue;
    for (const PlyProperty& prop : el.properties)
      if (prop.is_list && (prop.name == "vertex_indices" || prop.name == "vertex_index")) {
        // The index type must hold the new vertex indices.
        const double largest = prop.type == PlyType::int8 ? 127 : prop.type == PlyType::uint8 ? 255 : prop.type == PlyType::int16 ? 32767
                               : prop.type == PlyType::uint16 ? 65535 : prop.type == PlyType::int32 ? 2147483647.0 : 4294967295.0;
        return n == 0 || static_cast<double>(n - 1) <= largest;
      }
    return false;
  }
  return false;
}

std::string write_ply_lossless(const Mesh& mesh) {
  if (!mesh.face_origin.empty()) return write_ply_refined(mesh);
  const MeshSource& s = *mesh.source;
  const PlyElement& el = s.elements[s.vertex_element];
  const bool normals = mesh.normal_binding == AttributeBinding::per_vertex;
  const std::size_t n = mesh.vertex_count();
  bool variable = false;
  for (const PlyProperty& p : el.properties) variable |= p.is_list;

  const auto value = [&](std::size_t i, int slot) {
    return slot <= kZ ? mesh.positions[3 * i + slot] : mesh.normals[3 * i + slot - kNx];
  };
  const int last_slot = normals ? kNz : kZ;
  // Slots whose value changed, per vertex: position components, then normal components.
  const auto changed_slots = [&](std::size_t i, int* slots) {
    int count = 0;
    for (int slot = kX; slot <= last_slot; ++slot) {
      const double old = slot <= kZ ? s.positions[3 * i + slot] : s.normals[3 * i + slot - kNx];
      if (!same_bits(value(i, slot), old)) slots[count++] = slot;
    }
    return count;
  };

  int slots[6];
  if (s.binary) {
    // The original values are decoded from the bytes themselves (no copy was kept).
    const auto* base = reinterpret_cast<const unsigned char*>(s.bytes.data());
    std::string out;
    std::size_t fixed_offset[kSlotCount] = {};
    for (int slot = 0; slot < kSlotCount; ++slot) {
      const int pi = s.slot_property[slot];
      for (int q = 0; q < pi; ++q) fixed_offset[slot] += type_size(el.properties[q].type);
    }
    std::size_t offset[kSlotCount];
    for (std::size_t i = 0; i < n; ++i) {
      if (variable) {
        walk_binary_record(s, s.vertex_record[i], offset);
      } else {
        for (int slot = kX; slot <= last_slot; ++slot) offset[slot] = s.vertex_data_begin + i * s.vertex_stride + fixed_offset[slot];
      }
      int count = 0;
      for (int slot = kX; slot <= last_slot; ++slot) {
        const double old = load_value(base + offset[slot], el.properties[s.slot_property[slot]].type, s.big_endian);
        if (!same_bits(value(i, slot), old)) slots[count++] = slot;
      }
      if (!count) continue;
      if (out.empty()) out = s.bytes;
      for (int k = 0; k < count; ++k)
        store_value(mesh, &out[offset[slots[k]]], el.properties[s.slot_property[slots[k]]], s.big_endian, value(i, slots[k]));
    }
    return out.empty() ? s.bytes : out;
  }
  std::string out;
  std::size_t cursor = 0;
  int fixed_token[kSlotCount];
  for (int slot = 0; slot < kSlotCount; ++slot) fixed_token[slot] = s.slot_property[slot];
  std::string text[6];
  int tokens[6];
  for (std::size_t i = 0; i < n; ++i) {
    const int count = changed_slots(i, slots);
    if (!count) continue;
    if (out.empty()) out.reserve(s.bytes.size() + 16 * n);
    int token_of[kSlotCount];
    if (variable) walk_ascii_record(s, s.vertex_record[i], token_of);
    else std::copy(fixed_token, fixed_token + kSlotCount, token_of);
    // replace_tokens wants increasing token indices: order the changed slots by token.
    int order[6];
    for (int k = 0; k < count; ++k) order[k] = slots[k];
    for (int k = 1; k < count; ++k)  // insertion sort of at most 6
      for (int q = k; q > 0 && token_of[order[q]] < token_of[order[q - 1]]; --q) std::swap(order[q], order[q - 1]);
    for (int k = 0; k < count; ++k) {
      tokens[k] = token_of[order[k]];
      text[k] = value_text(mesh, el.properties[s.slot_property[order[k]]], value(i, order[k]));
    }
    cursor = replace_tokens(s.bytes, cursor, s.vertex_record[i], tokens, text, count, out);
  }
  if (cursor == 0) return s.bytes;
  out.append(s.bytes, cursor, std::string::npos);
  return out;
}

}  // namespace warpkit::mesh_io_detail
