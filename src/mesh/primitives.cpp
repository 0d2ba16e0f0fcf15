#include "warpkit/mesh/primitives.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

namespace warpkit {

namespace {

constexpr double kPi = 3.14159265358979323846;

using Triangle = std::array<std::uint32_t, 3>;

/// A right-handed frame whose third vector is `axis`: (e1, e2, e3) with e1 × e2 = e3.
struct AxisFrame {
  Vec3 e1, e2, e3;
};

AxisFrame axis_frame(Axis axis) {
  const int k = static_cast<int>(axis);
  AxisFrame f;
  f.e3 = Vec3::Unit(k);
  f.e1 = Vec3::Unit((k + 1) % 3);
  f.e2 = Vec3::Unit((k + 2) % 3);
  return f;
}

void require_positive(const char* function, const char* name, double value) {
  if (!(std::isfinite(value) && value > 0.0))
    throw std::invalid_argument(std::string(function) + ": " + name + " must be positive, got " +
                                std::to_string(value));
}

void require_at_least(const char* function, const char* name, int value, int least) {
  if (value < least)
    throw std::invalid_argument(std::string(function) + ": " + name + " must be at least " +
                                std::to_string(least) + ", got " + std::to_string(value));
}

std::uint32_t index(std::size_t i) { return static_cast<std::uint32_t>(i); }

}  // namespace

TriangleMesh uv_sphere(const SphereOptions& options) {
  require_positive("uv_sphere", "radius", options.radius);
  require_at_least("uv_sphere", "rings", options.rings, 2);
  require_at_least("uv_sphere", "segments", options.segments, 3);
  const AxisFrame f = axis_frame(options.axis);
  const int rings = options.rings, segments = options.segments;
  const std::size_t count = 2 + static_cast<std::size_t>(rings - 1) * segments;
  TriangleMesh mesh;
  mesh.positions.resize(static_cast<Eigen::Index>(count), 3);
  mesh.normals.resize(static_cast<Eigen::Index>(count), 3);
  mesh.uvs.resize(static_cast<Eigen::Index>(count), 2);

  // Vertex 0 is the north pole (+axis), then the parallels from north to south, then the south
  // pole.
  auto set = [&](std::size_t v, const Vec3& unit, double u, double w) {
    const auto row = static_cast<Eigen::Index>(v);
    mesh.normals.row(row) = unit.transpose();
    mesh.positions.row(row) = (options.center + options.radius * unit).transpose();
    mesh.uvs(row, 0) = u;
    mesh.uvs(row, 1) = w;
  };
  set(0, f.e3, 0.0, 0.0);
  for (int i = 1; i < rings; ++i) {
    const double theta = kPi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2.0 * kPi * j / segments;
      const Vec3 unit =
          std::sin(theta) * (std::cos(phi) * f.e1 + std::sin(phi) * f.e2) + std::cos(theta) * f.e3;
      set(1 + static_cast<std::size_t>(i - 1) * segments + j, unit, double(j) / segments,
          double(i) / rings);
    }
  }
  const std::size_t south = count - 1;
  set(south, -f.e3, 0.0, 1.0);

