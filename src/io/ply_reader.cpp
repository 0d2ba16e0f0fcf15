// PLY reading: the header, then ascii or binary (either byte order) data.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>

#include "core/branch_hint.h"
#include "core/memory_advice.h"
#include "io/ply_codec.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit::mesh_io_detail {
namespace {

class PlyParser {
 public:
  PlyParser(Mesh& mesh, MeshSource& source)
      : mesh_(mesh), source_(source), file_(mesh.source_name) {}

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
  [[noreturn]] void fail_line(std::size_t line, const std::string& m) const {
    throw InputError::at_line(file_, line, m);
  }
  [[noreturn]] void fail_byte(std::size_t offset, const std::string& m) const {
    throw InputError::at_byte(file_, offset, m);
  }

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
        if (words.size() != 2)
          fail_line(n, "expected \"format ascii|binary_little_endian|binary_big_endian 1.0\"");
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
          if (words.size() != 4)
            fail_line(n, "expected \"property list COUNT_TYPE ITEM_TYPE NAME\"");
          if (!parse_type(words[1], prop.count_type))
            fail_line(n, "unknown property type " + quoted(words[1]));
          if (!parse_type(words[2], prop.type))
            fail_line(n, "unknown property type " + quoted(words[2]));
          if (!is_integer(prop.count_type))
            fail_line(n, "list length type " + quoted(words[1]) + " is not an integer type");
          prop.is_list = true;
          prop.name = std::string(words[3]);
        } else {
          if (words.size() != 2) fail_line(n, "expected \"property TYPE NAME\"");
          if (!parse_type(words[0], prop.type))
            fail_line(n, "unknown property type " + quoted(words[0]));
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
      if (el.properties.empty() && el.count > 0)
        fail_line(el.line, "element " + el.name + " has no properties");
      if (el.name == "vertex" && !vertex_found) {
        vertex_found = true;
        source_.vertex_element = k;
        vertex_count_ = el.count;
        for (std::size_t i = 0; i < el.properties.size(); ++i) {
          const std::string& name = el.properties[i].name;
          static const char* const kSlotNames[kSlotCount][3] = {
              {"x", "", ""},  {"y", "", ""},  {"z", "", ""},           {"nx", "", ""},
              {"ny", "", ""}, {"nz", "", ""}, {"u", "s", "texture_u"}, {"v", "t", "texture_v"}};
          int slot = -1;
          for (int s = 0; s < kSlotCount && slot < 0; ++s)
            for (const char* alias : kSlotNames[s])
              if (*alias && name == alias) slot = s;
          if (slot >= 0 && source_.slot_property[slot] < 0) {
            if (el.properties[i].is_list)
              fail_line(el.line, "vertex property " + name + " must not be a list");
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
                mesh_.extra_data.push_back("PLY property vertex." +
                                           el.properties[source_.slot_property[s]].name);
                source_.slot_property[s] = -1;
              }
        }
      } else if (el.name == "face" && face_element_ < 0) {
        face_element_ = static_cast<int>(k);
        for (std::size_t i = 0; i < el.properties.size(); ++i) {
          const PlyProperty& prop = el.properties[i];
          if ((prop.name == "vertex_indices" || prop.name == "vertex_index") && prop.is_list &&
              face_list_ < 0) {
            if (!is_integer(prop.type))
              fail_line(el.line, "face vertex_indices must be an integer list");
            face_list_ = static_cast<int>(i);
          } else if (prop.name == "red" || prop.name == "green" || prop.name == "blue" ||
                     prop.name == "alpha") {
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
        record += source_.binary ? type_size(p.is_list ? p.count_type : p.type)
                                 : 2;  // ascii: digit + separator
      const unsigned long long total = el.count * record;
      if ((record && el.count > left) || (record && total / record != el.count) ||
          needed + total > left + 1) {
        fail_line(el.line, "element " + el.name + " declares " + std::to_string(el.count) +
                               " records (at least " +
                               (record && total / record == el.count ? std::to_string(total)
                                                                     : std::string("2^64")) +
                               " bytes) but only " + std::to_string(left) +
                               " bytes follow the header");
      }
      needed += total;
    }
  }

  /// `sized`: the arrays are sized (zeroed) for the values to be stored by index; else the
  /// caller appends them.
  void begin_vertices(const PlyElement& el, bool sized = true) {
    if (el.count >= kNoIndex) fail_line(el.line, "more than 4294967294 vertices");
    if (sized) {
      mesh_.positions.resize(3 * el.count);
      if (source_.slot_property[kNx] >= 0) mesh_.normals.resize(3 * el.count);
      if (source_.slot_property[kU] >= 0) mesh_.uvs.resize(2 * el.count);
    }
    if (vertex_colours_) mesh_.colored_vertices = el.count;
  }
  void begin_faces(const PlyElement& el) {
    memory::reserve_huge(mesh_.face_offsets, el.count + 1);
    // Most faces are triangles; the file size bounds the count, so this never over-allocates much.
    memory::reserve_huge(mesh_.corner_positions, 3 * el.count);
    mesh_.face_offsets.push_back(0);
    if (face_colours_) mesh_.colored_faces = el.count;
  }

  /// Stores vertex i's slot value; `where` locates it for messages.
  template <class Fail>
  void vertex_value(std::size_t i, int slot, double v, const Fail& fail) {
    if (!std::isfinite(v))
      fail(std::string("vertex property ") + vertex_props()[source_.slot_property[slot]].name +
           " is not finite");
    if (slot <= kZ)
      mesh_.positions[3 * i + slot] = v;
    else if (slot <= kNz)
      mesh_.normals[3 * i + slot - kNx] = v;
    else
      mesh_.uvs[2 * i + slot - kU] = v;
  }
  const std::vector<PlyProperty>& vertex_props() const {
    return source_.elements[source_.vertex_element].properties;
  }

  template <class Fail>
  void face_size_check(long long n, const Fail& fail) const {
    if (n < 3) fail("face needs at least 3 vertices, got " + std::to_string(n));
    if (static_cast<unsigned long long>(n) > kMaxFaceCorners)
      fail("face has " + std::to_string(n) + " vertices (at most " +
           std::to_string(kMaxFaceCorners) + ")");
  }
  template <class Fail>
  void face_index(long long index, const Fail& fail) {
    if (WARPKIT_UNLIKELY(index < 0 || static_cast<unsigned long long>(index) >= vertex_count_))
      fail("face vertex index " + std::to_string(index) + " out of range (" +
           std::to_string(vertex_count_) + " vertices)");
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
      if (is_vertex) begin_vertices(el, !fixed);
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
          fail_byte(size, "file ends inside element vertex (" + std::to_string(el.count) +
                              " records of " + std::to_string(stride) + " bytes need " +
                              std::to_string(el.count * stride) + ", " + std::to_string(size - at) +
                              " left)");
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
        const std::size_t end = at + el.count * stride;
        if (k + 1 < source_.elements.size() && static_cast<int>(k + 1) == face_element_ &&
            common_faces(source_.elements[k + 1])) {
          // The usual file: vertices, then faces. Both are parsed at once, on two threads; a
          // vertex error comes first in the file, so it is the one reported.
          const PlyElement& faces = source_.elements[k + 1];
          begin_faces(faces);
          std::size_t face_at = end;
          std::exception_ptr errors[2];
          const bool two = el.count * stride > (std::size_t{1} << 20);
#pragma omp parallel sections num_threads(2) if (two)
          {
#pragma omp section
            {
              try {
                fixed_vertices(el, at, stride, offset, slots, used);
              } catch (...) {
                errors[0] = std::current_exception();
              }
            }
#pragma omp section
            {
              try {
                face_records(faces, face_at);
              } catch (...) {
                errors[1] = std::current_exception();
              }
            }
          }
          for (const std::exception_ptr& e : errors)
            if (e) std::rethrow_exception(e);
          at = face_at;
          ++k;  // the faces are read
          continue;
        }
        fixed_vertices(el, at, stride, offset, slots, used);
        at = end;
        continue;
      }
      if (is_face && common_faces(el)) {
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
              fail_byte(size, "file ends inside element " + el.name + " record " +
                                  std::to_string(i) + " (of " + std::to_string(el.count) + ")");
          };
          if (!prop.is_list) {
            need(type_size(prop.type));
            if (is_vertex) {
              for (int s = 0; s < kSlotCount; ++s)
                if (source_.slot_property[s] == static_cast<int>(pi)) {
                  const std::size_t where = at;
                  vertex_value(i, s, load_value(base + at, prop.type, big),
                               [&](const std::string& m) { fail_byte(where, m); });
                }
            }
            at += type_size(prop.type);
            continue;
          }
          need(type_size(prop.count_type));
          const double count = load_value(base + at, prop.count_type, big);
          const std::size_t count_at = at;
          at += type_size(prop.count_type);
          if (count < 0)
            fail_byte(count_at,
                      "negative list length " + std::to_string(static_cast<long long>(count)));
          const auto n = static_cast<unsigned long long>(count);
          const bool indices = is_face && static_cast<int>(pi) == face_list_;
          if (indices)
            face_size_check(static_cast<long long>(n),
                            [&](const std::string& m) { fail_byte(count_at, m); });
          if (n > (size - at) / type_size(prop.type))
            fail_byte(count_at,
                      "list of " + std::to_string(n) + " items runs past the end of the file");
          if (indices) {
            for (unsigned long long q = 0; q < n; ++q) {
              const std::size_t where = at + q * type_size(prop.type);
              face_index(static_cast<long long>(load_value(base + where, prop.type, big)),
                         [&](const std::string& m) { fail_byte(where, m); });
            }
            if (mesh_.corner_positions.size() >= kNoIndex)
              fail_byte(count_at, "more than 4294967294 face corners");
            mesh_.face_offsets.push_back(static_cast<std::uint32_t>(mesh_.corner_positions.size()));
          }
          at += n * type_size(prop.type);
        }
      }
    }
  }

  /// Fixed-size binary vertex records, converted a block of whole records at a time, column by
  /// column (decode_column), and appended to the arrays (nothing sized and zeroed first). A
  /// block with a value that is not finite is read again value by value, which reports the
  /// first one exactly as the per-property path does.
  void fixed_vertices(const PlyElement& el, std::size_t at, std::size_t stride,
                      const std::size_t* offset, const int* slots, int used) {
    const auto* base = reinterpret_cast<const unsigned char*>(source_.bytes.data());
    const bool big = source_.big_endian;
    memory::reserve_huge(mesh_.positions, 3 * el.count);
    if (source_.slot_property[kNx] >= 0) mesh_.normals.reserve(3 * el.count);
    if (source_.slot_property[kU] >= 0) mesh_.uvs.reserve(2 * el.count);
    constexpr std::size_t kBlock = 1024;  // records per block: its 64 KiB of doubles stay in L2
    std::vector<double> scratch(8 * kBlock);  // on the heap: small stacks (WebAssembly) too
    double* xyz = scratch.data();
    double* normal = xyz + 3 * kBlock;
    double* uv = normal + 3 * kBlock;
    for (std::size_t first = 0; first < el.count; first += kBlock) {
      const std::size_t n = std::min(kBlock, static_cast<std::size_t>(el.count - first));
      const unsigned char* records = base + at + first * stride;
      bool finite = true;
      for (int u = 0; u < used; ++u) {
        const int slot = slots[u];
        const PlyType type = el.properties[source_.slot_property[slot]].type;
        double* out = slot <= kZ ? xyz + slot : slot <= kNz ? normal + (slot - kNx) : uv + (slot - kU);
        finite &= decode_column(records, stride, offset[u], n, type, big, out,
                                slot <= kNz ? 3 : 2);
      }
      if (WARPKIT_UNLIKELY(!finite)) {  // (throws: a value of this block is not finite)
        mesh_.positions.resize(3 * el.count);
        if (source_.slot_property[kNx] >= 0) mesh_.normals.resize(3 * el.count);
        if (source_.slot_property[kU] >= 0) mesh_.uvs.resize(2 * el.count);
        for (std::size_t i = first; i < first + n; ++i)
          for (int u = 0; u < used; ++u) {
            const PlyProperty& prop = el.properties[source_.slot_property[slots[u]]];
            const std::size_t where = at + i * stride + offset[u];
            vertex_value(i, slots[u], load_value(base + where, prop.type, big),
                         [&](const std::string& m) { fail_byte(where, m); });
          }
      }
      mesh_.positions.insert(mesh_.positions.end(), xyz, xyz + 3 * n);
      if (source_.slot_property[kNx] >= 0)
        mesh_.normals.insert(mesh_.normals.end(), normal, normal + 3 * n);
      if (source_.slot_property[kU] >= 0) mesh_.uvs.insert(mesh_.uvs.end(), uv, uv + 2 * n);
    }
  }

  static bool common_faces(const PlyElement& el) {
    return el.properties.size() == 1 && el.properties[0].is_list &&
           type_size(el.properties[0].count_type) == 1 && type_size(el.properties[0].type) == 4;
  }

  /// The common binary face element: only `list uchar int|uint vertex_indices`. The indices
  /// of many faces are decoded into a small buffer and appended at once; a face with an index
  /// out of range is read again index by index, which reports the first such index.
  void face_records(const PlyElement& el, std::size_t& at) {
    const auto* base = reinterpret_cast<const unsigned char*>(source_.bytes.data());
    const std::size_t size = source_.bytes.size();
    const bool big = source_.big_endian;
    const bool swap = big != kHostBigEndian;
    const bool is_signed = el.properties[0].type == PlyType::int32;
    constexpr std::size_t kBuffer = 4096;  // indices per append (a face has at most 255)
    std::vector<std::uint32_t> corners(kBuffer), offsets(kBuffer / 3);
    std::size_t corner_used = 0, offset_used = 0;
    // Each record is a count byte and 4 bytes a corner, so the bytes left bound the corners
    // (tightly when the faces end the file): the corner array never grows by copying.
    const std::size_t left = size > at + el.count ? size - at - el.count : 0;
    memory::reserve_huge(mesh_.corner_positions,
                         std::max(mesh_.corner_positions.capacity(), left / 4));
    const auto flush = [&] {
      mesh_.corner_positions.insert(mesh_.corner_positions.end(), corners.data(),
                                    corners.data() + corner_used);
      mesh_.face_offsets.insert(mesh_.face_offsets.end(), offsets.data(),
                                offsets.data() + offset_used);
      corner_used = offset_used = 0;
    };
    for (std::size_t i = 0; i < el.count; ++i) {
      if (at >= size)
        fail_byte(size, "file ends inside element face record " + std::to_string(i) + " (of " +
                            std::to_string(el.count) + ")");
      const std::size_t count_at = at;
      const unsigned n = base[at++];
      face_size_check(n, [&](const std::string& m) { fail_byte(count_at, m); });
      if (4 * n > size - at)
        fail_byte(count_at,
                  "list of " + std::to_string(n) + " items runs past the end of the file");
      if (corner_used + n > kBuffer || offset_used == offsets.size()) flush();
      bool out_of_range = false;
      for (unsigned q = 0; q < n; ++q) {
        std::uint32_t bits;
        std::memcpy(&bits, base + at + 4 * q, 4);
        if (swap) bits = __builtin_bswap32(bits);
        // A negative int becomes huge as an unsigned 64-bit number: out of range too.
        const auto index = is_signed ? static_cast<std::uint64_t>(static_cast<std::int64_t>(
                                           static_cast<std::int32_t>(bits)))
                                     : static_cast<std::uint64_t>(bits);
        out_of_range |= index >= vertex_count_;
        corners[corner_used + q] = bits;
      }
      if (WARPKIT_UNLIKELY(out_of_range)) {
        flush();
        for (unsigned q = 0; q < n; ++q) {
          const std::size_t where = at + 4 * q;
          const auto bits = static_cast<std::uint32_t>(load_bits(base + where, 4, big));
          face_index(is_signed ? static_cast<long long>(static_cast<std::int32_t>(bits))
                               : static_cast<long long>(bits),
                     [&](const std::string& m) { fail_byte(where, m); });  // throws
        }
      }
      at += 4 * n;
      corner_used += n;
      const std::size_t total = mesh_.corner_positions.size() + corner_used;
      if (total >= kNoIndex) fail_byte(count_at, "more than 4294967294 face corners");
      offsets[offset_used++] = static_cast<std::uint32_t>(total);
    }
    flush();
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
              fail_line(token_line_, "file ends inside element " + el.name + " record " +
                                         std::to_string(i) + " (of " + std::to_string(el.count) +
                                         ")");
          };
          const auto number = [&](PlyType type) {
            token();
            if (is_integer(type)) {
              long long v;
              if (!parse_int(b, e, v))
                fail("expected an integer, got " +
                     quoted(std::string_view(b, static_cast<std::size_t>(e - b))));
              return static_cast<double>(v);
            }
            double v;
            if (!parse_double(b, e, v))
              fail("expected a number, got " +
                   quoted(std::string_view(b, static_cast<std::size_t>(e - b))));
            // A float property holds a float, whatever digits the text has (as in binary files).
            if (type == PlyType::float32 && std::isfinite(v)) v = static_cast<float>(v);
            return v;
          };
          if (!prop.is_list) {
            const double v = number(prop.type);
            if (is_vertex) {
              if (pi == 0)
                source_.vertex_record[i] = static_cast<std::size_t>(b - source_.bytes.data());
              for (int s = 0; s < kSlotCount; ++s)
                if (source_.slot_property[s] == static_cast<int>(pi)) vertex_value(i, s, v, fail);
            }
            continue;
          }
          const double count = number(prop.count_type);
          if (is_vertex && pi == 0)
            source_.vertex_record[i] = static_cast<std::size_t>(b - source_.bytes.data());
          if (count < 0)
            fail("negative list length " + std::to_string(static_cast<long long>(count)));
          const bool indices = is_face && static_cast<int>(pi) == face_list_;
          if (indices) face_size_check(static_cast<long long>(count), fail);
          const auto n = static_cast<unsigned long long>(count);
          const std::size_t left =
              source_.bytes.size() - static_cast<std::size_t>(p_ - source_.bytes.data());
          if (n > left)
            fail("list of " + std::to_string(n) + " items runs past the end of the file");
          for (unsigned long long q = 0; q < n; ++q) {
            const double v = number(prop.type);
            if (indices) face_index(static_cast<long long>(v), fail);
          }
          if (indices) {
            if (mesh_.corner_positions.size() >= kNoIndex)
              fail("more than 4294967294 face corners");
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

}  // namespace

void parse_ply(Mesh& mesh, MeshSource& source) { PlyParser(mesh, source).run(); }

}  // namespace warpkit::mesh_io_detail
