// Mesh file dispatch: format by extension, reading, and writing: the lossless rewrite of the
// source format, or a fresh file (with loss checks) for conversions. See docs/mesh-formats.md.
#include "warpkit/io/mesh_io.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/memory_advice.h"
#include "io/mesh_source.h"
#include "warpkit/io/atomic_file.h"
#include "warpkit/io/gltf.h"

namespace warpkit {
namespace mesh_io_detail {

void triangle_normal(const double* a, const double* b, const double* c, double* n) {
  const Vec3 pa(a[0], a[1], a[2]), pb(b[0], b[1], b[2]), pc(c[0], c[1], c[2]);
  const Vec3 cross = (pb - pa).cross(pc - pa);
  const double length = cross.norm();
  // A degenerate (or overflowing) triangle has no normal: write zero rather than NaN.
  const Vec3 unit = (length > 0.0 && std::isfinite(length)) ? Vec3(cross / length) : Vec3::Zero();
  n[0] = unit.x();
  n[1] = unit.y();
  n[2] = unit.z();
}

bool per_vertex_values(const Mesh& mesh, const std::vector<double>& values,
                       AttributeBinding binding, const std::vector<std::uint32_t>& corner_index,
                       int width, std::vector<double>& out) {
  const std::size_t n = mesh.vertex_count();
  if (binding == AttributeBinding::per_vertex) {
    out = values;
    return values.size() == width * n;
  }
  out.assign(width * n, 0.0);
  std::vector<std::uint8_t> set(n, 0);
  for (std::size_t c = 0; c < mesh.corner_count(); ++c) {
    const std::uint32_t v = mesh.corner_positions[c];
    const std::uint32_t a = corner_index[c];
    if (a == kNoIndex) return false;
    const double* src = &values[width * a];
    if (!set[v]) {
      std::copy(src, src + width, &out[width * v]);
      set[v] = 1;
    } else {
      for (int k = 0; k < width; ++k)
        if (!same_bits(out[width * v + k], src[k])) return false;
    }
  }
  return std::all_of(set.begin(), set.end(), [](std::uint8_t s) { return s != 0; });
}

void append_xyz(std::string& out, const double* v) {
  append_number(out, v[0]);
  out += ' ';
  append_number(out, v[1]);
  out += ' ';
  append_number(out, v[2]);
}

void append_face_list(std::string& out, const Mesh& m, std::size_t f) {
  append_unsigned(out, m.face_offsets[f + 1] - m.face_offsets[f]);
  for (std::uint32_t c = m.face_offsets[f]; c < m.face_offsets[f + 1]; ++c) {
    out += ' ';
    append_unsigned(out, m.corner_positions[c]);
  }
  out += '\n';
}

void append_face_lists(std::string& out, const Mesh& m) {
  for (std::size_t f = 0; f < m.face_count(); ++f) append_face_list(out, m, f);
}

namespace {

const char* upper_name(MeshFormat f) {
  switch (f) {
    case MeshFormat::obj:
      return "OBJ";
    case MeshFormat::ply:
      return "PLY";
    case MeshFormat::stl:
      return "STL";
    case MeshFormat::off:
      return "OFF";
    case MeshFormat::gltf:
      return "glTF";
  }
  return "?";
}

/// What writing `mesh` as a fresh `target` file would lose (empty: nothing).
std::vector<std::string> losses(const Mesh& mesh, MeshFormat target) {
  std::vector<std::string> lost;
  const bool obj = mesh.format == MeshFormat::obj;
  const auto add = [&](bool condition, const std::string& what) {
    if (condition) lost.push_back(what);
  };
  add(mesh.colored_vertices > 0, "vertex colours");
  add(mesh.colored_faces > 0, "face colours");
  add(mesh.lines > 0, "polylines (l)");
  add(mesh.points > 0, "point elements (p)");
  add(!mesh.objects.empty(), "objects (o)");
  add(!mesh.groups.empty(), "groups (g)");
  add(!mesh.materials.empty() || !mesh.material_libraries.empty(), "materials (usemtl, mtllib)");
  add(mesh.smoothing_statements > 0, "smoothing groups (s)");
  for (const std::string& e : mesh.extra_data) lost.push_back(e);
  const std::string uv_name = obj ? "texture coordinates (vt)" : "texture coordinates";
  const std::string normal_name = obj ? "normals (vn)" : "normals";
  std::vector<double> scratch;
  switch (target) {
    case MeshFormat::obj:
    case MeshFormat::gltf:  // vertices are split where corners differ (write_gltf_fresh)
      break;
    case MeshFormat::stl: {
      add(mesh.uv_binding != AttributeBinding::none, uv_name);
      add(mesh.normal_binding != AttributeBinding::none,
          normal_name + " (STL has only facet normals)");
      std::vector<std::uint8_t> used(mesh.vertex_count(), 0);
      for (std::uint32_t v : mesh.corner_positions) used[v] = 1;
      add(std::find(used.begin(), used.end(), 0) != used.end(), "vertices used by no face");
      break;
    }
    case MeshFormat::off:
      add(mesh.uv_binding != AttributeBinding::none, uv_name);
      add(mesh.normal_binding != AttributeBinding::none &&
              !per_vertex_values(mesh, mesh.normals, mesh.normal_binding, mesh.corner_normals, 3,
                                 scratch),
          "per-corner " + normal_name);
      break;
    case MeshFormat::ply:
      add(mesh.uv_binding != AttributeBinding::none &&
              !per_vertex_values(mesh, mesh.uvs, mesh.uv_binding, mesh.corner_uvs, 2, scratch),
          "per-corner " + uv_name);
      add(mesh.normal_binding != AttributeBinding::none &&
              !per_vertex_values(mesh, mesh.normals, mesh.normal_binding, mesh.corner_normals, 3,
                                 scratch),
          "per-corner " + normal_name);
      break;
  }
  return lost;
}

bool lossless_path(const Mesh& mesh, MeshFormat target) {
  if (!mesh.source || mesh.source->format != target) return false;
  const MeshSource& s = *mesh.source;
  if (!mesh.face_origin.empty()) {
    // A refined mesh (refine.h): OBJ, OFF and PLY put each face's pieces where it was; STL (and a
    // PLY with vertex properties refinement cannot interpolate) gets a fresh file (with the loss
    // checks).
    if (target == MeshFormat::stl || mesh.face_origin.size() != mesh.face_count()) return false;
    if (target == MeshFormat::ply && !ply_refinable(mesh)) return false;
    if (target == MeshFormat::off &&
        (mesh.colored_vertices > 0 || (mesh.normal_binding == AttributeBinding::per_vertex
                                           ? mesh.normals.size() != mesh.positions.size()
                                           : !mesh.normals.empty())))
      return false;
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
      if (mesh.face_origin[f] != (f == 0 ? 0 : mesh.face_origin[f - 1]) &&
          mesh.face_origin[f] != (f == 0 ? 0 : mesh.face_origin[f - 1] + 1))
        return false;  // every file face, in order, each with its pieces
    if (mesh.face_count() > 0 && mesh.face_origin.back() + 1 != s.face_count) return false;
    return mesh.positions.size() >= s.position_values && mesh.normals.size() >= s.normal_values &&
           mesh.uv_count() >= s.uv_count;
  }
  // OBJ may have gained split normals (appended, with the corners re-pointed to them).
  const bool normals_ok =
      target == MeshFormat::obj
          ? mesh.normals.size() == s.normal_values || (mesh.normals.size() > s.normal_values &&
                                                       mesh.corner_normals.size() == s.corner_count)
          : mesh.normals.size() == s.normal_values;
  return mesh.positions.size() == s.position_values && normals_ok &&
         mesh.face_count() == s.face_count && mesh.corner_count() == s.corner_count &&
         mesh.uv_count() == s.uv_count;
}

}  // namespace
}  // namespace mesh_io_detail

using namespace mesh_io_detail;

const char* format_name(MeshFormat format) {
  switch (format) {
    case MeshFormat::obj:
      return "obj";
    case MeshFormat::ply:
      return "ply";
    case MeshFormat::stl:
      return "stl";
    case MeshFormat::off:
      return "off";
    case MeshFormat::gltf:
      return "gltf";
  }
  return "?";
}

MeshFormat format_from_path(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  std::string ext;
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash))
    ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == "obj") return MeshFormat::obj;
  if (ext == "ply") return MeshFormat::ply;
  if (ext == "stl") return MeshFormat::stl;
  if (ext == "off") return MeshFormat::off;
  if (ext == "gltf" || ext == "glb") return MeshFormat::gltf;
  throw InputError::in_file(
      path, "unknown mesh format (the name must end in .obj, .ply, .stl, .off, .gltf or .glb)");
}

