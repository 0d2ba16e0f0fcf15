// OBJ (Wavefront) reading and lossless writing. See docs/mesh-formats.md.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <unordered_set>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/memory_advice.h"
#include "io/mesh_source.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit::mesh_io_detail {
namespace {

/// What an index in a face, line or point statement refers to, for messages.
struct IndexKind {
  const char* what;     ///< "face index", "face texture index", …
  const char* counted;  ///< "vertices", "texture coordinates", "normals"
};

/// The largest positive index seen beyond what was defined at that point (OBJ allows forward
/// references in practice; checked against the final count at the end of the file).
struct ForwardReference {
  long long index = 0;
  std::size_t line = 0;
  IndexKind kind{"", ""};
};

/// Parses a (possibly negative) decimal index at p; returns the end of its digits or nullptr.
const char* parse_index(const char* p, const char* e, long long& out) {
  bool negative = false;
  if (p < e && (*p == '-' || *p == '+')) negative = (*p++ == '-');
  const char* start = p;
  unsigned long long v = 0;
  while (p < e && *p >= '0' && *p <= '9') {
    if (v > 1'000'000'000'000ULL) return nullptr;  // absurdly long: not an index we can hold
    v = v * 10 + static_cast<unsigned>(*p - '0');
    ++p;
  }
  if (p == start) return nullptr;
  out = negative ? -static_cast<long long>(v) : static_cast<long long>(v);
  return p;
}


class ObjParser {
 public:
  ObjParser(Mesh& mesh, MeshSource& source)
      : mesh_(mesh), source_(source), file_(mesh.source_name) {}

  void run() {
    const std::string_view text = source_.bytes;
    if (text.empty()) throw InputError::in_file(file_, "empty file");
    check_no_nul(text, 0, file_, "OBJ");
    reserve(text);
    LineReader reader(text);
    Line line;
    bool eol_known = false;
    mesh_.face_offsets.push_back(0);
    while (reader.next(line)) {
      if (!eol_known && line.end < text.data() + text.size()) {
        source_.eol = (*line.end == '\r') ? "\r\n" : "\n";
        eol_known = true;
      }
      line_ = line.number;
      const char* p = skip_space(line.begin, line.end);
      if (p == line.end) continue;
      if (*p == '#') {
        mesh_.comments.emplace_back(skip_space(p + 1, line.end), line.end);
        continue;
      }
      const char* ke = token_end(p, line.end);
      const std::string_view key(p, static_cast<std::size_t>(ke - p));
      const std::size_t record = reader.offset(line.begin);
      if (key == "v") {
        vertex(ke, line.end, record);
        source_.vertex_insert_at = reader.offset(reader.position());
      } else if (key == "vt") {
        texture_coordinate(ke, line.end);
        source_.uv_insert_at = reader.offset(reader.position());
      } else if (key == "vn") {
        normal(ke, line.end, record);
        source_.normal_insert_at = reader.offset(reader.position());
      } else if (key == "f") {
        face(ke, line.end, record);
      } else if (key == "l") {
        polyline(ke, line.end);
      } else if (key == "p") {
        point(ke, line.end);
      } else {
        statement(key, ke, line.end);
      }
    }
    check_forward(forward_v_, mesh_.vertex_count());
    check_forward(forward_vt_, mesh_.uv_count());
    check_forward(forward_vn_, mesh_.normal_count());
    finish();
  }

 /// The statements that name nothing by index (o, g, usemtl, mtllib, s, and the unknown ones):
  /// `key` ends at `ke`, the line at `e`. (Also replayed, in file order, by the chunked parse.)
  void statement(std::string_view key, const char* ke, const char* e) {
    if (key == "o") {
      name_once(rest_of_line(ke, e), mesh_.objects, objects_);
    } else if (key == "g") {
      for (const char* q = skip_space(ke, e); q < e; q = skip_space(q, e)) {
        const char* qe = token_end(q, e);
        name_once(std::string(q, qe), mesh_.groups, groups_);
        q = qe;
      }
    } else if (key == "usemtl") {
      name_once(rest_of_line(ke, e), mesh_.materials, materials_);
    } else if (key == "mtllib") {
      mesh_.material_libraries.push_back(rest_of_line(ke, e));
    } else if (key == "s") {
      ++mesh_.smoothing_statements;
    } else {
      // vp, cstype, curv, surf, … and anything unknown: kept as text, never converted.
      extra("OBJ statement '" + std::string(key) + "'");
    }
  }
  void extra(const std::string& what) {
    if (extra_.insert(what).second) mesh_.extra_data.push_back(what);
  }
  void finish_counts() { finish(); }

 private:
  /// Sizes the arrays from a quick count of `v ` and `f ` lines (faces counted as triangles), so
  /// they are not regrown (and copied) a dozen times on a big file.
  void reserve(std::string_view text) {
    std::size_t vertices = 0, faces = 0;
    for (const char *p = text.data(), *e = text.data() + text.size(); p < e;) {
      if (e - p > 1 && p[1] == ' ') {
        vertices += p[0] == 'v';
        faces += p[0] == 'f';
      }
      const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(e - p));
      if (!nl) break;
      p = static_cast<const char*>(nl) + 1;
    }
    mesh_.positions.reserve(3 * vertices);
    source_.vertex_record.reserve(vertices);
    mesh_.face_offsets.reserve(faces + 1);
    source_.face_record.reserve(faces);
    for (auto* corners : {&mesh_.corner_positions, &mesh_.corner_uvs, &mesh_.corner_normals})
      corners->reserve(3 * faces);
  }

  /// The text after the keyword, without surrounding whitespace.
  static std::string rest_of_line(const char* b, const char* e) {
    b = skip_space(b, e);
    while (e > b && is_space(e[-1])) --e;
    return std::string(b, e);
  }
  static void name_once(std::string name, std::vector<std::string>& names,
                        std::unordered_set<std::string>& seen) {
    if (seen.insert(name).second) names.push_back(std::move(name));
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError::at_line(file_, line_, message);
  }

