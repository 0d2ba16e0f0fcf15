// PLY writing: the lossless rewrite of the source file (refined meshes too) and fresh files.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "io/ply_codec.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit::mesh_io_detail {
namespace {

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
  while (!(faces.properties[list].is_list && (faces.properties[list].name == "vertex_indices" ||
                                              faces.properties[list].name == "vertex_index")))
    ++list;
  std::vector<std::uint32_t> first(s.face_count + 1, 0);
  for (std::uint32_t origin : mesh.face_origin) ++first[origin + 1];
  for (std::size_t f = 0; f < s.face_count; ++f) first[f + 1] += first[f];
  const auto slot_value = [&](std::size_t i, int slot) {
    return slot <= kZ    ? mesh.positions[3 * i + slot]
           : slot <= kNz ? mesh.normals[3 * i + slot - kNx]
                         : mesh.uvs[2 * i + slot - kU];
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
      if (std::string_view(p, static_cast<std::size_t>(token_end(p, line.end) - p)) != "element")
        continue;
      const std::size_t k = element++;
      if (k != s.vertex_element && k != face_el) continue;
      static const int kCountToken[1] = {2};
      const std::string count[1] = {
          std::to_string(k == face_el ? mesh.face_count() : mesh.vertex_count())};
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
          const double old = s.binary
                                 ? load_value(reinterpret_cast<const unsigned char*>(bytes.data()) +
                                                  spans[pi].first,
                                              el.properties[pi].type, s.big_endian)
                                 : (slot <= kZ    ? s.positions[3 * i + slot]
                                    : slot <= kNz ? s.normals[3 * i + slot - kNx]
                                                  : 0.0);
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
                store_value(mesh, buffer.data(), el.properties[pi], s.big_endian,
                            slot_value(v, slot_of[pi]));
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
                store_value(mesh,
                            buffer.data() + type_size(prop.count_type) + c * type_size(prop.type),
                            prop, s.big_endian, mesh.corner_positions[mesh.face_offsets[g] + c]);
              out += buffer;
            } else {
              if (pi) out += ' ';
              out += std::to_string(corners);
              for (std::uint32_t c = 0; c < corners; ++c)
                out += ' ' + std::to_string(mesh.corner_positions[mesh.face_offsets[g] + c]);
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

bool ply_refinable(const Mesh& mesh) {
  const MeshSource& s = *mesh.source;
  const PlyElement& vertices = s.elements[s.vertex_element];
  if (vertices.properties.size() > 64 || mesh.colored_vertices > 0) return false;
  for (std::size_t pi = 0; pi < vertices.properties.size(); ++pi) {
    bool slot = false;
    for (int k = 0; k < kSlotCount; ++k) slot |= s.slot_property[k] == static_cast<int>(pi);
    if (!slot || vertices.properties[pi].is_list)
      return false;  // a property refinement cannot interpolate
  }
  const std::size_t n = mesh.vertex_count();
  if (mesh.normal_binding == AttributeBinding::per_vertex ? mesh.normals.size() != 3 * n
                                                          : !mesh.normals.empty())
    return false;
  if (mesh.uv_binding == AttributeBinding::per_vertex ? mesh.uvs.size() != 2 * n
                                                      : !mesh.uvs.empty())
    return false;
  for (const PlyElement& el : s.elements) {
    if (el.name != "face") continue;
    for (const PlyProperty& prop : el.properties)
      if (prop.is_list && (prop.name == "vertex_indices" || prop.name == "vertex_index")) {
        // The index type must hold the new vertex indices.
        const double largest = prop.type == PlyType::int8     ? 127
                               : prop.type == PlyType::uint8  ? 255
                               : prop.type == PlyType::int16  ? 32767
                               : prop.type == PlyType::uint16 ? 65535
                               : prop.type == PlyType::int32  ? 2147483647.0
                                                              : 4294967295.0;
        return n == 0 || static_cast<double>(n - 1) <= largest;
      }
    return false;
  }
  return false;
}

void write_ply_lossless(const Mesh& mesh, Output& out) {
  if (!mesh.face_origin.empty()) return out.append(write_ply_refined(mesh), 0, std::string::npos);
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
  if (s.binary && !variable) {
    // Whole records, a block at a time: the block's bytes copied from the source into a small
    // buffer, every position (and normal) column stored over them (encode_column), the buffer
    // handed on. An unchanged value stores the bits it was read from (a float property holds
    // the double of a float, which rounds back to that float; an integer one an integral value
    // in range), so the output is byte-identical where nothing moved, with no comparison.
    std::size_t fixed_offset[kSlotCount] = {};
    for (int slot = 0; slot < kSlotCount; ++slot) {
      const int pi = s.slot_property[slot];
      for (int q = 0; q < pi; ++q) fixed_offset[slot] += type_size(el.properties[q].type);
    }
    const std::size_t stride = s.vertex_stride;
    const std::size_t records = n * stride;
    out.append(s.bytes, 0, s.vertex_data_begin);
    out.flush();
    constexpr std::size_t kBlockBytes = 256 << 10;  // the buffer stays in L2
    const std::size_t per_block = std::max<std::size_t>(1, kBlockBytes / std::max<std::size_t>(stride, 1));
    std::string block;
    for (std::size_t first = 0; first < n; first += per_block) {
      const std::size_t count = std::min(per_block, n - first);
      block.assign(s.bytes, s.vertex_data_begin + first * stride, count * stride);
      for (int slot = kX; slot <= last_slot; ++slot) {
        const double* in = slot <= kZ ? &mesh.positions[3 * first + slot]
                                      : &mesh.normals[3 * first + slot - kNx];
        encode_column(mesh, el.properties[s.slot_property[slot]], s.big_endian, in, 3, count,
                      block.data(), stride, fixed_offset[slot]);
      }
      out.append(block.data(), block.size());
      out.flush();
    }
    out.append(s.bytes, s.vertex_data_begin + records, std::string::npos);
    return;
  }
  if (s.binary) {
    // Variable-size records (a list property among the vertex's): value by value; the
    // original values are decoded from the bytes themselves (no copy was kept).
    const auto* base = reinterpret_cast<const unsigned char*>(s.bytes.data());
    std::string copy;
    std::size_t offset[kSlotCount];
    for (std::size_t i = 0; i < n; ++i) {
      walk_binary_record(s, s.vertex_record[i], offset);
      int count = 0;
      for (int slot = kX; slot <= last_slot; ++slot) {
        const double old = load_value(base + offset[slot],
                                      el.properties[s.slot_property[slot]].type, s.big_endian);
        if (!same_bits(value(i, slot), old)) slots[count++] = slot;
      }
      if (!count) continue;
      if (copy.empty()) copy = s.bytes;
      for (int k = 0; k < count; ++k)
        store_value(mesh, &copy[offset[slots[k]]], el.properties[s.slot_property[slots[k]]],
                    s.big_endian, value(i, slots[k]));
    }
    return out.append(copy.empty() ? s.bytes : copy, 0, std::string::npos);
  }
  std::size_t cursor = 0;
  int fixed_token[kSlotCount];
  for (int slot = 0; slot < kSlotCount; ++slot) fixed_token[slot] = s.slot_property[slot];
  std::string text[6];
  int tokens[6];
  for (std::size_t i = 0; i < n; ++i) {
    const int count = changed_slots(i, slots);
    if (!count) continue;
    int token_of[kSlotCount];
    if (variable)
      walk_ascii_record(s, s.vertex_record[i], token_of);
    else
      std::copy(fixed_token, fixed_token + kSlotCount, token_of);
    // replace_tokens wants increasing token indices: order the changed slots by token.
    int order[6];
    for (int k = 0; k < count; ++k) order[k] = slots[k];
    for (int k = 1; k < count; ++k)  // insertion sort of at most 6
      for (int q = k; q > 0 && token_of[order[q]] < token_of[order[q - 1]]; --q)
        std::swap(order[q], order[q - 1]);
    for (int k = 0; k < count; ++k) {
      tokens[k] = token_of[order[k]];
      text[k] = value_text(mesh, el.properties[s.slot_property[order[k]]], value(i, order[k]));
    }
    cursor = replace_tokens(s.bytes, cursor, s.vertex_record[i], tokens, text, count, out);
    out.flush_if_full();
  }
  out.append(s.bytes, cursor, std::string::npos);
}

void write_ply_fresh(const Mesh& m, Output& output) {
  std::vector<double> normals, uvs;
  const bool has_normals =
      m.normal_binding != AttributeBinding::none &&
      per_vertex_values(m, m.normals, m.normal_binding, m.corner_normals, 3, normals);
  const bool has_uvs = m.uv_binding != AttributeBinding::none &&
                       per_vertex_values(m, m.uvs, m.uv_binding, m.corner_uvs, 2, uvs);
  std::uint32_t largest = 0;
  for (std::size_t f = 0; f < m.face_count(); ++f)
    largest = std::max(largest, m.face_offsets[f + 1] - m.face_offsets[f]);
  std::string& out = output.text();  // the header, then the records streamed
  out += "ply\nformat ascii 1.0\n";
  for (const std::string& c : m.comments) out += "comment " + c + "\n";
  out += "element vertex " + std::to_string(m.vertex_count()) + "\n";
  out += "property double x\nproperty double y\nproperty double z\n";
  if (has_normals) out += "property double nx\nproperty double ny\nproperty double nz\n";
  if (has_uvs) out += "property double u\nproperty double v\n";
  out += "element face " + std::to_string(m.face_count()) + "\n";
  out += largest > 255 ? "property list uint uint vertex_indices\n"
                       : "property list uchar uint vertex_indices\n";
  out += "end_header\n";
  write_records(m.vertex_count(), [&](std::size_t i, std::string& text) {
    append_xyz(text, &m.positions[3 * i]);
    if (has_normals) {
      text += ' ';
      append_xyz(text, &normals[3 * i]);
    }
    if (has_uvs) {
      text += ' ';
      append_number(text, uvs[2 * i]);
      text += ' ';
      append_number(text, uvs[2 * i + 1]);
    }
    text += '\n';
  }, output);
  write_records(m.face_count(), [&m](std::size_t f, std::string& text) {
    append_face_list(text, m, f);
  }, output);
}

}  // namespace warpkit::mesh_io_detail
