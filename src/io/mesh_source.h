#pragma once
/// \file mesh_source.h (internal)
/// warpkit::MeshSource, the file behind a Mesh (where each record lies in it), and the small
/// text helpers the four format readers and writers share.

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/branch_hint.h"
#include "core/number_text.h"
#include "core/printable_text.h"
#include "warpkit/core/errors.h"
#include "warpkit/io/atomic_file.h"  // ByteSink
#include "warpkit/mesh/mesh.h"

namespace warpkit {

namespace mesh_io_detail {

enum class PlyType : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;  ///< value type (of the items, for a list)
  bool is_list = false;
  PlyType count_type = PlyType::uint8;  ///< type of a list's length
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::size_t line = 0;  ///< header line of the `element` statement
};

/// Which vertex properties warpkit reads, by slot: x y z nx ny nz u v.
enum PlySlot { kX, kY, kZ, kNx, kNy, kNz, kU, kV, kSlotCount };

}  // namespace mesh_io_detail

namespace mesh_io_detail {
struct GltfSource;  // gltf_format.cpp: the parsed model and where each vertex came from
}

struct MeshSource {
  MeshFormat format = MeshFormat::obj;
  std::shared_ptr<const mesh_io_detail::GltfSource> gltf;  ///< glTF only
  bool binary = false;
  bool big_endian = false;
  std::string bytes;  ///< the file exactly as read

  // The geometry as parsed, to tell what changed. Binary files keep no copy (the writers decode
  // the original values from `bytes`), which saves a third of the memory traffic of parsing.
  std::vector<double> positions;                       ///< text formats only
  std::vector<double> normals;                         ///< text formats only
  std::size_t position_values = 0, normal_values = 0;  ///< 3·V and 3·M as parsed
  std::size_t face_count = 0, corner_count = 0, uv_count = 0;

  /// Text formats: byte offset where vertex i's record starts (OBJ/STL `v`/`vertex` line, OFF
  /// vertex line, ascii PLY first token). Binary PLY with variable-size vertex records: the
  /// record's offset. Empty for binary STL and fixed-size binary PLY records.
  std::vector<std::size_t> vertex_record;
  std::vector<std::size_t> normal_record;  ///< OBJ: where each `vn` line starts
  std::vector<std::size_t>
      face_record;  ///< OBJ: `f` line starts; ascii STL: `facet` line starts; OFF: face lines
  std::size_t counts_at = 0;  ///< OFF: where the vertex count token starts

  // OBJ: where split normals are inserted (after the last vn line), the line ending to use,
  // and the faces that name normals by relative (negative) index after that point.
  std::size_t normal_insert_at = 0;
  std::size_t vertex_insert_at =
      0;                         ///< OBJ: after the last `v` line (refined meshes' new vertices)
  std::size_t uv_insert_at = 0;  ///< OBJ: after the last `vt` line (refined meshes' new uvs)
  std::string eol = "\n";
  std::vector<std::uint32_t> relative_normal_faces;

  // PLY
  std::vector<mesh_io_detail::PlyElement> elements;
  std::size_t vertex_element = 0;  ///< index into elements
  int slot_property[mesh_io_detail::kSlotCount] = {-1, -1, -1, -1, -1, -1, -1, -1};
  std::size_t vertex_data_begin = 0;  ///< binary: offset of the first vertex record
  std::size_t vertex_stride = 0;      ///< binary: fixed vertex record size, 0 if variable
};

namespace mesh_io_detail {

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}
inline bool is_blank(char c) { return is_space(c) || c == '\n'; }

/// One line of a text file, without its line ending.
struct Line {
  const char* begin = nullptr;
  const char* end = nullptr;
  std::size_t number = 0;  ///< 1-based
};

/// Walks a buffer line by line ('\n' or "\r\n"; a lone '\r' stays part of the line).
class LineReader {
 public:
  /// A UTF-8 byte order mark before the first line is skipped (it stays in the file's bytes).
  explicit LineReader(std::string_view text)
      : base_(text.data()), p_(text.data()), end_(text.data() + text.size()) {
    if (text.substr(0, 3) == "\xEF\xBB\xBF") p_ += 3;
  }
  bool next(Line& line) {
    if (p_ >= end_) return false;
    const char* nl =
        static_cast<const char*>(std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_)));
    const char* stop = nl ? nl : end_;
    line.begin = p_;
    line.end = (stop > p_ && stop[-1] == '\r') ? stop - 1 : stop;
    line.number = ++number_;
    p_ = nl ? nl + 1 : end_;
    return true;
  }
  std::size_t offset(const char* p) const { return static_cast<std::size_t>(p - base_); }
  std::size_t line_number() const { return number_; }
  const char* position() const { return p_; }

 private:
  const char* base_;
  const char* p_;
  const char* end_;
  std::size_t number_ = 0;
};