  /// The numbers of a `v`/`vt`/`vn` line; more than `max` is an error naming `line_kind`.
  int numbers(const char* p, const char* e, double* out, int max, const char* what,
              const char* line_kind) {
    const int n = read_numbers(p, e, out, max, what, [this](const std::string& m) { fail(m); });
    if (n > max)
      fail(std::string("too many numbers on a ") + line_kind + " line (at most " +
           std::to_string(max) + ")");
    return n;
  }

  void vertex(const char* p, const char* e, std::size_t record) {
    double v[7];
    const int n = numbers(p, e, v, 7, "vertex coordinate", "vertex");
    if (n < 3) fail("vertex needs 3 coordinates, got " + std::to_string(n));
    if (n == 5) fail("vertex needs 3, 4 (x y z w) or 6-7 (x y z r g b [a]) numbers, got 5");
    if (n == 4 && extra_.insert("vertex weights (v x y z w)").second)
      mesh_.extra_data.push_back("vertex weights (v x y z w)");
    if (n >= 6) ++mesh_.colored_vertices;
    if (mesh_.vertex_count() >= kNoIndex - 1) fail("more than 4294967294 vertices");
    mesh_.positions.insert(mesh_.positions.end(), v, v + 3);
    source_.vertex_record.push_back(record);
  }

  void texture_coordinate(const char* p, const char* e) {
    double v[3];
    const int n = numbers(p, e, v, 3, "texture coordinate", "texture coordinate");
    if (n < 1) fail("texture coordinate needs 1 to 3 numbers, got 0");
    if (n == 3 && extra_.insert("3D texture coordinates (vt u v w)").second)
      mesh_.extra_data.push_back("3D texture coordinates (vt u v w)");
    mesh_.uvs.push_back(v[0]);
    mesh_.uvs.push_back(n > 1 ? v[1] : 0.0);
  }

  void normal(const char* p, const char* e, std::size_t record) {
    double v[3];
    const int n = read_numbers(p, e, v, 3, "normal", [this](const std::string& m) { fail(m); });
    if (n != 3) fail("normal needs 3 numbers, got " + std::to_string(n));
    mesh_.normals.insert(mesh_.normals.end(), v, v + 3);
    source_.normal_record.push_back(record);
  }

  /// 0-based index of a 1-based or relative OBJ index, checked against `count` defined so far.
  std::uint32_t resolve(long long index, std::size_t count, const IndexKind& kind,
                        ForwardReference& forward) {
    if (index > 0) {
      if (static_cast<unsigned long long>(index) > count) {
        if (index >= static_cast<long long>(kNoIndex))
          fail(std::string(kind.what) + " " + std::to_string(index) + " out of range (" +
               std::to_string(count) + " " + kind.counted + ")");
        if (index > forward.index) forward = {index, line_, kind};
      }
      return static_cast<std::uint32_t>(index - 1);
    }
    if (index == 0) fail(std::string(kind.what) + " 0 is invalid (OBJ indices start at 1)");
    if (static_cast<unsigned long long>(-index) > count)
      fail(std::string(kind.what) + " " + std::to_string(index) + " out of range (" +
           std::to_string(count) + " " + kind.counted + ")");
    return static_cast<std::uint32_t>(static_cast<long long>(count) + index);
  }

  void check_forward(const ForwardReference& f, std::size_t count) {
    if (f.index > 0 && static_cast<unsigned long long>(f.index) > count) {
      line_ = f.line;
      fail(std::string(f.kind.what) + " " + std::to_string(f.index) + " out of range (" +
           std::to_string(count) + " " + f.kind.counted + ")");
    }
  }

  /// One `v`, `v/vt`, `v//vn` or `v/vt/vn` corner; `element` names the statement for messages.
  void corner(const char* p, const char* te, const char* element, bool allow_normal,
              std::uint32_t& v, std::uint32_t& vt, std::uint32_t& vn, bool& relative_normal) {
    long long index = 0;
    const char* q = parse_index(p, te, index);
    if (!q) bad_corner(p, te, element);
    v = resolve(index, mesh_.vertex_count(), {element_kind(element, 0), "vertices"}, forward_v_);
    vt = vn = kNoIndex;
    if (q == te) return;
    if (*q != '/') bad_corner(p, te, element);
    ++q;
    if (q < te && *q != '/') {
      q = parse_index(q, te, index);
      if (!q) bad_corner(p, te, element);
      vt = resolve(index, mesh_.uv_count(), {element_kind(element, 1), "texture coordinates"},
                   forward_vt_);
      if (q == te) return;
      if (*q != '/') bad_corner(p, te, element);
    } else if (q == te) {
      bad_corner(p, te, element);
    }
    if (*q != '/' || !allow_normal) bad_corner(p, te, element);
    ++q;
    q = parse_index(q, te, index);
    if (!q || q != te) bad_corner(p, te, element);
    relative_normal = index < 0;
    vn = resolve(index, mesh_.normal_count(), {element_kind(element, 2), "normals"}, forward_vn_);
  }

  static const char* element_kind(const char* element, int which) {
    static const char* const names[3][3] = {
        {"face index", "face texture index", "face normal index"},
        {"line index", "line texture index", "line normal index"},
        {"point index", "point texture index", "point normal index"}};
    const int e = element[0] == 'f' ? 0 : element[0] == 'l' ? 1 : 2;
    return names[e][which];
  }

  [[noreturn]] void bad_corner(const char* p, const char* te, const char* element) const {
    fail(std::string("bad ") + element + " vertex " +
         quoted(std::string_view(p, static_cast<std::size_t>(te - p))));
  }