void mesh_io_detail::attach_source(Mesh& mesh, std::shared_ptr<MeshSource> source) {
  mesh.encoding = !source->binary      ? "ascii"
                  : source->big_endian ? "binary_big_endian"
                                       : "binary_little_endian";
  if (!source->binary) {  // the values as parsed, to tell which ones a warp changed
    memory::reserve_huge(source->positions, mesh.positions.size());
    source->positions = mesh.positions;
    source->normals = mesh.normals;
  }
  source->position_values = mesh.positions.size();
  source->normal_values = mesh.normals.size();
  source->face_count = mesh.face_count();
  source->corner_count = mesh.corner_count();
  source->uv_count = mesh.uv_count();
  mesh.source = std::move(source);
}

namespace {

Mesh parse_owned(std::string bytes, MeshFormat format, const std::string& source_name) {
  auto source = std::make_shared<MeshSource>();
  source->format = format;
  source->bytes = std::move(bytes);
  Mesh mesh;
  mesh.format = format;
  mesh.source_name = source_name;
  switch (format) {
    case MeshFormat::obj:
      parse_obj(mesh, *source);
      break;
    case MeshFormat::ply:
      parse_ply(mesh, *source);
      break;
    case MeshFormat::stl:
      parse_stl(mesh, *source);
      break;
    case MeshFormat::off:
      parse_off(mesh, *source);
      break;
    case MeshFormat::gltf:
      parse_gltf(mesh, *source);
      break;
  }
  mesh_io_detail::attach_source(mesh, std::move(source));
  return mesh;
}

}  // namespace