inline const char* skip_space(const char* p, const char* e) {
  while (p < e && is_space(*p)) ++p;
  return p;
}
inline const char* token_end(const char* p, const char* e) {
  while (p < e && !is_space(*p)) ++p;
  return p;
}

/// The token text for messages, shortened to 32 bytes (not inside a UTF-8 character), in double
/// quotes. (InputError escapes what is not printable UTF-8.)
inline std::string quoted(std::string_view token) {
  if (token.size() > 32)
    return "\"" + std::string(token.substr(0, utf8_prefix_length(token, 32))) + "…\"";
  return "\"" + std::string(token) + "\"";
}

/// A NUL byte is never text: \throw InputError `FILE:LINE: NUL byte: not a text FORMAT` at the
/// first one in bytes[from, end) (lines counted from the start of the file).
inline void check_no_nul(std::string_view bytes, std::size_t from, const std::string& file,
                         const char* format) {
  const std::size_t nul = bytes.find('\0', from);
  if (nul == std::string_view::npos) return;
  const std::size_t line =
      1 + static_cast<std::size_t>(
              std::count(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(nul), '\n'));
  throw InputError::at_line(file, line, std::string("NUL byte: not a text ") + format);
}

/// Parses a whole token as a double (core/number_text.h's parse_number: a leading '+' allowed,
/// beyond the double range ±inf). False if it is not a number.
inline bool parse_double(const char* b, const char* e, double& out) {
  return parse_number(std::string_view(b, static_cast<std::size_t>(e - b)), out);
}

