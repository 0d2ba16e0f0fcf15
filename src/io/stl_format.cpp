// STL (ascii and binary) reading and lossless writing. Positions are per facet corner (no
// welding: a warp is a function, so corners that coincide stay coincident).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "io/mesh_source.h"

namespace warpkit::mesh_io_detail {
namespace {

constexpr std::size_t kHeader = 84;  // 80-byte header + uint32 triangle count
constexpr std::size_t kFacet = 50;   // normal, 3 vertices (12 floats), uint16 attribute

std::uint32_t load_u32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
float load_float(const unsigned char* p) {
  const std::uint32_t u = load_u32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
void store_float(char* p, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  for (int k = 0; k < 4; ++k) p[k] = static_cast<char>((u >> (8 * k)) & 0xff);
}

bool starts_with_solid(const std::string& bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && is_blank(bytes[i])) ++i;
  return bytes.compare(i, 5, "solid") == 0;
}

void parse_binary(Mesh& mesh, MeshSource& source) {
  const std::string& file = mesh.source_name;
  const auto* data = reinterpret_cast<const unsigned char*>(source.bytes.data());
  const std::size_t n = load_u32(data + 80);
  source.binary = true;
  mesh.positions.resize(9 * n);
  mesh.face_offsets.resize(n ? n + 1 : 0);
  mesh.corner_positions.resize(3 * n);
  bool attributes = false;
  for (std::size_t f = 0; f < n; ++f) {
    const unsigned char* facet = data + kHeader + kFacet * f;
    for (int k = 0; k < 9; ++k) {
      const float v = load_float(facet + 12 + 4 * k);
      if (!std::isfinite(v))
        throw InputError::at_byte(file, kHeader + kFacet * f + 12 + 4 * k,
                                  "vertex coordinate is not finite");
      mesh.positions[9 * f + k] = v;
    }
    attributes |= facet[48] != 0 || facet[49] != 0;
    mesh.face_offsets[f] = static_cast<std::uint32_t>(3 * f);
    for (int k = 0; k < 3; ++k)
      mesh.corner_positions[3 * f + k] = static_cast<std::uint32_t>(3 * f + k);
  }
  if (n) mesh.face_offsets[n] = static_cast<std::uint32_t>(3 * n);
  if (attributes) mesh.extra_data.push_back("STL attribute bytes (often colours)");
}

class AsciiStlParser {
 public:
  AsciiStlParser(Mesh& mesh, MeshSource& source)
      : mesh_(mesh), source_(source), file_(mesh.source_name), reader_(source.bytes) {}