Mesh parse_mesh(std::string_view bytes, MeshFormat format, const std::string& source_name) {
  return parse_owned(std::string(bytes), format, source_name);
}

Mesh read_mesh(const std::string& path) {
  const MeshFormat format = format_from_path(path);
  return parse_owned(read_file(path), format, path);
}

namespace {

/// A file never gets NaN or infinity: a warp that produced one (outside its domain) is an error.
void check_finite(const Mesh& mesh) {
  const auto check = [&](const std::vector<double>& values, int width, const char* what) {
    for (std::size_t k = 0; k < values.size(); ++k)
      if (!std::isfinite(values[k])) {
        std::string text;
        append_number(text, values[k]);
        throw Error("cannot write " +
                    (mesh.source_name.empty() ? std::string("the mesh") : mesh.source_name) + ": " +
                    what + " " + std::to_string(k / width) + " is not finite (" + text + ")");
      }
  };
  check(mesh.positions, 3, "vertex");
  check(mesh.normals, 3, "normal");
  check(mesh.uvs, 2, "texture coordinate");
}

}  // namespace

namespace {

/// serialize_mesh into `sink` (check_finite done by the caller); `glb`: a glTF is written
/// binary (.glb), else as .gltf text. OBJ and PLY, lossless or fresh, stream their records
/// (Output); the others hand on one string.
void serialize(const Mesh& mesh, MeshFormat format, bool glb, const ByteSink& sink) {
  // OBJ and PLY, lossless or fresh, stream their records through one Output.
  const auto stream = [&](void (*write)(const Mesh&, Output&)) {
    Output out(sink);
    write(mesh, out);
    out.flush();
  };
  if (lossless_path(mesh, format)) {
    switch (format) {
      case MeshFormat::obj:
        return stream(write_obj_lossless);
      case MeshFormat::ply:
        return stream(write_ply_lossless);
      case MeshFormat::stl:
        return sink(write_stl_lossless(mesh));
      case MeshFormat::off:
        return sink(write_off_lossless(mesh));
      case MeshFormat::gltf:
        return sink(write_gltf_lossless(mesh, glb));
    }
  }
  const std::vector<std::string> lost = losses(mesh, format);
  if (!lost.empty()) {
    std::string message = std::string(upper_name(format)) + " cannot hold ";
    for (std::size_t i = 0; i < lost.size(); ++i) message += (i ? ", " : "") + lost[i];
    message += " of " + (mesh.source_name.empty() ? std::string("the mesh") : mesh.source_name);
    // Suggest the formats that can: the source's own, and any other that loses nothing.
    std::vector<std::string> can;
    for (MeshFormat f : {MeshFormat::obj, MeshFormat::ply, MeshFormat::off, MeshFormat::stl})
      if (f != format && ((mesh.source && mesh.source->format == f && lossless_path(mesh, f)) ||
                          losses(mesh, f).empty()))
        can.push_back(std::string(".") + format_name(f));
    if (!can.empty()) {
      message += "; write ";
      for (std::size_t i = 0; i < can.size(); ++i)
        message += (i == 0 ? "" : i + 1 == can.size() ? " or " : ", ") + can[i];
    }
    throw LossError(message);
  }
  switch (format) {
    case MeshFormat::obj:
      return stream(write_obj_fresh);
    case MeshFormat::ply:
      return stream(write_ply_fresh);
    case MeshFormat::stl:
      return sink(write_stl_fresh(mesh));
    case MeshFormat::off:
      return sink(write_off_fresh(mesh));
    case MeshFormat::gltf:
      return sink(write_gltf_fresh(mesh, glb));
  }
}

}  // namespace

