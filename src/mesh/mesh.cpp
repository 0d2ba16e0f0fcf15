#include "warpkit/mesh/mesh.h"

#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "core/memory_advice.h"
#include "core/number_text.h"
#include "core/printable_text.h"
#include "warpkit/core/errors.h"
#include "warpkit/core/geometry.h"
#include "warpkit/core/rig.h"
#include "warpkit/core/warp.h"

namespace warpkit {
namespace {

bool same_bits(const Vec3& a, const Vec3& b) {
  return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0;
}

Vec3 load(const std::vector<double>& a, std::size_t i) {
  return Vec3(a[3 * i], a[3 * i + 1], a[3 * i + 2]);
}
void store(std::vector<double>& a, std::size_t i, const Vec3& v) {
  a[3 * i] = v.x();
  a[3 * i + 1] = v.y();
  a[3 * i + 2] = v.z();
}

/// Normals n ← cof(J)·n / |cof(J)·n| with J the Jacobian at each using vertex (mesh.h).
void transform_normals(Mesh& mesh, const std::vector<Mat3>& jacobians) {
  const std::size_t n = mesh.vertex_count();
  if (mesh.normal_binding == AttributeBinding::per_vertex) {
    for (std::size_t i = 0; i < mesh.normal_count() && i < n; ++i)
      store(mesh.normals, i, transform_normal(jacobians[i], load(mesh.normals, i)));
  } else {
    const std::size_t m = mesh.normal_count();
    const std::vector<double> original = mesh.normals;
    std::vector<std::uint32_t> owner(m, kNoIndex);  // vertex whose Jacobian gave normal k its value
    // Values a shared normal takes at other positions, each with the index it was split into.
    std::unordered_map<std::uint32_t, std::vector<std::pair<Vec3, std::uint32_t>>> splits;
    for (std::size_t c = 0; c < mesh.corner_normals.size(); ++c) {
      const std::uint32_t k = mesh.corner_normals[c];
      if (k == kNoIndex) continue;
      const std::uint32_t v = mesh.corner_positions[c];
      if (owner[k] == kNoIndex) {
        owner[k] = v;
        store(mesh.normals, k, transform_normal(jacobians[v], load(original, k)));
        continue;
      }
      if (owner[k] == v) continue;
      const Vec3 t = transform_normal(jacobians[v], load(original, k));
      if (same_bits(t, load(mesh.normals, k))) continue;
      auto& alternatives = splits[k];
      std::uint32_t index = kNoIndex;
      for (const auto& [value, split] : alternatives)
        if (same_bits(value, t)) index = split;
      if (index == kNoIndex) {
        index = static_cast<std::uint32_t>(mesh.normal_count());
        mesh.normals.insert(mesh.normals.end(), t.data(), t.data() + 3);
        alternatives.emplace_back(t, index);
      }
      mesh.corner_normals[c] = index;
    }
  }
}

/// Tangents (glTF TANGENT) t ← J·t / |J·t|, w kept: a tangent is a direction in the surface,
/// carried by J like any vector (mesh.h). Exactly the identity J keeps the bits; zero stays zero.
void transform_tangents(Mesh& mesh, const std::vector<Mat3>& jacobians) {
  for (std::size_t i = 0; 4 * i + 3 < mesh.tangents.size() && i < jacobians.size(); ++i) {
    const Vec3 t(mesh.tangents[4 * i], mesh.tangents[4 * i + 1], mesh.tangents[4 * i + 2]);
    if (jacobians[i] == Mat3::Identity()) continue;
    const Vec3 mapped = jacobians[i] * t;
    const double length = mapped.norm();
    const Vec3 unit = length > 0 && std::isfinite(length) ? Vec3(mapped / length) : Vec3::Zero();
    for (int k = 0; k < 3; ++k) mesh.tangents[4 * i + static_cast<std::size_t>(k)] = unit[k];
  }
}

bool has_normals(const Mesh& mesh) {
  return (mesh.normal_binding != AttributeBinding::none && !mesh.normals.empty()) ||
         !mesh.tangents.empty();
}

/// The normals and tangents of `mesh` carried by the Jacobians of its deform (none: unchanged).
void transform_attributes(Mesh& mesh, const std::vector<Mat3>& jacobians) {
  if (jacobians.empty()) return;
  if (mesh.normal_binding != AttributeBinding::none) transform_normals(mesh, jacobians);
  transform_tangents(mesh, jacobians);
}

}  // namespace

void deform_mesh(Mesh& mesh, const Warp& warp) {
  if (const auto* rig = dynamic_cast<const Rig*>(&warp)) {
    RigBinding binding = bind(
        *rig, points_view(static_cast<const double*>(mesh.positions.data()), mesh.vertex_count()));
    deform_mesh(mesh, *rig, binding);
    return;
  }
  const std::size_t n = mesh.vertex_count();
  if (n == 0) return;
  const ConstPointsView rest = points_view(static_cast<const double*>(mesh.positions.data()), n);
  PointMatrix moved(static_cast<Eigen::Index>(n), 3);
  std::vector<Mat3> jacobians(has_normals(mesh) ? n : 0);
  if (const auto* bound = dynamic_cast<const BoundDeformer*>(&warp)) {
    // One bind for positions and Jacobians.
    bound->deform(bound->bind(rest), PointsView(moved.data(), moved.rows(), 3),
                  jacobians.empty() ? nullptr : jacobians.data());
  } else {
    if (!jacobians.empty()) warp.jacobian(rest, jacobians.data());
    warp.apply(rest, PointsView(moved.data(), moved.rows(), 3));
  }
  transform_attributes(mesh, jacobians);
  std::copy(moved.data(), moved.data() + 3 * n, mesh.positions.data());
}

void deform_mesh(Mesh& mesh, const Rig& rig, RigBinding& binding, const RunOptions& run) {
  const std::size_t n = mesh.vertex_count();
  if (binding.point_count() != n)
    throw Error("deform_mesh: the binding is for " + std::to_string(binding.point_count()) +
                " points but the mesh has " + std::to_string(n) + " vertices");
  if (n == 0) return;
  std::vector<Mat3> jacobians(has_normals(mesh) ? n : 0);
  // Straight into the mesh's positions (no second copy of them): the binding's rest points are
  // those positions (the precondition), so a deform that fails or is cancelled half-way is
  // undone from them and the mesh is left as it was.
  try {
    deform(rig, binding, points_view(mesh.positions.data(), n),
           jacobians.empty() ? nullptr : jacobians.data(), run);
  } catch (...) {
    std::copy(binding.rest.data(), binding.rest.data() + 3 * n, mesh.positions.data());
    throw;
  }
  transform_attributes(mesh, jacobians);
}

void deform_mesh_once(Mesh& mesh, const Rig& rig, VertexWeights weights, const RunOptions& run) {
  const std::size_t n = mesh.vertex_count();
  if (n == 0) return;
  std::vector<Mat3> jacobians(has_normals(mesh) ? n : 0);
  deform_in_place(rig, points_view(mesh.positions.data(), n), std::move(weights),
                  jacobians.empty() ? nullptr : jacobians.data(), run);
  transform_attributes(mesh, jacobians);
}

MeshInfo mesh_info(const Mesh& mesh) {
  MeshInfo info;
  info.format = mesh.format;
  info.encoding = mesh.encoding;
  info.vertices = mesh.vertex_count();
  info.faces = mesh.face_count();
  info.corners = mesh.corner_count();
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    info.triangles += mesh.face_offsets[f + 1] - mesh.face_offsets[f] - 2;
  info.normals = mesh.normal_count();
  info.uvs = mesh.uv_count();
  info.colors = mesh.colored_vertices;
  info.face_colors = mesh.colored_faces;
  info.lines = mesh.lines;
  info.points = mesh.points;
  info.objects = mesh.objects.size();
  info.groups = mesh.groups.size();
  info.materials = mesh.materials.size();
  info.comments = mesh.comments.size();
  info.extra_data = mesh.extra_data;
  if (info.vertices > 0) {
    info.bbox_min = info.bbox_max = load(mesh.positions, 0);
    for (std::size_t i = 1; i < info.vertices; ++i) {
      const Vec3 p = load(mesh.positions, i);
      info.bbox_min = info.bbox_min.cwiseMin(p);
      info.bbox_max = info.bbox_max.cwiseMax(p);
    }
  }
  return info;
}

std::string describe(const MeshInfo& info) {
  static const char* const kFormats[] = {"OBJ", "PLY", "STL", "OFF"};
  std::string out = std::string("format: ") + kFormats[static_cast<int>(info.format)] + " (" +
                    info.encoding + ")\n";
  const auto line = [&](const char* name, std::size_t n) {
    out += std::string(name) + ": " + std::to_string(n) + "\n";
  };
  line("vertices", info.vertices);
  out += "faces: " + std::to_string(info.faces) + " (" + std::to_string(info.corners) +
         " corners, " + std::to_string(info.triangles) + " triangles)\n";
  line("normals", info.normals);
  line("texture coordinates", info.uvs);
  line("vertex colours", info.colors);
  line("face colours", info.face_colors);
  line("polylines", info.lines);
  line("points", info.points);
  line("objects", info.objects);
  line("groups", info.groups);
  line("materials", info.materials);
  line("comments", info.comments);
  for (const std::string& e : info.extra_data) out += "other data: " + printable_text(e) + "\n";
  if (info.vertices == 0) {
    out += "bounding box: none (no vertices)\n";
  } else {
    const auto vec = [&](const Vec3& v) {
      out += '[';
      for (int a = 0; a < 3; ++a) {
        if (a) out += ", ";
        append_number(out, v[a]);
      }
      out += ']';
    };
    out += "bounding box: ";
    vec(info.bbox_min);
    out += " .. ";
    vec(info.bbox_max);
    out += '\n';
  }
  return out;
}

TriangleMesh triangulate(const Mesh& mesh) { return triangulate(mesh, nullptr); }

TriangleMesh triangulate(const Mesh& mesh, std::vector<std::uint32_t>* position_of) {
  TriangleMesh tm;
  const std::size_t corners = mesh.corner_count();
  const auto every = [&](AttributeBinding b, const std::vector<std::uint32_t>& index,
                         std::size_t count_per_vertex) {
    if (b == AttributeBinding::per_vertex) return count_per_vertex == mesh.vertex_count();
    if (b != AttributeBinding::per_corner || index.size() != corners) return false;
    for (std::uint32_t i : index)
      if (i == kNoIndex) return false;
    return true;
  };
  const bool file_normals = every(mesh.normal_binding, mesh.corner_normals, mesh.normal_count());
  const bool uvs = every(mesh.uv_binding, mesh.corner_uvs, mesh.uv_count());
  const bool split = (file_normals && mesh.normal_binding == AttributeBinding::per_corner) ||
                     (uvs && mesh.uv_binding == AttributeBinding::per_corner);

  // Which TriangleMesh vertex each corner becomes, and which Mesh vertex/uv/normal each has.
  std::vector<std::uint32_t> corner_vertex(corners);
  std::vector<std::array<std::uint32_t, 3>> sources;  // (position, uv, normal) per new vertex
  if (!split) {
    for (std::size_t i = 0; i < mesh.vertex_count(); ++i) {
      const auto v = static_cast<std::uint32_t>(i);
      sources.push_back({v, v, v});
    }
    for (std::size_t c = 0; c < corners; ++c) corner_vertex[c] = mesh.corner_positions[c];
  } else {
    struct KeyHash {
      std::size_t operator()(const std::array<std::uint32_t, 3>& k) const {
        return (static_cast<std::size_t>(k[0]) * 0x9E3779B97F4A7C15ULL) ^
               (static_cast<std::size_t>(k[1]) * 0xC2B2AE3D27D4EB4FULL) ^
               (static_cast<std::size_t>(k[2]) * 0x165667B19E3779F9ULL);
      }
    };
    std::unordered_map<std::array<std::uint32_t, 3>, std::uint32_t, KeyHash> index;
    index.reserve(corners);
    for (std::size_t c = 0; c < corners; ++c) {
      const std::uint32_t v = mesh.corner_positions[c];
      const std::array<std::uint32_t, 3> key = {
          v, uvs ? (mesh.uv_binding == AttributeBinding::per_corner ? mesh.corner_uvs[c] : v) : 0,
          file_normals
              ? (mesh.normal_binding == AttributeBinding::per_corner ? mesh.corner_normals[c] : v)
              : 0};
      const auto [it, inserted] = index.emplace(key, static_cast<std::uint32_t>(sources.size()));
      if (inserted) sources.push_back(key);
      corner_vertex[c] = it->second;
    }
  }
  const std::size_t count = sources.size();
  if (position_of) {
    position_of->resize(count);
    for (std::size_t i = 0; i < count; ++i) (*position_of)[i] = sources[i][0];
  }
  tm.positions.resize(static_cast<Eigen::Index>(count), 3);
  for (std::size_t i = 0; i < count; ++i)
    tm.positions.row(static_cast<Eigen::Index>(i)) =
        load(mesh.positions, sources[i][0]).transpose();
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    for (std::uint32_t c = mesh.face_offsets[f] + 1; c + 1 < mesh.face_offsets[f + 1]; ++c)
      tm.triangles.push_back(
          {corner_vertex[mesh.face_offsets[f]], corner_vertex[c], corner_vertex[c + 1]});
  if (uvs) {
    tm.uvs.resize(static_cast<Eigen::Index>(count), 2);
    for (std::size_t i = 0; i < count; ++i)
      tm.uvs.row(static_cast<Eigen::Index>(i)) << mesh.uvs[2 * sources[i][1]],
          mesh.uvs[2 * sources[i][1] + 1];
  }
  tm.normals.resize(static_cast<Eigen::Index>(count), 3);
  if (file_normals) {
    for (std::size_t i = 0; i < count; ++i)
      tm.normals.row(static_cast<Eigen::Index>(i)) = load(mesh.normals, sources[i][2]).transpose();
  } else {
    // Area-weighted: Σ over a position's triangles of (b − a) × (c − a) (twice the area times
    // the unit normal), normalised.
    std::vector<Vec3> sum(mesh.vertex_count(), Vec3::Zero());
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
      const std::uint32_t a = mesh.corner_positions[mesh.face_offsets[f]];
      for (std::uint32_t c = mesh.face_offsets[f] + 1; c + 1 < mesh.face_offsets[f + 1]; ++c) {
        const std::uint32_t b = mesh.corner_positions[c], d = mesh.corner_positions[c + 1];
        const Vec3 pa = load(mesh.positions, a);
        const Vec3 w = (load(mesh.positions, b) - pa).cross(load(mesh.positions, d) - pa);
        sum[a] += w;
        sum[b] += w;
        sum[d] += w;
      }
    }
    for (std::size_t i = 0; i < count; ++i) {
      const Vec3& s = sum[sources[i][0]];
      const double length = s.norm();
      const Vec3 unit = (length > 0.0 && std::isfinite(length)) ? Vec3(s / length) : Vec3::Zero();
      tm.normals.row(static_cast<Eigen::Index>(i)) = unit.transpose();
    }
  }
  return tm;
}

