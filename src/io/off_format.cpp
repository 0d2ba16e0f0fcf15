// OFF (Object File Format, with the C/N/ST variants) reading and lossless writing.
#include <cmath>
#include <cstring>

#include "io/mesh_source.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit::mesh_io_detail {
namespace {

class OffParser {
 public:
  OffParser(Mesh& mesh, MeshSource& source)
      : mesh_(mesh), source_(source), file_(mesh.source_name), reader_(source.bytes) {}

  void run() {
    if (source_.bytes.empty()) throw InputError::in_file(file_, "empty file");
    check_no_nul(source_.bytes, 0, file_, "OFF");
    // Header keyword: [ST][C][N]OFF, optionally followed by the counts on the same line.
    const char* p = nullptr;
    const char* e = nullptr;
    if (!content_line(p, e)) fail_at_end("file has no \"OFF\" header");
    const char* te = token_end(p, e);
    std::string_view key(p, static_cast<std::size_t>(te - p));
    std::string_view prefix = key;
    if (prefix.size() < 3 || prefix.substr(prefix.size() - 3) != "OFF")
      fail("expected \"OFF\", got " + quoted(key));
    prefix.remove_suffix(3);
    if (prefix.substr(0, 2) == "ST") uvs_ = true, prefix.remove_prefix(2);
    if (!prefix.empty() && prefix[0] == 'C') colours_ = true, prefix.remove_prefix(1);
    if (!prefix.empty() && prefix[0] == 'N') normals_ = true, prefix.remove_prefix(1);
    if (!prefix.empty())
      fail("unsupported OFF variant " + quoted(key) + " (supported: [ST][C][N]OFF, 3D)");
    p = skip_space(te, e);
    if (p < e && std::string_view(p, static_cast<std::size_t>(token_end(p, e) - p)) == "BINARY")
      fail("binary OFF is not supported");
    if (p == e && !content_line(p, e)) fail_at_end("file ends before the vertex and face counts");
    long long counts[3] = {0, 0, 0};
    int n = 0;
    source_.counts_at = reader_.offset(p);
    for (; p < e; p = skip_space(p, e)) {
      te = token_end(p, e);
      if (n == 3 || !parse_int(p, te, counts[n]) || counts[n] < 0)
        fail("expected vertex, face and edge counts, got " +
             quoted(std::string_view(p, static_cast<std::size_t>(e - p))));
      ++n;
      p = te;
    }
    if (n < 2) fail("expected vertex, face and edge counts");
    const auto vertices = static_cast<unsigned long long>(counts[0]);
    const auto faces = static_cast<unsigned long long>(counts[1]);
    // Reject lying counts before allocating: a vertex line takes at least 6 bytes ("0 0 0\n"),
    // a face line at least 8 ("3 0 1 2\n"); the last line may lack its '\n'.
    const std::size_t left = source_.bytes.size() - reader_.offset(reader_.position());
    if (vertices > left || faces > left || vertices * 6 + faces * 8 > left + 1)
      fail("header declares " + std::to_string(vertices) + " vertices and " +
           std::to_string(faces) + " faces, more than the " + std::to_string(left) +
           " bytes that follow can hold");
    if (vertices >= kNoIndex) fail("more than 4294967294 vertices");
    mesh_.positions.reserve(3 * vertices);
    source_.vertex_record.reserve(vertices);
    if (normals_) mesh_.normals.reserve(3 * vertices);
    for (std::size_t i = 0; i < vertices; ++i) {
      if (!content_line(p, e))
        fail_at_end("file ends after " + std::to_string(i) + " of " + std::to_string(vertices) +
                    " vertices");
      vertex(p, e);
    }
    mesh_.face_offsets.reserve(faces + 1);
    source_.face_record.reserve(faces);
    mesh_.face_offsets.push_back(0);
    for (std::size_t f = 0; f < faces; ++f) {
      if (!content_line(p, e))
        fail_at_end("file ends after " + std::to_string(f) + " of " + std::to_string(faces) +
                    " faces");
      face(p, e);
    }
    if (mesh_.face_offsets.size() == 1) mesh_.face_offsets.clear();
    if (normals_) mesh_.normal_binding = AttributeBinding::per_vertex;
    if (uvs_) mesh_.uv_binding = AttributeBinding::per_vertex;
    // Whatever follows the faces stays in the file as read.
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError::at_line(file_, line_, message);
  }
  [[noreturn]] void fail_at_end(const std::string& message) const {
    throw InputError::at_line(file_, reader_.line_number(), message);
  }