void serialize_mesh(const Mesh& mesh, MeshFormat format, const ByteSink& sink) {
  // A glTF goes back into the container it came from; a fresh one is a .glb.
  const bool glb =
      !(mesh.source && mesh.source->format == MeshFormat::gltf) || mesh.source->binary;
  check_finite(mesh);
  serialize(mesh, format, glb, sink);
}

std::string serialize_mesh(const Mesh& mesh, MeshFormat format) {
  std::string bytes;
  bool first = true;
  serialize_mesh(mesh, format, [&](std::string_view piece) {
    if (first && mesh.source) bytes.reserve(mesh.source->bytes.size() + piece.size());
    first = false;
    bytes.append(piece);
  });
  return bytes;
}

void write_mesh(const Mesh& mesh, const std::string& path, const RunOptions& run) {
  const MeshFormat format = format_from_path(path);
  const bool glb = path.size() >= 4 && (path.compare(path.size() - 4, 4, ".glb") == 0 ||
                                        path.compare(path.size() - 4, 4, ".GLB") == 0);
  check_finite(mesh);  // before the file is made
  try {
    if (format == MeshFormat::obj || format == MeshFormat::ply) {
      // Streamed, lossless or fresh: the records go to the file as they are written (nothing is
      // renamed onto `path` unless all of them were), so no whole-file string is built; a
      // LossError comes before the first byte.
      write_file_atomically(
          path, [&](const ByteSink& sink) { serialize(mesh, format, glb, sink); }, run);
      return;
    }
    std::string bytes;
    serialize(mesh, format, glb, [&](std::string_view piece) { bytes.append(piece); });
    write_file_atomically(path, bytes, run);
  } catch (const LossError& e) {
    throw LossError(path + ": " + e.what());
  }
}

/// (io/gltf.h; here, not in gltf_format.cpp, so that builds without glTF have it too)
bool is_gltf_path(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return false;
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == "gltf" || ext == "glb";
}

}  // namespace warpkit