/// Parses a whole token as a signed 64-bit integer (a leading '+' allowed).
inline bool parse_int(const char* b, const char* e, long long& out) {
  const bool plus = b < e && *b == '+';
  if (plus) ++b;
  if (b == e || (plus && *b == '-')) return false;
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

/// Parses the whitespace-separated numbers of [p, e), up to a `#` comment, storing the first
/// `max` in `out`; returns how many there are. A token that is not a number, or (when `what` is
/// not null) a value that is not finite, goes to `fail` with the message (fail must throw).
template <class Fail>
int read_numbers(const char* p, const char* e, double* out, int max, const char* what,
                 const Fail& fail) {
  int n = 0;
  for (p = skip_space(p, e); p < e && *p != '#'; p = skip_space(p, e)) {
    const char* te = token_end(p, e);
    const std::string_view token(p, static_cast<std::size_t>(te - p));
    double v;
    if (!parse_double(p, te, v)) fail("expected a number, got " + quoted(token));
    if (what && !std::isfinite(v)) fail(std::string(what) + " is not finite: " + quoted(token));
    if (n < max) out[n] = v;
    ++n;
    p = te;
  }
  return n;
}

/// `v` rounded to float. \throw LossError when it is beyond the float range (it would become
/// infinite); `where` + `name` (may be null) name the file format's field for the message.
inline float checked_float(double v, const Mesh& mesh, const char* where,
                           const std::string* name = nullptr) {
  const float f = static_cast<float>(v);
  if (WARPKIT_UNLIKELY(std::isinf(f) && !std::isinf(v))) {
    std::string text;
    append_number(text, v);
    throw LossError(std::string(where) + (name ? *name : std::string()) + " of " +
                    (mesh.source_name.empty() ? std::string("the mesh") : mesh.source_name) +
                    " cannot hold " + text + " (beyond the float range); write .obj");
  }
  return f;
}

/// Bitwise equality (so 0.0 and -0.0 differ and the empty rig changes nothing).
inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
inline bool same_point(const double* a, const double* b) {
  return std::memcmp(a, b, 3 * sizeof(double)) == 0;
}

/// Where the streaming writers put a file's bytes: small pieces (numbers, edited records) are
/// gathered in a buffer of about kFlush bytes that is handed to the sink whenever it fills; long
/// unchanged spans of the source go to the sink directly, never copied. So writing a deformed
/// mesh builds no whole-file string: the file goes out record by record.
class Output {
 public:
  static constexpr std::size_t kFlush = std::size_t{1} << 20;  ///< buffer size handed on, bytes
  static constexpr std::size_t kDirect = 64 << 10;  ///< spans at least this long skip the buffer

  explicit Output(const ByteSink& sink) : sink_(sink) { buffer_.reserve(kFlush + (64 << 10)); }
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;

  /// The buffer, for appending small pieces (call flush_if_full after each record).
  std::string& text() { return buffer_; }
  void append(const char* p, std::size_t n) {
    if (n >= kDirect) {
      flush();
      sink_(std::string_view(p, n));
    } else {
      buffer_.append(p, n);
    }
  }
  /// bytes[from, from + n) (n = npos: to the end).
  void append(const std::string& bytes, std::size_t from, std::size_t n) {
    n = std::min(n, bytes.size() - from);
    append(bytes.data() + from, n);
  }
  Output& operator+=(const std::string& s) {
    buffer_ += s;
    return *this;
  }
  Output& operator+=(char c) {
    buffer_ += c;
    return *this;
  }
  void flush_if_full() {
    if (buffer_.size() >= kFlush) flush();
  }
  /// Hands the buffer on (call once at the end).
  void flush() {
    if (buffer_.empty()) return;
    sink_(buffer_);
    buffer_.clear();
  }

 private:
  const ByteSink& sink_;
  std::string buffer_;
};

/// The decimal digits of `v` (no allocation, unlike std::to_string).
inline void append_unsigned(std::string& out, std::uint64_t v) {
  char digits[20];
  const auto r = std::to_chars(digits, digits + sizeof digits, v);
  out.append(digits, static_cast<std::size_t>(r.ptr - digits));
}

/// Records 0 … count − 1 written to `out` in order, record i being what `format(i, text)` appends
/// to a text, on all threads. Chunks of kChunk records are formatted by whichever thread is free,
/// each into that thread's own buffer (reused), and handed on in record order (`omp ordered`) as
/// soon as the chunk before them has been: the writing (the sink's system calls, the kernel's copy
/// into the page cache) overlaps the formatting of the next chunks, and no thread waits for a
/// round of chunks to end. The bytes are those of the one-thread loop, whatever the thread count
/// or schedule. `format` must not throw; an exception of the sink is rethrown here, after the
/// threads have stopped (nothing after the failed write is handed on).
template <class Format>
void write_records(std::size_t count, const Format& format, Output& out) {
  int threads = 1;
#ifdef _OPENMP
  threads = std::max(1, omp_get_max_threads());
#endif
  if (threads == 1 || count < 4096) {
    for (std::size_t i = 0; i < count; ++i) {
      format(i, out.text());
      out.flush_if_full();
    }
    return;
  }
  // 4096 records (100–200 KB of text): small enough that the threads end within a fraction of a
  // millisecond of each other, large enough to go to the sink directly (Output::kDirect).
  constexpr std::size_t kChunk = 4096;
  const long long chunks = static_cast<long long>((count + kChunk - 1) / kChunk);
  std::exception_ptr error;
  std::atomic<bool> failed{false};  // after a failed write the chunks left are not formatted
#pragma omp parallel num_threads(threads)
  {
    std::string text;
#pragma omp for ordered schedule(dynamic, 1)
    for (long long c = 0; c < chunks; ++c) {
      text.clear();
      if (!failed.load(std::memory_order_relaxed)) {
        const std::size_t b = static_cast<std::size_t>(c) * kChunk;
        const std::size_t e = std::min(count, b + kChunk);
        for (std::size_t i = b; i < e; ++i) format(i, text);
      }
#pragma omp ordered
      if (!failed.load(std::memory_order_relaxed)) {
        try {
          out.append(text.data(), text.size());
          out.flush_if_full();
        } catch (...) {
          error = std::current_exception();
          failed = true;
        }
      }
    }
  }
  if (error) std::rethrow_exception(error);
}

/// Replaces whitespace-separated tokens of one record: `replacements[k]` (if non-empty) for
/// token `indices[k]` (increasing) of the record starting at `record`. Appends the bytes from
/// `cursor` up to the last replaced token's end to `out`, and returns the new cursor.
/// (`Out`: std::string or Output.)
template <class Out>
std::size_t replace_tokens(const std::string& bytes, std::size_t cursor, std::size_t record,
                           const int* indices, const std::string* replacements, int count,
                           Out& out) {
  const char* b = bytes.data();
  const char* e = b + bytes.size();
  const char* p = b + record;
  int token = 0;
  for (int k = 0; k < count; ++k) {
    const char* te = p;
    for (;;) {
      while (p < e && is_blank(*p)) ++p;
      te = p;
      while (te < e && !is_blank(*te)) ++te;
      if (token == indices[k]) break;
      ++token;
      p = te;
    }
    out.append(b + cursor, static_cast<std::size_t>(p - (b + cursor)));
    out += replacements[k];
    cursor = static_cast<std::size_t>(te - b);
    p = te;
    ++token;
  }
  return cursor;
}

/// Per-format parsers (obj_format.cpp, …): fill `mesh` and its source from `source->bytes`.
void parse_obj(Mesh& mesh, MeshSource& source);
/// parse_obj in `chunks` pieces of whole lines parsed in parallel (1: the serial parser); the
/// result, errors included, is the same for every `chunks` (parse_obj picks it by size and threads).
void parse_obj_chunked(Mesh& mesh, MeshSource& source, std::size_t chunks);
/// After a parser filled `mesh` from `source`: the mesh's encoding, the source's snapshot of the
/// parsed positions and normals (text formats: what the lossless writer compares against) and
/// its counts, and `mesh.source` set. The last step of every parse (mesh_io.cpp).
void attach_source(Mesh& mesh, std::shared_ptr<MeshSource> source);
void parse_ply(Mesh& mesh, MeshSource& source);
void parse_stl(Mesh& mesh, MeshSource& source);
void parse_off(Mesh& mesh, MeshSource& source);
void parse_gltf(Mesh& mesh, MeshSource& source);  ///< gltf_format.cpp (.gltf and .glb)

/// Lossless writers: `mesh.source` is of their format and the faces are as read. OBJ and PLY
/// stream their output (Output); call flush at the end.
void write_obj_lossless(const Mesh& mesh, Output& out);
void write_ply_lossless(const Mesh& mesh, Output& out);
std::string write_stl_lossless(const Mesh& mesh);
std::string write_off_lossless(const Mesh& mesh);
std::string write_gltf_lossless(const Mesh& mesh, bool binary);  ///< binary: .glb, else .gltf

/// Fresh writers (a mesh built in code, or converted from another format; the loss checks are
/// done): the whole file from the arrays, shortest round-trip numbers.
void write_obj_fresh(const Mesh& mesh, Output& out);  ///< streamed (write_records)
void write_ply_fresh(const Mesh& mesh, Output& out);  ///< ascii, double properties; streamed
std::string write_stl_fresh(const Mesh& mesh);  ///< ascii, fan-triangulated faces
std::string write_off_fresh(const Mesh& mesh);
/// A fresh glTF (`binary`: .glb): one node, one triangle primitive, vertices split where corners
/// differ in normal or uv.
std::string write_gltf_fresh(const Mesh& mesh, bool binary);

/// The attribute (normals or uvs, `width` numbers each) of each vertex when every corner at a
/// vertex carries the same values and every vertex has one; false otherwise.
bool per_vertex_values(const Mesh& mesh, const std::vector<double>& values,
                       AttributeBinding binding, const std::vector<std::uint32_t>& corner_index,
                       int width, std::vector<double>& out);
/// Appends `x y z` (shortest round-trip numbers).
void append_xyz(std::string& out, const double* v);
/// PLY and OFF faces: `n i0 … in-1` per line, 0-based (append_face_list: face f's line).
void append_face_list(std::string& out, const Mesh& m, std::size_t f);
void append_face_lists(std::string& out, const Mesh& m);

/// Whether write_ply_lossless can write the refined `mesh` (refine.h) in place: every vertex
/// property is one warpkit holds (x y z, normals, uvs), and the face index type holds the new
/// vertex indices.
bool ply_refinable(const Mesh& mesh);

/// Unit normal of triangle (a, b, c) by the right-hand rule; zero for a degenerate triangle.
void triangle_normal(const double* a, const double* b, const double* c, double* n);

}  // namespace mesh_io_detail
}  // namespace warpkit
