#include "warpkit/mesh/triangle_mesh.h"

namespace warpkit {

namespace {

/// Appends b's rows to a when both have one row per vertex; else leaves a with 0 rows.
template <typename Rows>
void append_rows(Rows& a, Eigen::Index a_vertices, const Rows& b, Eigen::Index b_vertices) {
  if (a.rows() != a_vertices || b.rows() != b_vertices) {
    a.resize(0, a.cols());
    return;
  }
  a.conservativeResize(a_vertices + b_vertices, a.cols());
  a.bottomRows(b_vertices) = b;
}

}  // namespace

void append(TriangleMesh& all, const TriangleMesh& part) {
  const Eigen::Index base = all.positions.rows(), n = part.positions.rows();
  append_rows(all.normals, base, part.normals, n);
  append_rows(all.uvs, base, part.uvs, n);
  all.positions.conservativeResize(base + n, 3);
  all.positions.bottomRows(n) = part.positions;
  for (const auto& t : part.triangles)
    all.triangles.push_back({t[0] + static_cast<std::uint32_t>(base),
                             t[1] + static_cast<std::uint32_t>(base),
                             t[2] + static_cast<std::uint32_t>(base)});
}

}  // namespace warpkit