  /// The next line with content, without its `#` comment; records its start.
  bool content_line(const char*& p, const char*& e) {
    Line line;
    while (reader_.next(line)) {
      const char* hash = static_cast<const char*>(
          std::memchr(line.begin, '#', static_cast<std::size_t>(line.end - line.begin)));
      if (hash) mesh_.comments.emplace_back(skip_space(hash + 1, line.end), line.end);
      e = hash ? hash : line.end;
      while (e > line.begin && is_space(e[-1])) --e;
      p = skip_space(line.begin, e);
      if (p == e) continue;
      line_ = line.number;
      record_ = reader_.offset(line.begin);
      return true;
    }
    return false;
  }

  /// The numbers of a vertex or face-colour part of a line; more than `max` is an error.
  int numbers(const char* p, const char* e, double* out, int max, const char* what,
              const char* line_kind) {
    const int n = read_numbers(p, e, out, max, what, [this](const std::string& m) { fail(m); });
    if (n > max)
      fail(std::string("too many numbers on a ") + line_kind + " line (at most " +
           std::to_string(max) + ")");
    return n;
  }

  void vertex(const char* p, const char* e) {
    double v[16];
    const int n = numbers(p, e, v, 16, "vertex coordinate", "vertex");
    const int needed = 3 + (normals_ ? 3 : 0) + (uvs_ ? 2 : 0) + (colours_ ? 3 : 0);
    if (n < needed)
      fail("vertex needs " + std::to_string(needed) + " numbers" +
           (needed > 3 ? " for this OFF variant" : "") + ", got " + std::to_string(n));
    mesh_.positions.insert(mesh_.positions.end(), v, v + 3);
    if (normals_) mesh_.normals.insert(mesh_.normals.end(), v + 3, v + 6);
    if (uvs_) mesh_.uvs.insert(mesh_.uvs.end(), v + n - 2, v + n);
    // A colour after x y z [normal] (COFF, or extra numbers in a plain OFF).
    if (colours_ || n - needed >= 3) ++mesh_.colored_vertices;
    source_.vertex_record.push_back(record_);
  }

  void face(const char* p, const char* e) {
    const char* te = token_end(p, e);
    long long n = 0;
    if (!parse_int(p, te, n))
      fail("expected a face vertex count, got " +
           quoted(std::string_view(p, static_cast<std::size_t>(te - p))));
    if (n < 3) fail("face needs at least 3 vertices, got " + std::to_string(n));
    if (static_cast<unsigned long long>(n) > kMaxFaceCorners)
      fail("face has " + std::to_string(n) + " vertices (at most " +
           std::to_string(kMaxFaceCorners) + ")");
    const std::size_t vertices = mesh_.vertex_count();
    long long k = 0;
    for (p = skip_space(te, e); k < n; p = skip_space(p, e), ++k) {
      if (p == e) {
        mesh_.corner_positions.resize(mesh_.corner_positions.size() - static_cast<std::size_t>(k));
        fail("face declares " + std::to_string(n) + " vertices but lists " + std::to_string(k));
      }
      te = token_end(p, e);
      long long index = 0;
      if (!parse_int(p, te, index))
        fail("expected a vertex index, got " +
             quoted(std::string_view(p, static_cast<std::size_t>(te - p))));
      if (index < 0 || static_cast<unsigned long long>(index) >= vertices)
        fail("face index " + std::to_string(index) + " out of range (" + std::to_string(vertices) +
             " vertices)");
      mesh_.corner_positions.push_back(static_cast<std::uint32_t>(index));
      p = te;
    }
    if (p < e) {
      double colour[4];
      numbers(p, e, colour, 4, "face colour", "face");
      ++mesh_.colored_faces;
    }
    if (mesh_.corner_positions.size() >= kNoIndex) fail("more than 4294967294 face corners");
    mesh_.face_offsets.push_back(static_cast<std::uint32_t>(mesh_.corner_positions.size()));
    source_.face_record.push_back(record_);
  }