  void run() {
    enum class State { start, solid, facet, loop, end_loop, end_facet } state = State::start;
    int vertices = 0;
    Line line;
    while (reader_.next(line)) {
      const char* p = skip_space(line.begin, line.end);
      if (p == line.end) continue;
      const char* te = token_end(p, line.end);
      const std::string_view key(p, static_cast<std::size_t>(te - p));
      line_ = line.number;
      const std::size_t record = reader_.offset(line.begin);
      switch (state) {
        case State::start:
          if (key != "solid") expected("\"solid\"", key);
          state = State::solid;
          break;
        case State::solid:
          if (key == "endsolid") {
            state = State::start;
          } else if (key == "facet") {
            p = skip_space(te, line.end);
            te = token_end(p, line.end);
            if (std::string_view(p, static_cast<std::size_t>(te - p)) != "normal")
              expected("\"normal\"", std::string_view(p, static_cast<std::size_t>(te - p)));
            double n[3];
            numbers(te, line.end, n, false, "facet normal");
            source_.face_record.push_back(record);
            state = State::facet;
          } else {
            expected("\"facet\" or \"endsolid\"", key);
          }
          break;
        case State::facet:
          if (key != "outer") expected("\"outer loop\"", key);
          p = skip_space(te, line.end);
          if (std::string_view(p, static_cast<std::size_t>(token_end(p, line.end) - p)) != "loop")
            expected("\"outer loop\"", std::string_view(p, static_cast<std::size_t>(line.end - p)));
          state = State::loop;
          vertices = 0;
          break;
        case State::loop: {
          if (key == "endloop")
            fail("facet has " + std::to_string(vertices) + " vertices, STL needs 3");
          if (key != "vertex") expected("\"vertex\"", key);
          double v[3];
          numbers(te, line.end, v, true, "vertex");
          mesh_.positions.insert(mesh_.positions.end(), v, v + 3);
          source_.vertex_record.push_back(record);
          if (++vertices == 3) state = State::end_loop;
          break;
        }
        case State::end_loop:
          if (key == "vertex") fail("facet has more than 3 vertices, STL needs 3");
          if (key != "endloop") expected("\"endloop\"", key);
          state = State::end_facet;
          break;
        case State::end_facet:
          if (key != "endfacet") expected("\"endfacet\"", key);
          add_facet();
          state = State::solid;
          break;
      }
    }
    if (state == State::solid) fail_at_end("file ends before \"endsolid\"");
    if (state != State::start) fail_at_end("file ends inside a facet");
    if (mesh_.face_offsets.size() == 1) mesh_.face_offsets.clear();
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError::at_line(file_, line_, message);
  }
  [[noreturn]] void fail_at_end(const std::string& message) const {
    throw InputError::at_line(file_, reader_.line_number(), message);
  }
  [[noreturn]] void expected(const char* what, std::string_view got) const {
    fail(std::string("expected ") + what + ", got " + quoted(got));
  }

  /// Exactly three numbers; `finite` checks them (vertices), facet normals are not checked.
  void numbers(const char* p, const char* e, double* out, bool finite, const char* what) {
    double v[3];
    const int n = read_numbers(p, e, v, 3, finite ? "vertex coordinate" : nullptr,
                               [this](const std::string& m) { fail(m); });
    if (n != 3)
      fail(std::string(what) + " needs 3 " + (finite ? "coordinates" : "numbers") + ", got " +
           std::to_string(n));
    std::copy(v, v + 3, out);
  }

  void add_facet() {
    if (mesh_.face_offsets.empty()) mesh_.face_offsets.push_back(0);
    const auto first = static_cast<std::uint32_t>(mesh_.corner_positions.size());
    if (first >= kNoIndex - 3) fail("more than 4294967291 facet corners");
    for (std::uint32_t k = 0; k < 3; ++k) mesh_.corner_positions.push_back(first + k);
    mesh_.face_offsets.push_back(first + 3);
  }