  void face(const char* p, const char* e, std::size_t record) {
    std::size_t n = 0;
    bool relative = false;
    for (p = skip_space(p, e); p < e && *p != '#'; p = skip_space(p, e)) {
      const char* te = token_end(p, e);
      if (n == kMaxFaceCorners)
        fail("face has more than " + std::to_string(kMaxFaceCorners) + " vertices");
      std::uint32_t v, vt, vn;
      bool rel = false;
      corner(p, te, "face", true, v, vt, vn, rel);
      relative |= rel;
      mesh_.corner_positions.push_back(v);
      mesh_.corner_uvs.push_back(vt);
      mesh_.corner_normals.push_back(vn);
      ++n;
      p = te;
    }
    if (n < 3) {
      mesh_.corner_positions.resize(mesh_.corner_positions.size() - n);
      fail("face needs at least 3 vertices, got " + std::to_string(n));
    }
    if (mesh_.corner_positions.size() >= kNoIndex) fail("more than 4294967294 face corners");
    if (relative)
      source_.relative_normal_faces.push_back(static_cast<std::uint32_t>(mesh_.face_count()));
    mesh_.face_offsets.push_back(static_cast<std::uint32_t>(mesh_.corner_positions.size()));
    source_.face_record.push_back(record);
  }

  void polyline(const char* p, const char* e) {
    std::size_t n = 0;
    for (p = skip_space(p, e); p < e && *p != '#'; p = skip_space(p, e)) {
      const char* te = token_end(p, e);
      std::uint32_t v, vt, vn;
      bool rel = false;
      corner(p, te, "line", false, v, vt, vn, rel);
      ++n;
      p = te;
    }
    if (n < 2) fail("line needs at least 2 vertices, got " + std::to_string(n));
    ++mesh_.lines;
  }

  void point(const char* p, const char* e) {
    std::size_t n = 0;
    for (p = skip_space(p, e); p < e && *p != '#'; p = skip_space(p, e)) {
      const char* te = token_end(p, e);
      long long index = 0;
      const char* q = parse_index(p, te, index);
      if (!q || q != te) bad_corner(p, te, "point");
      resolve(index, mesh_.vertex_count(), {"point index", "vertices"}, forward_v_);
      ++n;
      p = te;
    }
    if (n < 1) fail("point needs at least 1 vertex, got 0");
    ++mesh_.points;
  }

  void finish() {
    if (mesh_.face_offsets.size() == 1) mesh_.face_offsets.clear();
    const auto has_any = [](const std::vector<std::uint32_t>& c) {
      return std::any_of(c.begin(), c.end(), [](std::uint32_t i) { return i != kNoIndex; });
    };
    mesh_.normal_binding =
        mesh_.normals.empty() ? AttributeBinding::none : AttributeBinding::per_corner;
    if (mesh_.normal_binding == AttributeBinding::none && !has_any(mesh_.corner_normals))
      mesh_.corner_normals.clear();
    mesh_.uv_binding = mesh_.uvs.empty() ? AttributeBinding::none : AttributeBinding::per_corner;
    if (mesh_.uv_binding == AttributeBinding::none && !has_any(mesh_.corner_uvs))
      mesh_.corner_uvs.clear();
  }

  Mesh& mesh_;
  MeshSource& source_;
  const std::string& file_;
  std::size_t line_ = 0;
  ForwardReference forward_v_, forward_vt_, forward_vn_;
  std::unordered_set<std::string> objects_, groups_, materials_, extra_;
};

/// A place in the file where the writer changes something, in file order.
struct Edit {
  enum Kind : std::uint8_t {
    insert_vertices,
    insert_uvs,
    insert_normals,
    vertex,
    normal,
    face,
    face_replace
  };
  std::size_t offset;
  Kind kind;
  std::uint32_t index;  ///< vertex, normal, or file face
  bool operator<(const Edit& o) const {
    return offset != o.offset ? offset < o.offset : kind < o.kind;
  }
};

/// Appends face `f` of `mesh` as an `f` statement with absolute 1-based indices.
void append_face_line(std::string& out, const Mesh& mesh, std::size_t f) {
  out += 'f';
  for (std::uint32_t c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
    const std::uint32_t vt = mesh.corner_uvs.empty() ? kNoIndex : mesh.corner_uvs[c];
    const std::uint32_t vn = mesh.corner_normals.empty() ? kNoIndex : mesh.corner_normals[c];
    out += ' ';
    out += std::to_string(mesh.corner_positions[c] + 1ULL);
    if (vt != kNoIndex || vn != kNoIndex) out += '/';
    if (vt != kNoIndex) out += std::to_string(vt + 1ULL);
    if (vn != kNoIndex) out += '/' + std::to_string(vn + 1ULL);
  }
}

/// Whether the statement at `record` names something by a relative (negative) index.
bool has_relative_index(const std::string& bytes, std::size_t record) {
  for (std::size_t i = record; i < bytes.size() && bytes[i] != '\n' && bytes[i] != '#'; ++i)
    if (bytes[i] == '-') return true;
  return false;
}

}  // namespace

namespace {

/// One chunk of whole lines of an OBJ parsed on its own thread (parse_obj_chunked). Indices that
/// depend on what came before the chunk (relative ones) are kept as fix-ups for the merge; any
/// line the fast path does not take as it is (an error, `l`, `p`, a bad corner…) marks the chunk
/// failed, and the whole file is then parsed again by ObjParser, which gives the exact error and
/// line. So the fast path only has to be right on the files it accepts.
struct ObjChunk {
  const char* begin = nullptr;
  const char* end = nullptr;
  bool failed = false;
  std::vector<double> positions, uvs, normals;
  std::vector<std::size_t> vertex_record, normal_record, face_record;
  std::vector<std::uint32_t> face_ends;  ///< corner count after each face, in the chunk
  std::vector<std::uint32_t> corner_positions, corner_uvs, corner_normals;  ///< uvs/normals: empty
                                                                             ///< until one is named
  struct FixUp {
    std::size_t corner;  ///< in the chunk
    int kind;            ///< 0 v, 1 vt, 2 vn
    long long local;     ///< count before the line within the chunk + the (negative) index
  };
  std::vector<FixUp> fixups;
  std::vector<std::uint32_t> relative_normal_faces;  ///< in the chunk
  std::vector<std::string> comments;
  /// In file order: a statement for ObjParser::statement (key != nullptr), or an extra_data
  /// entry the fast path found (what).
  struct Event {
    const char* key = nullptr;
    const char* key_end = nullptr;
    const char* line_end = nullptr;
    const char* what = nullptr;
  };
  std::vector<Event> events;
  std::size_t colored_vertices = 0;
  long long max_index[3] = {0, 0, 0};  ///< largest positive v, vt, vn index named
  std::size_t insert_at[3] = {0, 0, 0};  ///< after the last v, vt, vn line (0: none)
  bool seen_weights = false, seen_uvw = false;

