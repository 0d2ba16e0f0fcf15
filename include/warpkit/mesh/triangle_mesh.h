#pragma once
/// \file triangle_mesh.h
/// A plain indexed triangle mesh: what polygonisation and tessellation produce and what the
/// renderer draws. (Files with all their attributes go through warpkit::Mesh, mesh/mesh.h.)

#include <array>
#include <cstdint>
#include <vector>

#include "warpkit/core/types.h"

namespace warpkit {

struct TriangleMesh {
  PointMatrix positions;                               ///< V×3 vertex positions, model units
  PointMatrix normals;                                 ///< V×3 unit vertex normals, or 0 rows if none
  std::vector<std::array<std::uint32_t, 3>> triangles; ///< counter-clockwise seen from outside
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> uvs;  ///< V×2 texture coordinates, or 0 rows

  std::size_t vertex_count() const { return static_cast<std::size_t>(positions.rows()); }
};

/// Appends `part`'s vertices and triangles to `all` (its triangle indices shifted past `all`'s
/// vertices): several tessellated surfaces become one mesh. Normals and uvs are kept where both
/// meshes have one per vertex (an empty `all` has whatever `part` has) and dropped (0 rows)
/// otherwise.
void append(TriangleMesh& all, const TriangleMesh& part);

}  // namespace warpkit