Mesh mesh_from_triangles(const TriangleMesh& triangles) {
  Mesh mesh;
  const std::size_t n = triangles.vertex_count();
  mesh.positions.assign(triangles.positions.data(), triangles.positions.data() + 3 * n);
  const bool normals = triangles.normals.rows() > 0;
  const bool uvs = triangles.uvs.rows() > 0;
  if (normals && static_cast<std::size_t>(triangles.normals.rows()) != n)
    throw InputError::in_file("triangle mesh", std::to_string(triangles.normals.rows()) +
                                                   " normals for " + std::to_string(n) +
                                                   " vertices");
  if (uvs && static_cast<std::size_t>(triangles.uvs.rows()) != n)
    throw InputError::in_file("triangle mesh", std::to_string(triangles.uvs.rows()) +
                                                   " texture coordinates for " + std::to_string(n) +
                                                   " vertices");
  if (normals) {
    mesh.normals.assign(triangles.normals.data(), triangles.normals.data() + 3 * n);
    mesh.normal_binding = AttributeBinding::per_corner;
  }
  if (uvs) {
    mesh.uvs.assign(triangles.uvs.data(), triangles.uvs.data() + 2 * n);
    mesh.uv_binding = AttributeBinding::per_corner;
  }
  const std::size_t f = triangles.triangles.size();
  for (std::size_t t = 0; t < f; ++t)
    for (std::uint32_t v : triangles.triangles[t])
      if (v >= n)
        throw InputError::in_file("triangle mesh", "triangle " + std::to_string(t) + " index " +
                                                       std::to_string(v) + " out of range (" +
                                                       std::to_string(n) + " vertices)");
  if (f == 0) return mesh;
  // Sized once and advised as huge pages: growing by push_back touched twice the final memory
  // in 4-KiB faults (µs each on the machines measured; docs/performance.md "Sparse polygoniser").
  memory::reserve_huge(mesh.face_offsets, f + 1);
  memory::reserve_huge(mesh.corner_positions, 3 * f);
  for (std::size_t t = 0; t <= f; ++t)
    mesh.face_offsets.push_back(static_cast<std::uint32_t>(3 * t));
  for (const auto& tri : triangles.triangles)
    mesh.corner_positions.insert(mesh.corner_positions.end(), tri.begin(), tri.end());
  if (normals) mesh.corner_normals = mesh.corner_positions;
  if (uvs) mesh.corner_uvs = mesh.corner_positions;
  return mesh;
}

}  // namespace warpkit