  std::size_t vertex_lines = 0, face_lines = 0;  ///< estimate()

  /// Counts the `v ` and `f ` lines (a quick pass), to size the arrays once.
  void estimate() {
    for (const char* p = begin; p < end;) {
      if (end - p > 1 && p[1] == ' ') {
        vertex_lines += p[0] == 'v';
        face_lines += p[0] == 'f';
      }
      const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
      if (!nl) break;
      p = static_cast<const char*>(nl) + 1;
    }
  }
  /// Room for `vertices` and `faces` (taken as quads at most: capacity is not touched memory).
  void reserve(std::size_t vertices, std::size_t faces) {
    memory::reserve_huge(positions, 3 * vertices);
    memory::reserve_huge(vertex_record, vertices);
    memory::reserve_huge(face_record, faces);
    memory::reserve_huge(face_ends, faces);
    memory::reserve_huge(corner_positions, 4 * faces);
  }
  void parse(const std::string& bytes, bool first_chunk);

 private:
  bool corner(const char* p, const char* te, std::uint32_t out[3], bool& relative_normal);
  /// Appends a corner's vt or vn index; the array is only made (absent entries for the corners
  /// before) at the first index named. \pre called before the corner's position is appended.
  void push_attribute(std::vector<std::uint32_t>& corners, std::uint32_t value) {
    if (corners.size() == corner_positions.size() && (value != kNoIndex || !corners.empty())) {
      corners.push_back(value);
    } else if (value != kNoIndex) {
      corners.assign(corner_positions.size(), kNoIndex);
      corners.push_back(value);
    }
  }
};

bool ObjChunk::corner(const char* p, const char* te, std::uint32_t out[3], bool& relative_normal) {
  out[1] = out[2] = kNoIndex;
  const std::size_t counts[3] = {positions.size() / 3, uvs.size() / 2, normals.size() / 3};
  const auto resolve = [&](long long index, int kind) {
    if (index == 0 || index >= static_cast<long long>(kNoIndex) ||
        index <= -static_cast<long long>(kNoIndex))
      return false;
    if (index > 0) {
      max_index[kind] = std::max(max_index[kind], index);
      out[kind] = static_cast<std::uint32_t>(index - 1);
    } else {
      fixups.push_back({corner_positions.size(), kind, static_cast<long long>(counts[kind]) + index});
      out[kind] = 0;
      if (kind == 2) relative_normal = true;
    }
    return true;
  };
  long long index = 0;
  const char* q = parse_index(p, te, index);
  if (!q || !resolve(index, 0)) return false;
  if (q == te) return true;
  if (*q != '/') return false;
  ++q;
  if (q < te && *q != '/') {
    q = parse_index(q, te, index);
    if (!q || !resolve(index, 1)) return false;
    if (q == te) return true;
    if (*q != '/') return false;
  } else if (q == te) {
    return false;
  }
  ++q;  // the second '/'
  q = parse_index(q, te, index);
  return q && q == te && resolve(index, 2);
}

void ObjChunk::parse(const std::string& bytes, bool first_chunk) {
  const char* p = begin;
  if (first_chunk && end - p >= 3 && std::memcmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;
  const auto fail = [](const std::string&) { throw std::runtime_error(""); };
  try {
    while (p < end) {
      const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
      const char* stop = nl ? nl : end;
      const char* line_end = (stop > p && stop[-1] == '\r') ? stop - 1 : stop;
      const char* line = p;
      const char* next = nl ? nl + 1 : end;
      p = next;
      const char* k = skip_space(line, line_end);
      if (k == line_end) continue;
      if (*k == '#') {
        comments.emplace_back(skip_space(k + 1, line_end), line_end);
        continue;
      }
      const char* ke = token_end(k, line_end);
      const std::size_t key_size = static_cast<std::size_t>(ke - k);
      const std::size_t record = static_cast<std::size_t>(line - bytes.data());
      const std::size_t after = static_cast<std::size_t>(next - bytes.data());
      if (key_size == 1 && *k == 'v') {
        double v[7];
        const int n = read_numbers(ke, line_end, v, 7, "vertex coordinate", fail);
        if (n < 3 || n == 5 || n > 7) return void(failed = true);
        if (n == 4 && !seen_weights) {
          seen_weights = true;
          events.push_back({nullptr, nullptr, nullptr, "vertex weights (v x y z w)"});
        }
        if (n >= 6) ++colored_vertices;
        positions.insert(positions.end(), v, v + 3);
        vertex_record.push_back(record);
        insert_at[0] = after;
      } else if (key_size == 2 && k[0] == 'v' && k[1] == 't') {
        double v[3];
        const int n = read_numbers(ke, line_end, v, 3, "texture coordinate", fail);
        if (n < 1 || n > 3) return void(failed = true);
        if (n == 3 && !seen_uvw) {
          seen_uvw = true;
          events.push_back({nullptr, nullptr, nullptr, "3D texture coordinates (vt u v w)"});
        }
        uvs.push_back(v[0]);
        uvs.push_back(n > 1 ? v[1] : 0.0);
        insert_at[1] = after;
      } else if (key_size == 2 && k[0] == 'v' && k[1] == 'n') {
        double v[3];
        if (read_numbers(ke, line_end, v, 3, "normal", fail) != 3) return void(failed = true);
        normals.insert(normals.end(), v, v + 3);
        normal_record.push_back(record);
        insert_at[2] = after;
      } else if (key_size == 1 && *k == 'f') {
        std::size_t n = 0;
        bool relative = false;
        for (const char* q = skip_space(ke, line_end); q < line_end && *q != '#';
             q = skip_space(q, line_end)) {
          const char* te = token_end(q, line_end);
          std::uint32_t c[3];
          if (n == kMaxFaceCorners || !corner(q, te, c, relative)) return void(failed = true);
          push_attribute(corner_uvs, c[1]);  // (before the position: it counts the corners)
          push_attribute(corner_normals, c[2]);
          corner_positions.push_back(c[0]);
          ++n;
          q = te;
        }
        if (n < 3 || corner_positions.size() >= kNoIndex) return void(failed = true);
        if (relative) relative_normal_faces.push_back(static_cast<std::uint32_t>(face_ends.size()));
        face_ends.push_back(static_cast<std::uint32_t>(corner_positions.size()));
        face_record.push_back(record);
      } else if ((key_size == 1 && (*k == 'l' || *k == 'p'))) {
        return void(failed = true);  // they resolve indices line by line: the serial parser
      } else {
        events.push_back({k, ke, line_end, nullptr});
      }
    }
  } catch (const std::exception&) {
    failed = true;  // a token that is not a number, a value not finite: ObjParser reports it
  }
}

}  // namespace

/// Parses the OBJ in `chunks` pieces of whole lines, on as many threads as OpenMP gives, and
/// merges them in file order into exactly what ObjParser gives (the same arrays, records,
/// names and extra data, in the same order; tests/io/obj_chunked_test.cpp). Any failed chunk,
/// or an index the merge finds out of range, parses the file again with ObjParser, which
/// throws its error with its line.
void parse_obj_chunked(Mesh& mesh, MeshSource& source, std::size_t chunks) {
  const std::string& bytes = source.bytes;
  const std::string_view text = bytes;
  const auto serial = [&] {
    // Back to the state before parsing (the chunk results are discarded).
    Mesh blank;
    blank.format = mesh.format;
    blank.source_name = mesh.source_name;
    mesh = std::move(blank);
    source.vertex_record.clear();
    source.normal_record.clear();
    source.face_record.clear();
    source.relative_normal_faces.clear();
    source.vertex_insert_at = source.uv_insert_at = source.normal_insert_at = 0;
    source.eol = "\n";
    ObjParser(mesh, source).run();
  };
  if (text.empty() || chunks <= 1) return serial();
  check_no_nul(text, 0, mesh.source_name, "OBJ");

  std::vector<ObjChunk> parts(chunks);
  const char* base = bytes.data();
  const char* last = base + bytes.size();
  const char* at = base;
  for (std::size_t k = 0; k < chunks; ++k) {
    parts[k].begin = at;
    const char* cut = k + 1 == chunks ? last : base + bytes.size() * (k + 1) / chunks;
    if (cut < at) cut = at;
    // A chunk ends after a line's '\n' (or at the end of the file).
    const void* nl = cut < last ? std::memchr(cut, '\n', static_cast<std::size_t>(last - cut)) : nullptr;
    at = k + 1 == chunks ? last : nl ? static_cast<const char*>(nl) + 1 : last;
    if (k + 1 < chunks && cut == last) at = last;
    parts[k].end = at;
  }
  const long long count = static_cast<long long>(chunks);
#pragma omp parallel for schedule(static, 1)
  for (long long k = 0; k < count; ++k) parts[static_cast<std::size_t>(k)].estimate();
  // Chunk 0's arrays become the mesh's (the others are appended): room for the whole file.
  std::size_t vertex_lines = 0, face_lines = 0;
  for (const ObjChunk& part : parts) {
    vertex_lines += part.vertex_lines;
    face_lines += part.face_lines;
  }
#pragma omp parallel for schedule(static, 1)
  for (long long k = 0; k < count; ++k) {
    ObjChunk& part = parts[static_cast<std::size_t>(k)];
    if (k == 0)
      part.reserve(vertex_lines, face_lines);
    else
      part.reserve(part.vertex_lines, part.face_lines);
    part.parse(bytes, k == 0);
  }
  for (const ObjChunk& part : parts)
    if (part.failed) return serial();

  // Totals and range checks (an index past the final count, a relative one before the start).
  std::size_t totals[3] = {0, 0, 0}, corners = 0, faces = 0;
  for (const ObjChunk& part : parts) {
    totals[0] += part.positions.size() / 3;
    totals[1] += part.uvs.size() / 2;
    totals[2] += part.normals.size() / 3;
    corners += part.corner_positions.size();
    faces += part.face_ends.size();
  }
  if (totals[0] >= kNoIndex - 1 || corners >= kNoIndex) return serial();
  for (const ObjChunk& part : parts)
    for (int kind = 0; kind < 3; ++kind)
      if (static_cast<unsigned long long>(part.max_index[kind]) > totals[kind]) return serial();
  {
    std::size_t before[3] = {0, 0, 0};
    for (const ObjChunk& part : parts) {
      for (const ObjChunk::FixUp& f : part.fixups)
        if (static_cast<long long>(before[f.kind]) + f.local < 0) return serial();
      before[0] += part.positions.size() / 3;
      before[1] += part.uvs.size() / 2;
      before[2] += part.normals.size() / 3;
    }
  }

  // The merge: chunk 0's arrays moved in, the others appended, indices and offsets shifted.
  const auto append = [](auto& to, auto& from) {
    if (to.empty()) {
      to = std::move(from);
    } else {
      to.insert(to.end(), from.begin(), from.end());
    }
    from = {};
  };
  {
    const auto eol_at = static_cast<const char*>(std::memchr(base, '\n', bytes.size()));
    if (eol_at) source.eol = (eol_at > base && eol_at[-1] == '\r') ? "\r\n" : "\n";
  }
  ObjParser names(mesh, source);  // o, g, usemtl, … and extra data, replayed in file order
  memory::reserve_huge(mesh.face_offsets, faces + 1);
  mesh.face_offsets.push_back(0);
  std::size_t before[3] = {0, 0, 0}, corner_base = 0, face_base = 0;
  for (ObjChunk& part : parts) {
    const std::size_t counts[3] = {part.positions.size() / 3, part.uvs.size() / 2,
                                   part.normals.size() / 3};
    const std::size_t part_corners = part.corner_positions.size();
    for (const ObjChunk::FixUp& f : part.fixups) {
      std::vector<std::uint32_t>& array =
          f.kind == 0 ? part.corner_positions : f.kind == 1 ? part.corner_uvs : part.corner_normals;
      array[f.corner] = static_cast<std::uint32_t>(static_cast<long long>(before[f.kind]) + f.local);
    }
    append(mesh.positions, part.positions);
    append(mesh.uvs, part.uvs);
    append(mesh.normals, part.normals);
    append(source.vertex_record, part.vertex_record);
    append(source.normal_record, part.normal_record);
    append(source.face_record, part.face_record);
    append(mesh.corner_positions, part.corner_positions);
    for (std::uint32_t e : part.face_ends)
      mesh.face_offsets.push_back(static_cast<std::uint32_t>(corner_base + e));
    // A chunk that named no uv (normal) has none of its corners' entries: all absent.
    for (int kind = 1; kind < 3; ++kind) {
      std::vector<std::uint32_t>& from = kind == 1 ? part.corner_uvs : part.corner_normals;
      std::vector<std::uint32_t>& to = kind == 1 ? mesh.corner_uvs : mesh.corner_normals;
      if (totals[kind] == 0) continue;  // none in the file: no per-corner array (as ObjParser)
      if (from.empty()) {
        to.insert(to.end(), part_corners, kNoIndex);
      } else {
        append(to, from);
      }
    }
    for (std::uint32_t f : part.relative_normal_faces)
      source.relative_normal_faces.push_back(static_cast<std::uint32_t>(face_base + f));
    for (std::string& comment : part.comments) mesh.comments.push_back(std::move(comment));
    for (const ObjChunk::Event& e : part.events) {
      if (e.key)
        names.statement(std::string_view(e.key, static_cast<std::size_t>(e.key_end - e.key)),
                        e.key_end, e.line_end);
      else
        names.extra(e.what);
    }
    mesh.colored_vertices += part.colored_vertices;
    if (part.insert_at[0]) source.vertex_insert_at = part.insert_at[0];
    if (part.insert_at[1]) source.uv_insert_at = part.insert_at[1];
    if (part.insert_at[2]) source.normal_insert_at = part.insert_at[2];
    for (int kind = 0; kind < 3; ++kind) before[kind] += counts[kind];
    corner_base += part_corners;
    face_base += part.face_ends.size();
  }
  names.finish_counts();
}

void parse_obj(Mesh& mesh, MeshSource& source) {
  // Threads only pay off on big files; a chunk of at least 1 MiB per thread.
  constexpr std::size_t kChunkBytes = std::size_t{1} << 20;
  std::size_t chunks = 1;
#ifdef _OPENMP
  chunks = static_cast<std::size_t>(std::max(1, omp_get_max_threads()));
#endif
  chunks = std::min(chunks, std::max<std::size_t>(1, source.bytes.size() / kChunkBytes));
  parse_obj_chunked(mesh, source, chunks);
}

namespace {

/// Rewrites the changed numbers of `value` (3 of them) on the record at `record`, against `old`
/// (as read); appends from `cursor` to `out`, returns the new cursor (replace_tokens).
template <class Out>
std::size_t rewrite_xyz(const std::string& bytes, std::size_t cursor, std::size_t record,
                        const double* value, const double* old, std::string* numbers, Out& out) {
  static const int kXyz[3] = {1, 2, 3};
  int idx[3], n = 0;
  for (int a = 0; a < 3; ++a) {
    if (same_bits(value[a], old[a])) continue;  // unchanged numbers keep their text
    numbers[n].clear();
    append_number(numbers[n], value[a]);
    idx[n] = kXyz[a];
    ++n;
  }
  return replace_tokens(bytes, cursor, record, idx, numbers, n, out);
}

/// The usual deform (positions changed; no normal, face or inserted line): the vertex records
/// rewritten on all threads (write_records), record i being its line with the moved numbers
/// replaced and the bytes up to record i + 1; the bytes before the first record go with it and
/// those after the last one are appended at the end. The bytes are those of one thread.
void write_vertex_edits(const Mesh& mesh, const std::vector<Edit>& edits, Output& out) {
  const MeshSource& s = *mesh.source;
  const std::string& bytes = s.bytes;
  std::size_t tail = 0;  // where the last record's rewrite ended (set by the one call that does it)
  write_records(edits.size(), [&](std::size_t i, std::string& text) {
    thread_local std::string numbers[3];  // rewrite_xyz's scratch, reused record to record
    const std::uint32_t v = edits[i].index;
    const std::size_t c = rewrite_xyz(bytes, i == 0 ? 0 : edits[i].offset, edits[i].offset,
                                      &mesh.positions[3 * v], &s.positions[3 * v], numbers, text);
    if (i + 1 < edits.size())
      text.append(bytes, c, edits[i + 1].offset - c);
    else
      tail = c;
  }, out);
  out.append(bytes, tail, std::string::npos);
}

}  // namespace

void write_obj_lossless(const Mesh& mesh, Output& out) {
  const MeshSource& s = *mesh.source;
  const std::string& bytes = s.bytes;
  const std::size_t original_vertices = s.position_values / 3;
  const std::size_t original_normals = s.normals.size() / 3;
  const std::size_t added = mesh.normal_count() - original_normals;
  const std::size_t added_vertices = mesh.vertex_count() - original_vertices;
  const std::size_t added_uvs = mesh.uv_count() - s.uv_count;
  const bool refined = !mesh.face_origin.empty();

  // Output faces of file face f: [first[f], first[f + 1]) (one to one unless refined).
  std::vector<std::uint32_t> first;
  if (refined) {
    first.assign(s.face_count + 1, 0);
    for (std::uint32_t origin : mesh.face_origin) ++first[origin + 1];
    for (std::size_t f = 0; f < s.face_count; ++f) first[f + 1] += first[f];
  }
  const auto output_face = [&](std::size_t f) {
    return refined ? first[f] : static_cast<std::uint32_t>(f);
  };
  const auto pieces = [&](std::size_t f) { return refined ? first[f + 1] - first[f] : 1u; };

  std::vector<Edit> vertex_edits, normal_edits, face_edits;
  // Room for every record (reserved, not touched: only the edits written take memory), so that
  // the lists never grow by copying (a million 16-byte edits doubled was the command's peak),
  // in huge pages (16 MB of 4-KiB page faults cost the one-shot deform 30 ms, 2026-12-24).
  memory::reserve_huge(vertex_edits, original_vertices);
  memory::reserve_huge(normal_edits, original_normals);
  for (std::size_t i = 0; i < original_vertices; ++i)
    if (!same_point(&mesh.positions[3 * i], &s.positions[3 * i]))
      vertex_edits.push_back({s.vertex_record[i], Edit::vertex, static_cast<std::uint32_t>(i)});
  for (std::size_t i = 0; i < original_normals; ++i)
    if (!same_point(&mesh.normals[3 * i], &s.normals[3 * i]))
      normal_edits.push_back({s.normal_record[i], Edit::normal, static_cast<std::uint32_t>(i)});
  if (vertex_edits.empty() && normal_edits.empty() && added == 0 && !refined) {
    out.append(bytes, 0, std::string::npos);
    return;
  }

  if (refined && (added_vertices > 0 || added_uvs > 0 || added > 0)) {
    // Inserted v/vt/vn lines would shift what a later `l` or `p` names relatively.
    std::size_t from = bytes.size();
    if (added_vertices > 0) from = std::min(from, s.vertex_insert_at);
    if (added_uvs > 0) from = std::min(from, s.uv_insert_at);
    if (added > 0) from = std::min(from, s.normal_insert_at);
    LineReader reader(std::string_view(bytes).substr(from));
    Line line;
    while (reader.next(line)) {
      const char* p = skip_space(line.begin, line.end);
      const char* ke = token_end(p, line.end);
      if ((ke - p == 1 && (*p == 'l' || *p == 'p')) &&
          has_relative_index(bytes, static_cast<std::size_t>(p - bytes.data())))
        throw Error("cannot write the refined " +
                    (mesh.source_name.empty() ? std::string("mesh") : mesh.source_name) +
                    ": a polyline or point statement after the new vertices names vertices by "
                    "relative index");
    }
  }

  // File faces written anew (refined into pieces, or naming v/vt relatively after inserted
  // lines); and untouched ones whose corners were re-pointed to appended (split) normals, or
  // that name normals relatively after the insertion point: their normal indices are rewritten.
  std::vector<std::uint8_t> replaced(refined ? s.face_count : 0, 0);
  for (std::size_t f = 0; f < s.face_count; ++f) {
    const std::size_t record = s.face_record[f];
    if (pieces(f) != 1 || (refined &&
                           ((added_vertices > 0 && record >= s.vertex_insert_at) ||
                            (added_uvs > 0 && record >= s.uv_insert_at)) &&
                           has_relative_index(bytes, record))) {
      face_edits.push_back({record, Edit::face_replace, static_cast<std::uint32_t>(f)});
      replaced[f] = 1;
      continue;
    }
    if (added == 0) continue;
    bool rewrite = false;
    const std::uint32_t g = output_face(f);
    for (std::uint32_t c = mesh.face_offsets[g]; c < mesh.face_offsets[g + 1]; ++c)
      if (mesh.corner_normals[c] != kNoIndex && mesh.corner_normals[c] >= original_normals)
        rewrite = true;
    if (rewrite) face_edits.push_back({record, Edit::face, static_cast<std::uint32_t>(f)});
  }
  if (added > 0)
    for (std::uint32_t f : s.relative_normal_faces)
      if (s.face_record[f] >= s.normal_insert_at && !(refined && replaced[f]))
        face_edits.push_back({s.face_record[f], Edit::face, f});
  if (added > 0) face_edits.push_back(Edit{s.normal_insert_at, Edit::insert_normals, 0});
  if (added_vertices > 0) face_edits.push_back(Edit{s.vertex_insert_at, Edit::insert_vertices, 0});
  if (added_uvs > 0) face_edits.push_back(Edit{s.uv_insert_at, Edit::insert_uvs, 0});
  std::sort(face_edits.begin(), face_edits.end());
  face_edits.erase(std::unique(face_edits.begin(), face_edits.end(),
                               [](const Edit& a, const Edit& b) {
                                 return a.offset == b.offset && a.kind == b.kind;
                               }),
                   face_edits.end());
  std::vector<Edit> edits;
  if (normal_edits.empty() && face_edits.empty()) {
    // The usual deform: positions only, already in file order.
    return write_vertex_edits(mesh, vertex_edits, out);
  } else {
    edits.reserve(vertex_edits.size() + normal_edits.size());
    std::merge(vertex_edits.begin(), vertex_edits.end(), normal_edits.begin(), normal_edits.end(),
               std::back_inserter(edits));
    std::vector<Edit> all;
    all.reserve(edits.size() + face_edits.size());
    std::merge(edits.begin(), edits.end(), face_edits.begin(), face_edits.end(),
               std::back_inserter(all));
    edits.swap(all);
  }

  std::size_t cursor = 0;
  std::string numbers[3];
  std::vector<int> token_indices;
  std::vector<std::string> token_text;
  // Copies up to an insertion point (starting a line there if the file ends without one).
  const auto reach = [&](std::size_t offset) {
    out.append(bytes, cursor, offset - cursor);
    cursor = offset;
    if (offset == bytes.size() && !bytes.empty() && bytes.back() != '\n') out += s.eol;
  };
  for (const Edit& edit : edits) {
    switch (edit.kind) {
      case Edit::vertex:
      case Edit::normal: {
        const double* v = edit.kind == Edit::vertex ? &mesh.positions[3 * edit.index]
                                                    : &mesh.normals[3 * edit.index];
        const double* old =
            edit.kind == Edit::vertex ? &s.positions[3 * edit.index] : &s.normals[3 * edit.index];
        cursor = rewrite_xyz(bytes, cursor, edit.offset, v, old, numbers, out);
        out.flush_if_full();
        break;
      }
      case Edit::insert_vertices:
      case Edit::insert_normals: {
        reach(edit.offset);
        const bool vertices = edit.kind == Edit::insert_vertices;
        const std::vector<double>& values = vertices ? mesh.positions : mesh.normals;
        for (std::size_t i = vertices ? original_vertices : original_normals; i < values.size() / 3;
             ++i) {
          std::string& text = out.text();
          text += vertices ? "v " : "vn ";
          append_number(text, values[3 * i]);
          text += ' ';
          append_number(text, values[3 * i + 1]);
          text += ' ';
          append_number(text, values[3 * i + 2]);
          text += s.eol;
          out.flush_if_full();
        }
        break;
      }
      case Edit::insert_uvs: {
        reach(edit.offset);
        for (std::size_t i = s.uv_count; i < mesh.uv_count(); ++i) {
          std::string& text = out.text();
          text += "vt ";
          append_number(text, mesh.uvs[2 * i]);
          text += ' ';
          append_number(text, mesh.uvs[2 * i + 1]);
          text += s.eol;
          out.flush_if_full();
        }
        break;
      }
      case Edit::face_replace: {
        // The statement up to its comment or line end becomes the pieces' lines; a trailing
        // comment stays on the first of them.
        out.append(bytes, cursor, edit.offset - cursor);
        std::size_t end = edit.offset, comment = std::string::npos;
        while (end < bytes.size() && bytes[end] != '\n') {
          if (bytes[end] == '#' && comment == std::string::npos) comment = end;
          ++end;
        }
        if (end > edit.offset && bytes[end - 1] == '\r') --end;
        for (std::uint32_t g = output_face(edit.index), k = 0; k < pieces(edit.index); ++g, ++k) {
          if (k > 0) out += s.eol;
          append_face_line(out.text(), mesh, g);
          if (k == 0 && comment != std::string::npos) {
            out += ' ';
            out.append(bytes, comment, (comment < end ? end : comment) - comment);
          }
        }
        cursor = end;
        out.flush_if_full();
        break;
      }
      case Edit::face: {
        // Token k (1-based after "f") is corner face_offsets[g] + k − 1: keep its v/vt text and
        // write the normal index absolutely.
        token_indices.clear();
        token_text.clear();
        const char* b = bytes.data();
        const char* e = b + bytes.size();
        const char* p = token_end(skip_space(b + edit.offset, e), e);  // past "f"
        const std::uint32_t g = output_face(edit.index);
        const std::uint32_t start = mesh.face_offsets[g];
        const std::uint32_t corners = mesh.face_offsets[g + 1] - start;
        for (std::uint32_t k = 0; k < corners; ++k) {
          p = skip_space(p, e);
          const char* te = token_end(p, e);
          const std::uint32_t vn = mesh.corner_normals[start + k];
          if (vn != kNoIndex) {
            const char* slash = te;
            while (slash > p && slash[-1] != '/') --slash;
            std::string text(p, slash);
            text += std::to_string(static_cast<unsigned long long>(vn) + 1);
            token_indices.push_back(static_cast<int>(k + 1));
            token_text.push_back(std::move(text));
          }
          p = te;
        }
        cursor = replace_tokens(bytes, cursor, edit.offset, token_indices.data(), token_text.data(),
                                static_cast<int>(token_indices.size()), out);
        out.flush_if_full();
        break;
      }
    }
  }
  out.append(bytes, cursor, std::string::npos);
}

void write_obj_fresh(const Mesh& m, Output& out) {
  for (const std::string& c : m.comments) out += "# " + c + "\n";
  // An empty file is not a mesh (it reads as an error); an empty mesh says so.
  if (m.comments.empty() && m.vertex_count() == 0) out += std::string("# empty mesh\n");
  const auto xyz_records = [&out](const char* key, const std::vector<double>& xyz) {
    write_records(xyz.size() / 3, [key, &xyz](std::size_t i, std::string& text) {
      text += key;
      append_xyz(text, &xyz[3 * i]);
      text += '\n';
    }, out);
  };
  xyz_records("v ", m.positions);
  write_records(m.uv_count(), [&m](std::size_t i, std::string& text) {
    text += "vt ";
    append_number(text, m.uvs[2 * i]);
    text += ' ';
    append_number(text, m.uvs[2 * i + 1]);
    text += '\n';
  }, out);
  xyz_records("vn ", m.normals);
  write_records(m.face_count(), [&m](std::size_t f, std::string& text) {
    text += 'f';
    for (std::uint32_t c = m.face_offsets[f]; c < m.face_offsets[f + 1]; ++c) {
      const std::uint32_t v = m.corner_positions[c];
      std::uint32_t vt = kNoIndex, vn = kNoIndex;
      if (m.uv_binding == AttributeBinding::per_corner) vt = m.corner_uvs[c];
      if (m.uv_binding == AttributeBinding::per_vertex) vt = v;
      if (m.normal_binding == AttributeBinding::per_corner) vn = m.corner_normals[c];
      if (m.normal_binding == AttributeBinding::per_vertex) vn = v;
      text += ' ';
      append_unsigned(text, v + 1ULL);
      if (vt != kNoIndex || vn != kNoIndex) text += '/';
      if (vt != kNoIndex) append_unsigned(text, vt + 1ULL);
      if (vn != kNoIndex) {
        text += '/';
        append_unsigned(text, vn + 1ULL);
      }
    }
    text += '\n';
  }, out);
}

}  // namespace warpkit::mesh_io_detail
