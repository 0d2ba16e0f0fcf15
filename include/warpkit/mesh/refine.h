#pragma once
/// \file refine.h
/// Adaptive refinement of a polygon mesh for a warp: where the warp bends faster than the mesh is
/// fine, edges are split (crack-free) and faces subdivided, BEFORE the mesh is deformed, so that
/// the deformed mesh stays within a tolerance of the exactly warped surface. The rule, the
/// guarantee and its limits are in docs/refinement.md.

#include <cstddef>

#include "warpkit/core/run_options.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit {

class Warp;

struct RefineOptions {
  double tolerance = 0.0;  ///< TOL, model units (of the deformed space), > 0 and finite
  /// T: when > 0 (tolerance then left 0), TOL = T × the diagonal of the mesh's bounding box,
  /// a fraction (the CLI's --refine-rel).
  double relative_tolerance = 0.0;
  /// Rounds of splitting (each halves the edges it splits). When reached, refinement stops with
  /// the deviations left and the stats say so (depth_limited).
  int max_depth = 16;
  /// Most vertices refinement may add; beyond it refine_for_warp throws (the mesh unchanged).
  std::size_t max_added_vertices = 4'000'000;
  /// Progress ("refining", per round) and cancellation (Cancelled, the mesh unchanged).
  RunOptions run;
  /// Per-vertex scalar channels to carry along (a rig's VertexWeights, core/weight.h): each
  /// empty or one value per vertex; on success every non-empty one is extended to the refined
  /// mesh's vertices, interpolated linearly like the positions (unchanged on any error).
  std::vector<std::vector<double>>* vertex_values = nullptr;
};

struct RefineStats {
  double tolerance = 0.0;              ///< the TOL refined to, model units (refine_tolerance)
  std::size_t added_vertices = 0;      ///< new vertices, appended after the original ones
  std::size_t split_edges = 0;         ///< edges split at their midpoint (all rounds)
  std::size_t triangulated_faces = 0;  ///< original faces replaced by several faces
  std::size_t faces_before = 0, faces_after = 0;
  int rounds = 0;              ///< rounds of splitting that changed something
  bool depth_limited = false;  ///< stopped at max_depth with deviations above TOL left
  /// Largest measured deviation of the output, model units: over every output edge,
  /// |D((a+b)/2) − (D(a)+D(b))/2|, and over every fan triangle (0, k, k+1) of every output face,
  /// |D(preimage centroid) − centroid of the warped triangle|.
  double max_deviation = 0.0;
  double max_edge_deviation = 0.0;      ///< the edge part of max_deviation
  double max_centroid_deviation = 0.0;  ///< the triangle part of max_deviation
};

/// Refines the UNDEFORMED `mesh` for `warp` so that after deform_mesh(mesh, warp) the result is
/// within options.tolerance of the exactly warped surface, as measured at edge midpoints and
/// triangle centroids (RefineStats). In rounds, with one batched Warp::apply per round:
///  - an edge whose warped midpoint D((a+b)/2) is farther than TOL from (D(a)+D(b))/2 is split at
///    its midpoint; edges are keyed by their sorted vertex pair, so both faces of an edge split it
///    the same way (crack-free);
///  - a face with split sides is subdivided keeping its orientation: a triangle into 2, 3 or 4
///    triangles, a polygon whose every side is split into quads around its centre, any other
///    polygon into a triangle fan around its centre;
///  - a face one of whose fan triangles' warped centroid is farther than TOL from the warp of
///    its preimage centroid gets all its sides split;
///  - a polygon (4+ corners) whose warped corners lie farther than TOL from their plane is
///    fan-triangulated (corner 0, k, k+1);
///  - a face that needs none of this is left exactly as it was (a quad stays a quad).
/// New vertices are appended (the original ones keep their indices). Attributes are interpolated
/// at new vertices: positions and texture coordinates linearly, normals linearly then
/// renormalised (deform_mesh transforms them afterwards like the others); per-corner attributes
/// get new entries only where the corners of a side carry them. The faces are ordered by the
/// file face they came from, and Mesh::face_origin records it (so the writers put the new faces
/// where the old one was, keeping its group, material and smoothing group; refining a refined
/// mesh again keeps naming the file's faces). When nothing needs
/// refining the mesh is left untouched (face_origin stays empty).
/// \pre mesh indices valid (as read_mesh leaves them).
/// \throw std::invalid_argument and InputError as refine_tolerance, std::invalid_argument if
///        max_depth < 0; Error if the mesh has vertex colours (not held in memory, so they cannot
///        be interpolated) or if refinement would add more than options.max_added_vertices; in
///        every case the mesh is left unchanged.
/// \cite barr1984global (vertex-only deformation loses the surface where the warp bends).
RefineStats refine_for_warp(Mesh& mesh, const Warp& warp, const RefineOptions& options);

/// The TOL refine_for_warp refines `mesh` to: options.tolerance, or options.relative_tolerance
/// × the diagonal of the mesh's bounding box.
/// \throw std::invalid_argument unless exactly one of tolerance and relative_tolerance is given,
///        > 0 and finite; InputError (the mesh's source_name, or "<mesh>") when
///        relative_tolerance is given and the bounding box has zero size (no vertices, or all at
///        one point).
double refine_tolerance(const Mesh& mesh, const RefineOptions& options);

/// The deviation measure of RefineStats on `mesh` (undeformed) for `warp`, without refining:
/// fills max_deviation, max_edge_deviation and max_centroid_deviation only.
RefineStats measure_deviation(const Mesh& mesh, const Warp& warp);

}  // namespace warpkit