  Mesh& mesh_;
  MeshSource& source_;
  const std::string& file_;
  LineReader reader_;
  std::size_t line_ = 0;
};

}  // namespace

void parse_stl(Mesh& mesh, MeshSource& source) {
  const std::string& bytes = source.bytes;
  const std::string& file = mesh.source_name;
  if (bytes.empty()) throw InputError::in_file(file, "empty file");
  if (bytes.size() >= kHeader) {
    const std::uint64_t n = load_u32(reinterpret_cast<const unsigned char*>(bytes.data()) + 80);
    if (kHeader + kFacet * n == bytes.size()) return parse_binary(mesh, source);
    if (!starts_with_solid(bytes))
      throw InputError::at_byte(file, 80,
                                "binary STL declares " + std::to_string(n) + " triangles (" +
                                    std::to_string(kHeader + kFacet * n) +
                                    " bytes) but the file has " + std::to_string(bytes.size()) +
                                    " bytes");
  } else if (!starts_with_solid(bytes)) {
    throw InputError::at_byte(
        file, 0,
        "binary STL needs 84 bytes (80-byte header and triangle count), the file has " +
            std::to_string(bytes.size()));
  }
  check_no_nul(bytes, 0, file, "STL");
  AsciiStlParser(mesh, source).run();
}

std::string write_stl_lossless(const Mesh& mesh) {
  const MeshSource& s = *mesh.source;
  const std::size_t facets = mesh.face_count();
  std::vector<std::uint8_t> changed(facets, 0);
  bool any = false;
  const auto* data = reinterpret_cast<const unsigned char*>(s.bytes.data());
  for (std::size_t f = 0; f < facets; ++f) {
    if (s.binary) {
      for (int k = 0; k < 9; ++k)
        changed[f] |= !same_bits(mesh.positions[9 * f + k],
                                 load_float(data + kHeader + kFacet * f + 12 + 4 * k));
    } else {
      for (int k = 0; k < 3; ++k)
        changed[f] |= !same_point(&mesh.positions[9 * f + 3 * k], &s.positions[9 * f + 3 * k]);
    }
    any |= changed[f] != 0;
  }
  if (!any) return s.bytes;
  double normal[3];
  if (s.binary) {
    // Same size, same header and attribute bytes; changed facets get float vertices and a
    // normal recomputed from the deformed (double) triangle.
    std::string out = s.bytes;
    for (std::size_t f = 0; f < facets; ++f) {
      if (!changed[f]) continue;
      const double* p = &mesh.positions[9 * f];
      triangle_normal(p, p + 3, p + 6, normal);
      char* facet = &out[kHeader + kFacet * f];
      for (int k = 0; k < 3; ++k) store_float(facet + 4 * k, static_cast<float>(normal[k]));
      for (int k = 0; k < 9; ++k)
        store_float(facet + 12 + 4 * k, checked_float(p[k], mesh, "binary STL"));
    }
    return out;
  }
  std::string out;
  out.reserve(s.bytes.size() + facets * 64);
  std::size_t cursor = 0;
  static const int kNormalTokens[3] = {2, 3, 4};
  static const int kVertexTokens[3] = {1, 2, 3};
  std::string text[3];
  for (std::size_t f = 0; f < facets; ++f) {
    if (!changed[f]) continue;
    const double* p = &mesh.positions[9 * f];
    triangle_normal(p, p + 3, p + 6, normal);
    for (int k = 0; k < 3; ++k) {
      text[k].clear();
      append_number(text[k], normal[k]);
    }
    cursor = replace_tokens(s.bytes, cursor, s.face_record[f], kNormalTokens, text, 3, out);
    for (int c = 0; c < 3; ++c) {
      const double* v = p + 3 * c;
      const double* old = &s.positions[9 * f + 3 * c];
      int idx[3], n = 0;
      for (int a = 0; a < 3; ++a) {
        if (same_bits(v[a], old[a])) continue;
        text[n].clear();
        append_number(text[n], v[a]);
        idx[n++] = kVertexTokens[a];
      }
      if (n)
        cursor = replace_tokens(s.bytes, cursor, s.vertex_record[3 * f + c], idx, text, n, out);
    }
  }
  out.append(s.bytes, cursor, std::string::npos);
  return out;
}

std::string write_stl_fresh(const Mesh& m) {
  std::string out = "solid warpkit\n";
  double n[3];
  for (std::size_t f = 0; f < m.face_count(); ++f) {
    const std::uint32_t first = m.face_offsets[f];
    for (std::uint32_t c = first + 1; c + 1 < m.face_offsets[f + 1]; ++c) {
      // Fan triangulation (corner 0, k, k+1), as triangulate() does.
      const double* p[3] = {&m.positions[3 * m.corner_positions[first]],
                            &m.positions[3 * m.corner_positions[c]],
                            &m.positions[3 * m.corner_positions[c + 1]]};
      triangle_normal(p[0], p[1], p[2], n);
      out += "facet normal ";
      append_xyz(out, n);
      out += "\n outer loop\n";
      for (const double* q : p) {
        out += "  vertex ";
        append_xyz(out, q);
        out += '\n';
      }
      out += " endloop\nendfacet\n";
    }
  }
  out += "endsolid warpkit\n";
  return out;
}

}  // namespace warpkit::mesh_io_detail