  Mesh& mesh_;
  MeshSource& source_;
  const std::string& file_;
  LineReader reader_;
  std::size_t line_ = 0;
  std::size_t record_ = 0;
  bool uvs_ = false, colours_ = false, normals_ = false;
};

}  // namespace

void parse_off(Mesh& mesh, MeshSource& source) { OffParser(mesh, source).run(); }

namespace {

/// Rewrites the changed numbers of vertices [0, count) (positions, and NOFF normals) after
/// `cursor`; returns the new cursor (unchanged when nothing changed).
std::size_t rewrite_vertices(const Mesh& mesh, std::size_t count, std::size_t cursor,
                             std::string& out) {
  const MeshSource& s = *mesh.source;
  const bool normals = mesh.normal_binding == AttributeBinding::per_vertex;
  int idx[6];
  std::string text[6];
  for (std::size_t i = 0; i < count; ++i) {
    int n = 0;
    for (int a = 0; a < 3; ++a) {
      if (same_bits(mesh.positions[3 * i + a], s.positions[3 * i + a])) continue;
      text[n].clear();
      append_number(text[n], mesh.positions[3 * i + a]);
      idx[n++] = a;
    }
    if (normals) {
      for (int a = 0; a < 3; ++a) {
        if (same_bits(mesh.normals[3 * i + a], s.normals[3 * i + a])) continue;
        text[n].clear();
        append_number(text[n], mesh.normals[3 * i + a]);
        idx[n++] = 3 + a;
      }
    }
    if (n == 0) continue;
    if (out.empty()) out.reserve(s.bytes.size() + 16 * mesh.vertex_count());
    cursor = replace_tokens(s.bytes, cursor, s.vertex_record[i], idx, text, n, out);
  }
  return cursor;
}

/// End of the line holding `offset` (before its '\n', and before a '\r' ending it).
std::size_t line_end(const std::string& bytes, std::size_t offset) {
  std::size_t end = bytes.find('\n', offset);
  if (end == std::string::npos) end = bytes.size();
  if (end > offset && bytes[end - 1] == '\r') --end;
  return end;
}

/// A refined mesh (refine.h): the header's counts rewritten, changed vertices rewritten, the new
/// vertices after the last one, each refined face's line replaced by its pieces' lines (the face
/// colour copied to each); comments and whatever follows the faces kept.
std::string write_off_refined(const Mesh& mesh) {
  const MeshSource& s = *mesh.source;
  const std::string& bytes = s.bytes;
  const std::size_t original = s.position_values / 3;
  const bool normals = mesh.normal_binding == AttributeBinding::per_vertex;
  const bool uvs = mesh.uv_binding == AttributeBinding::per_vertex;
  const std::string eol = bytes.find("\r\n") != std::string::npos ? "\r\n" : "\n";
  std::vector<std::uint32_t> first(s.face_count + 1, 0);
  for (std::uint32_t origin : mesh.face_origin) ++first[origin + 1];
  for (std::size_t f = 0; f < s.face_count; ++f) first[f + 1] += first[f];

  std::string out;
  out.reserve(bytes.size() + 32 * (mesh.vertex_count() - original) + 16 * mesh.corner_count());
  const int count_tokens[2] = {0, 1};
  const std::string counts[2] = {std::to_string(mesh.vertex_count()),
                                 std::to_string(mesh.face_count())};
  std::size_t cursor = replace_tokens(bytes, 0, s.counts_at, count_tokens, counts, 2, out);
  cursor = rewrite_vertices(mesh, original, cursor, out);
  if (original > 0 && mesh.vertex_count() > original) {
    std::size_t end = bytes.find('\n', s.vertex_record[original - 1]);
    end = end == std::string::npos ? bytes.size() : end + 1;
    out.append(bytes, cursor, end - cursor);
    cursor = end;
    if (bytes.back() != '\n' && end == bytes.size()) out += eol;
    for (std::size_t i = original; i < mesh.vertex_count(); ++i) {
      const auto three = [&](const double* v) {
        for (int a = 0; a < 3; ++a) {
          if (a) out += ' ';
          append_number(out, v[a]);
        }
      };
      three(&mesh.positions[3 * i]);
      if (normals) {
        out += ' ';
        three(&mesh.normals[3 * i]);
      }
      if (uvs) {
        out += ' ';
        append_number(out, mesh.uvs[2 * i]);
        out += ' ';
        append_number(out, mesh.uvs[2 * i + 1]);
      }
      out += eol;
    }
  }
  for (std::size_t f = 0; f < s.face_count; ++f) {
    if (first[f + 1] - first[f] == 1) continue;
    // The line: count, indices, then an optional colour and comment, kept after each piece.
    const std::size_t record = s.face_record[f];
    const std::size_t end = line_end(bytes, record);
    const char* b = bytes.data();
    const char* p = skip_space(b + record, b + end);
    long long corners = 0;
    parse_int(p, token_end(p, b + end), corners);  // as read: a valid count
    for (long long k = 0; k <= corners && p < b + end; ++k)
      p = skip_space(token_end(p, b + end), b + end);
    const char* comment =
        static_cast<const char*>(std::memchr(p, '#', static_cast<std::size_t>(b + end - p)));
    const char* colour_end = comment ? comment : b + end;
    while (colour_end > p && is_space(colour_end[-1])) --colour_end;
    const std::string colour(p, colour_end);
    out.append(bytes, cursor, record - cursor);
    for (std::uint32_t g = first[f]; g < first[f + 1]; ++g) {
      if (g > first[f]) out += eol;
      out += std::to_string(mesh.face_offsets[g + 1] - mesh.face_offsets[g]);
      for (std::uint32_t c = mesh.face_offsets[g]; c < mesh.face_offsets[g + 1]; ++c)
        out += ' ' + std::to_string(mesh.corner_positions[c]);
      if (!colour.empty()) out += ' ' + colour;
      if (g == first[f] && comment) out += ' ' + std::string(comment, b + end);
    }
    cursor = end;
  }
  out.append(bytes, cursor, std::string::npos);
  return out;
}

}  // namespace

