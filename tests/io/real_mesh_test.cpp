// A real scanned model: CGAL's elephant.off (2775 vertices, 5558 triangles; from Debian's
// libcgal-demo data archive). Lossless round trip, a bend through the whole pipeline, and
// refinement checked by invariants independent of the refiner.
#include <gtest/gtest.h>

#include <vector>

#include <algorithm>
#include <set>
#include <utility>

#include "support/cli.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/mesh/mesh.h"
#include "warpkit/mesh/refine.h"
#include "warpkit/warps/barr.h"

namespace warpkit {
namespace {

const std::string kElephant = std::string(WARPKIT_TEST_DATA) + "/elephant.off";

/// V − E + F over the faces: splitting edges and faces without cracks keeps it.
long euler_characteristic(const Mesh& mesh) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (std::size_t f = 0; f + 1 < mesh.face_offsets.size(); ++f) {
    const std::uint32_t b = mesh.face_offsets[f], e = mesh.face_offsets[f + 1];
    for (std::uint32_t c = b; c < e; ++c) {
      const std::uint32_t u = mesh.corner_positions[c], v = mesh.corner_positions[c + 1 == e ? b : c + 1];
      edges.insert({std::min(u, v), std::max(u, v)});
    }
  }
  return static_cast<long>(mesh.vertex_count()) - static_cast<long>(edges.size()) +
         static_cast<long>(mesh.face_count());
}

MapWarp<Bend> elephant_bend(const Mesh& mesh) {
  const MeshInfo info = mesh_info(mesh);
  Bend::Options o;
  o.axis = Axis::x;
  o.toward = Axis::y;
  o.origin = 0.5 * (info.bbox_min + info.bbox_max);
  const double half = 0.5 * (info.bbox_max.x() - info.bbox_min.x());
  o.range = {-half, half};
  const double half_y = 0.5 * (info.bbox_max.y() - info.bbox_min.y());
  // Up to 2.4 rad over the body, and k·|y| ≤ 0.8 on it: strongly bent, never folded.
  o.rate = std::min(1.2 / half, 0.8 / half_y);
  return MapWarp<Bend>(Bend(o));
}

TEST(RealMeshTest, elephant_round_trips_byte_for_byte) {
  const Mesh mesh = read_mesh(kElephant);
  EXPECT_EQ(mesh.vertex_count(), 2775u);
  EXPECT_EQ(mesh.face_count(), 5558u);
  EXPECT_EQ(serialize_mesh(mesh, MeshFormat::off), test::read_text(kElephant));
}

TEST(RealMeshTest, bent_elephant_vertices_are_the_warped_vertices) {
  const Mesh original = read_mesh(kElephant);
  Mesh mesh = original;
  const MapWarp<Bend> bend = elephant_bend(mesh);
  ASSERT_EQ(bend.check_domain(points_view(original.positions.data(), original.vertex_count())).folded, 0u);
  deform_mesh(mesh, bend);
  const Mesh back = parse_mesh(serialize_mesh(mesh, MeshFormat::off), MeshFormat::off, "bent.off");
  // The warp's batch apply (vectorised: within 1e-15 of the per-point formula, simd_test.cpp)
  // of the original vertices, written and read back exactly.
  std::vector<double> warped(original.positions.size());
  bend.apply(points_view(original.positions.data(), original.vertex_count()),
             points_view(warped.data(), original.vertex_count()));
  for (std::size_t i = 0; i < original.vertex_count(); ++i) {
    const Vec3 q(back.positions[3 * i], back.positions[3 * i + 1], back.positions[3 * i + 2]);
    EXPECT_EQ(q, Vec3(warped[3 * i], warped[3 * i + 1], warped[3 * i + 2]))
        << "vertex " << i;  // shortest round-trip digits: exact
  }
}

TEST(RealMeshTest, refined_bent_elephant_is_within_tolerance_and_crack_free) {
  Mesh mesh = read_mesh(kElephant);
  const long euler = euler_characteristic(mesh);
  const MapWarp<Bend> bend = elephant_bend(mesh);
  const MeshInfo info = mesh_info(mesh);
  const double tol = 1e-4 * (info.bbox_max - info.bbox_min).norm();
  RefineOptions options;
  options.tolerance = tol;
  const RefineStats stats = refine_for_warp(mesh, bend, options);
  EXPECT_GT(stats.added_vertices, 0u);
  EXPECT_EQ(euler_characteristic(mesh), euler) << "refinement changed the topology (a crack?)";
  // Independent measure: every triangle's warped centroid vs the warp of its centroid.
  const TriangleMesh t = triangulate(mesh);
  for (std::size_t f = 0; f < t.triangles.size(); ++f) {
    Vec3 centroid = Vec3::Zero(), warped = Vec3::Zero();
    for (std::uint32_t v : t.triangles[f]) {
      const Vec3 p = t.positions.row(v).transpose();
      centroid += p / 3;
      warped += bend.map().apply(p) / 3;
    }
    EXPECT_LE((bend.map().apply(centroid) - warped).norm(), tol * (1 + 1e-9)) << "triangle " << f;
  }
}

}  // namespace
}  // namespace warpkit
