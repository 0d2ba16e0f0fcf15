#pragma once
/// \file primitives.h
/// Built-in objects for the demo and the tests: a UV sphere, a subdivided box (a bar for Barr's
/// twist, taper and bend) and a subdivided capped cylinder. Every one is a closed, watertight
/// triangle mesh (each edge shared by exactly two triangles, consistently oriented, Euler
/// characteristic 2) with outward counter-clockwise triangles and unit vertex normals. They are
/// subdivided along their length because a warp moves vertices only: a twisted or bent bar
/// needs many vertices along its axis to look twisted or bent (\cite barr1984global).

#include <array>
#include <vector>

#include "warpkit/core/types.h"
#include "warpkit/mesh/triangle_mesh.h"

namespace warpkit {

struct SphereOptions {
  Vec3 center = Vec3::Zero();  ///< model units
  double radius = 1.0;         ///< model units
  int rings = 32;              ///< latitude bands between the poles, ≥ 2
  int segments = 64;           ///< longitude segments around the polar axis, ≥ 3
  Axis axis = Axis::z;         ///< polar axis
};

/// A UV sphere: two pole vertices on `axis` and rings−1 parallels of `segments` vertices.
/// Normals are exact, (p − center)/radius. UVs: u = longitude/2π in [0, 1), v = colatitude/π
/// in [0, 1]; the vertices are shared across the seam (watertight), so the triangles of the last
/// segment interpolate u from 1 − 1/segments back to 0 - do not texture across the seam.
/// \throw std::invalid_argument when radius ≤ 0 (or not finite), rings < 2 or segments < 3.
TriangleMesh uv_sphere(const SphereOptions& options);

struct BoxGridOptions {
  Vec3 center = Vec3::Zero();  ///< model units
  Vec3 size =
      Vec3(0.5, 0.5, 3.0);  ///< edge lengths along x, y, z, model units (default: a bar along z)
  int cells_x = 4, cells_y = 4, cells_z = 24;  ///< grid cells along each edge, ≥ 1
};

/// The surface of an axis-aligned box, each face a regular grid of cells split into two
/// triangles. Vertices on the box edges are shared by the faces that meet there, so the normals
/// there are angle-weighted averages (the shading rounds the edges over one cell, like a bevel).
/// No UVs.
/// \throw std::invalid_argument when a size is ≤ 0 (or not finite) or a cell count < 1.
TriangleMesh box_grid(const BoxGridOptions& options);

struct CylinderOptions {
  Vec3 center = Vec3::Zero();  ///< centre of the axis segment, model units
  double radius = 0.5;         ///< model units
  double height = 3.0;         ///< length along `axis`, model units
  Axis axis = Axis::z;
  int segments = 48;  ///< vertices around, ≥ 3
  int stacks = 24;    ///< bands along the axis, ≥ 1
  int cap_rings = 4;  ///< concentric bands on each cap, ≥ 1
};

/// A capped cylinder: the side subdivided into `stacks` bands (so a bend or taper along the axis
/// looks smooth), each cap a disc of `cap_rings` concentric bands around a centre vertex. Normals
/// are angle-weighted: radial on the side, axial on the caps, in between on the rims. UVs:
/// u = angle/2π on every vertex, v = position along the axis in [0, 1] (caps at 0 and 1).
/// \throw std::invalid_argument when radius or height ≤ 0 (or not finite), segments < 3,
/// stacks < 1 or cap_rings < 1.
TriangleMesh cylinder(const CylinderOptions& options);

/// Angle-weighted unit vertex normals of `mesh` (Thürmer & Wüthrich 1998), V×3; for recomputing
/// normals after a warp moved the positions, or for meshes read without normals. A vertex no
/// triangle uses, or whose triangles are all degenerate, gets the zero vector.
PointMatrix vertex_normals(const TriangleMesh& mesh);

/// What angle-weighted normals are made of, per triangle of a mesh.
struct FaceNormals {
  std::vector<Vec3> normals;                  ///< unit normal (zero for a degenerate triangle)
  std::vector<std::array<double, 3>> angles;  ///< interior angle at each corner, radians
};

/// Unit normals and corner angles of every triangle of `mesh`: vertex_normals sums
/// angle × normal over the triangles around a vertex (Thürmer & Wüthrich 1998); the renderer's
/// creased normals sum it over those that meet at no more than the crease angle.
/// \pre the triangle indices are < mesh.vertex_count().
FaceNormals face_normals(const TriangleMesh& mesh);

}  // namespace warpkit