std::string write_off_lossless(const Mesh& mesh) {
  if (!mesh.face_origin.empty()) return write_off_refined(mesh);
  const MeshSource& s = *mesh.source;
  std::string out;
  const std::size_t cursor = rewrite_vertices(mesh, mesh.vertex_count(), 0, out);
  if (cursor == 0) return s.bytes;
  out.append(s.bytes, cursor, std::string::npos);
  return out;
}

std::string write_off_fresh(const Mesh& m) {
  std::vector<double> normals;
  const bool has_normals =
      m.normal_binding != AttributeBinding::none &&
      per_vertex_values(m, m.normals, m.normal_binding, m.corner_normals, 3, normals);
  std::string out = has_normals ? "NOFF\n" : "OFF\n";
  for (const std::string& c : m.comments) out += "# " + c + "\n";
  out += std::to_string(m.vertex_count()) + " " + std::to_string(m.face_count()) + " 0\n";
  for (std::size_t i = 0; i < m.vertex_count(); ++i) {
    append_xyz(out, &m.positions[3 * i]);
    if (has_normals) {
      out += ' ';
      append_xyz(out, &normals[3 * i]);
    }
    out += '\n';
  }
  append_face_lists(out, m);
  return out;
}

}  // namespace warpkit::mesh_io_detail