  auto ring_vertex = [&](int i, int j) {  // i in [1, rings − 1]
    return index(1 + static_cast<std::size_t>(i - 1) * segments +
                 static_cast<std::size_t>(j % segments));
  };
  mesh.triangles.reserve(2 * static_cast<std::size_t>(rings - 1) * segments);
  for (int j = 0; j < segments; ++j)
    mesh.triangles.push_back({0, ring_vertex(1, j), ring_vertex(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      // a b on parallel i, c d on parallel i + 1 (further south); (a, c, d) and (a, d, b) are
      // counter-clockwise seen from outside, since east × north is the outward normal.
      const std::uint32_t a = ring_vertex(i, j), b = ring_vertex(i, j + 1);
      const std::uint32_t c = ring_vertex(i + 1, j), d = ring_vertex(i + 1, j + 1);
      mesh.triangles.push_back({a, c, d});
      mesh.triangles.push_back({a, d, b});
    }
  }
  for (int j = 0; j < segments; ++j)
    mesh.triangles.push_back(
        {ring_vertex(rings - 1, j), index(south), ring_vertex(rings - 1, j + 1)});
  return mesh;
}

TriangleMesh box_grid(const BoxGridOptions& options) {
  const int cells[3] = {options.cells_x, options.cells_y, options.cells_z};
  const char* size_names[3] = {"size.x", "size.y", "size.z"};
  const char* cell_names[3] = {"cells_x", "cells_y", "cells_z"};
  for (int k = 0; k < 3; ++k) {
    require_positive("box_grid", size_names[k], options.size[k]);
    require_at_least("box_grid", cell_names[k], cells[k], 1);
  }
  // The surface vertices are the boundary nodes of the (cx+1)(cy+1)(cz+1) lattice; each gets its
  // id the first time a face uses it, so faces meeting at an edge share the edge's vertices.
  const std::size_t nx = cells[0] + 1, ny = cells[1] + 1, nz = cells[2] + 1;
  std::vector<std::int64_t> id(nx * ny * nz, -1);
  std::vector<Vec3> positions;
  const Vec3 corner = options.center - 0.5 * options.size;
  auto vertex = [&](int i, int j, int k) {
    std::int64_t& v = id[(static_cast<std::size_t>(k) * ny + j) * nx + i];
    if (v < 0) {
      v = static_cast<std::int64_t>(positions.size());
      const Vec3 t(double(i) / cells[0], double(j) / cells[1], double(k) / cells[2]);
      positions.push_back(corner + options.size.cwiseProduct(t));
    }
    return index(static_cast<std::size_t>(v));
  };

  TriangleMesh mesh;
  for (int k = 0; k < 3; ++k) {
    for (int side = 0; side < 2; ++side) {
      // The face normal to axis k at lattice coordinate 0 or cells[k]; its grid axes (a, b) are
      // ordered so that e_a × e_b is the outward normal (cyclic order for +e_k, swapped for −e_k).
      int a = (k + 1) % 3, b = (k + 2) % 3;
      if (side == 0) std::swap(a, b);
      for (int i = 0; i < cells[a]; ++i) {
        for (int j = 0; j < cells[b]; ++j) {
          auto node = [&](int di, int dj) {
            int c[3];
            c[k] = side == 0 ? 0 : cells[k];
            c[a] = i + di;
            c[b] = j + dj;
            return vertex(c[0], c[1], c[2]);
          };
          const std::uint32_t p00 = node(0, 0), p10 = node(1, 0), p11 = node(1, 1),
                              p01 = node(0, 1);
          mesh.triangles.push_back({p00, p10, p11});
          mesh.triangles.push_back({p00, p11, p01});
        }
      }
    }
  }
  mesh.positions.resize(static_cast<Eigen::Index>(positions.size()), 3);
  for (std::size_t v = 0; v < positions.size(); ++v)
    mesh.positions.row(static_cast<Eigen::Index>(v)) = positions[v].transpose();
  mesh.normals = vertex_normals(mesh);
  return mesh;
}

TriangleMesh cylinder(const CylinderOptions& options) {
  require_positive("cylinder", "radius", options.radius);
  require_positive("cylinder", "height", options.height);
  require_at_least("cylinder", "segments", options.segments, 3);
  require_at_least("cylinder", "stacks", options.stacks, 1);
  require_at_least("cylinder", "cap_rings", options.cap_rings, 1);
  const AxisFrame f = axis_frame(options.axis);
  const int segments = options.segments, stacks = options.stacks, cap_rings = options.cap_rings;

  std::vector<Vec3> positions;
  std::vector<Vec2> uvs;
  // A ring of `segments` vertices at axial fraction t in [0, 1] and radius fraction s in (0, 1].
  auto add_ring = [&](double t, double s) {
    const std::size_t first = positions.size();
    for (int j = 0; j < segments; ++j) {
      const double phi = 2.0 * kPi * j / segments;
      const Vec3 radial = std::cos(phi) * f.e1 + std::sin(phi) * f.e2;
      positions.push_back(options.center + (t - 0.5) * options.height * f.e3 +
                          s * options.radius * radial);
      uvs.emplace_back(double(j) / segments, t);
    }
    return first;
  };
  auto add_centre = [&](double t) {
    positions.push_back(options.center + (t - 0.5) * options.height * f.e3);
    uvs.emplace_back(0.0, t);
    return positions.size() - 1;
  };
  auto at = [&](std::size_t ring, int j) {
    return index(ring + static_cast<std::size_t>(j % segments));
  };

  TriangleMesh mesh;
  // Side: rings from the bottom (t = 0) to the top (t = 1); with east × up outward, the quad
  // a b (lower), c d (upper) splits into (a, b, d) and (a, d, c).
  std::vector<std::size_t> side(static_cast<std::size_t>(stacks) + 1);
  for (int k = 0; k <= stacks; ++k) side[k] = add_ring(double(k) / stacks, 1.0);
  for (int k = 0; k < stacks; ++k) {
    for (int j = 0; j < segments; ++j) {
      const std::uint32_t a = at(side[k], j), b = at(side[k], j + 1);
      const std::uint32_t c = at(side[k + 1], j), d = at(side[k + 1], j + 1);
      mesh.triangles.push_back({a, b, d});
      mesh.triangles.push_back({a, d, c});
    }
  }
  // Caps: concentric rings from the rim inwards, then the centre. Seen from outside the top cap
  // (+axis) the angle increases counter-clockwise; the bottom cap is its mirror, so its
  // triangles take the reverse order.
  for (int top = 0; top < 2; ++top) {
    const double t = top ? 1.0 : 0.0;
    std::size_t outer = side[top ? stacks : 0];
    for (int m = cap_rings - 1; m >= 1; --m) {
      const std::size_t inner = add_ring(t, double(m) / cap_rings);
      for (int j = 0; j < segments; ++j) {
        const std::uint32_t o0 = at(outer, j), o1 = at(outer, j + 1), i0 = at(inner, j),
                            i1 = at(inner, j + 1);
        if (top) {
          mesh.triangles.push_back({i0, o0, o1});
          mesh.triangles.push_back({i0, o1, i1});
        } else {
          mesh.triangles.push_back({i0, o1, o0});
          mesh.triangles.push_back({i0, i1, o1});
        }
      }
      outer = inner;
    }
    const std::uint32_t centre = index(add_centre(t));
    for (int j = 0; j < segments; ++j) {
      if (top)
        mesh.triangles.push_back({centre, at(outer, j), at(outer, j + 1)});
      else
        mesh.triangles.push_back({centre, at(outer, j + 1), at(outer, j)});
    }
  }

  mesh.positions.resize(static_cast<Eigen::Index>(positions.size()), 3);
  mesh.uvs.resize(static_cast<Eigen::Index>(positions.size()), 2);
  for (std::size_t v = 0; v < positions.size(); ++v) {
    mesh.positions.row(static_cast<Eigen::Index>(v)) = positions[v].transpose();
    mesh.uvs.row(static_cast<Eigen::Index>(v)) = uvs[v].transpose();
  }
  mesh.normals = vertex_normals(mesh);
  return mesh;
}

FaceNormals face_normals(const TriangleMesh& mesh) {
  const auto& p = mesh.positions;
  FaceNormals faces;
  faces.normals.resize(mesh.triangles.size());
  faces.angles.resize(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3 x[3] = {p.row(t[0]).transpose(), p.row(t[1]).transpose(), p.row(t[2]).transpose()};
    const Vec3 cross = (x[1] - x[0]).cross(x[2] - x[0]);
    const double twice_area = cross.norm();
    faces.normals[f] = twice_area > 0.0 ? Vec3(cross / twice_area) : Vec3::Zero();
    for (int c = 0; c < 3; ++c) {
      const Vec3 e1 = x[(c + 1) % 3] - x[c], e2 = x[(c + 2) % 3] - x[c];
      // Interior angle at corner c; atan2 stays accurate for angles near 0 and π.
      faces.angles[f][static_cast<std::size_t>(c)] = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
    }
  }
  return faces;
}

PointMatrix vertex_normals(const TriangleMesh& mesh) {
  const FaceNormals faces = face_normals(mesh);
  PointMatrix normals = PointMatrix::Zero(mesh.positions.rows(), 3);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Vec3& unit = faces.normals[f];
    if (unit == Vec3::Zero()) continue;  // degenerate: no direction to contribute
    for (std::size_t c = 0; c < 3; ++c)
      normals.row(mesh.triangles[f][c]) += faces.angles[f][c] * unit.transpose();
  }
  for (Eigen::Index v = 0; v < normals.rows(); ++v) {
    const double length = normals.row(v).norm();
    if (length > 0.0) normals.row(v) /= length;
  }
  return normals;
}

}  // namespace warpkit
