#pragma once
/// \file polygonize.h
/// Triangle meshes of implicit surfaces {x : f(x) = 0}, plain or warped (docs/implicit.md).
///
/// Method: marching tetrahedra on a regular cubic grid, every cube split into the same six
/// tetrahedra around its main diagonal (Freudenthal/Kuhn split, consistent across shared faces).
/// Unlike marching cubes there is no ambiguous case, so the mesh is crack-free, watertight and a
/// consistently oriented 2-manifold by construction wherever the surface lies inside the bounds:
/// every grid edge (of the 7 per sample: 3 axis, 3 face-diagonal, 1 cube-diagonal) that the
/// surface crosses carries exactly one shared vertex. Vertices are placed on their edge by the
/// Illinois method with a bisection safeguard until the bracket is shorter than
/// root_tolerance·cell, so |f(v)|/|∇f(v)| ≲ root_tolerance·cell. Normals are the normalised
/// field gradient. Sampling, root finding and triangle emission run in parallel over z-slabs.
///
/// Sparse evaluation (the default): blocks of the grid, coarse first, are skipped where the
/// field provably keeps one sign, |g(centre)| > L·half-diagonal with L a Lipschitz constant of
/// the field (Field::lipschitz) times, in field mode, one of the warp's inverse over the block
/// (warp_bounds.h); only the samples of the remaining narrow band are evaluated. The mesh is the
/// dense one: the same vertices in the same order and the same triangles. Where no bound is
/// known (a field or warp without one) every sample is evaluated (stats.sparse = false).

#include <cstddef>
#include <optional>

#include "warpkit/core/errors.h"
#include "warpkit/core/warp.h"
#include "warpkit/core/run_options.h"
#include "warpkit/implicit/field.h"
#include "warpkit/mesh/triangle_mesh.h"

namespace warpkit::implicit {

/// Which surface a warped polygonisation computes.
enum class PolygonizeMode {
  field,  ///< polygonise g = f∘D⁻¹ directly: the exactly warped surface (default)
  mesh    ///< polygonise f undeformed, then move vertices by D and normals by cof(J)
};

struct PolygonizeOptions {
  int resolution = 64;      ///< cells along the longest side of the bounds (used when cell == 0);
                            ///< automatic bounds add one margin cell on every side
  double cell = 0.0;        ///< cell edge length, model units; > 0 overrides resolution
  /// The box to grid, in the space being polygonised (deformed space in field mode, rest
  /// space in mesh mode). Unset: the field's bounds padded by `padding`, forward-warped by
  /// sampling in field mode (see polygonize()). A surface crossing given bounds is cut open.
  std::optional<Bounds> bounds;
  double padding = 0.05;    ///< automatic bounds: margin as a fraction of the box's longest side
  PolygonizeMode mode = PolygonizeMode::field;
  double root_tolerance = 1e-7;  ///< root finding stops when the bracket is below this × cell
  int max_root_iterations = 100; ///< root-finding steps per vertex before giving up
  long long max_samples = 512LL * 512 * 512;  ///< refuse grids with more samples than this
  /// Evaluate every grid sample (the oracle the sparse path is tested against); false: skip
  /// the blocks the Lipschitz bounds rule out, falling back to dense where none is known.
  bool dense = false;
  /// Measure stats.max_deviation, max_centroid_deviation and deviation_skipped (a gradient
  /// per vertex and per triangle); false leaves them 0 (the CLI measures them for --stats).
  bool measure_deviation = true;
  /// Progress ("sampling", "polygonising") and cancellation (Cancelled, nothing returned).
  RunOptions run;
};

struct PolygonizeStats {
  double seconds = 0.0;            ///< wall time of the polygonisation (with warping in mesh mode)
  double deviation_seconds = 0.0;  ///< wall time of measuring max_deviation
  Bounds bounds;                   ///< the box that was gridded
  double cell = 0.0;               ///< cell edge length used, model units
  int cells[3] = {0, 0, 0};        ///< grid cells along x, y, z
  std::size_t no_preimage = 0;     ///< grid samples where D⁻¹ does not exist (field mode): no
                                   ///< surface is made next to them. Counted over the samples
                                   ///< evaluated; the same count as dense, since a block is
                                   ///< skipped only where D⁻¹ provably exists throughout
  bool sparse = false;             ///< whether the sparse path ran (a bound was known)
  std::size_t evaluated_samples = 0;  ///< grid samples evaluated (all of them when dense)
  std::size_t tested_blocks = 0;      ///< block centres evaluated to decide what to skip
  std::size_t unconverged = 0;     ///< vertices whose root finding did not reach the tolerance
  std::size_t boundary_edges = 0;  ///< mesh edges with one triangle (0: closed)
  /// max over vertices v of |f(D⁻¹(v))| / |∇(f∘D⁻¹)(v)|: distance-like deviation of the output
  /// from the exactly warped surface, model units (vertices without preimage are skipped and
  /// counted in deviation_skipped).
  double max_deviation = 0.0;
  std::size_t deviation_skipped = 0;
  /// The same measure at triangle centroids: how far the flat faces stray from the exactly
  /// warped surface (chordal error; in mesh mode it grows where the warp stretches faces).
  double max_centroid_deviation = 0.0;
};

struct PolygonizeResult {
  TriangleMesh mesh;  ///< positions, unit normals, triangles counter-clockwise seen from outside
  PolygonizeStats stats;
};

/// Polygonises {x : f(x) = 0} (no warp) over options.bounds or the field's padded bounds.
/// options.mode is ignored. max_deviation is |f(v)|/|∇f(v)|.
/// \throw std::invalid_argument for bad options (resolution < 1, cell < 0, empty/infinite
///        bounds given, root_tolerance ≤ 0).
/// \throw warpkit::Error when the field is unbounded and no bounds are given, or the grid would
///        exceed max_samples.
PolygonizeResult polygonize(const Field& field, const PolygonizeOptions& options = {});

/// Polygonises the warped surface {x : f(D⁻¹(x)) = 0} (Wyvill & van Overveld 1997).
///  - field mode: grids g = f∘D⁻¹ (WarpedField). Automatic bounds: the rest bounds of f padded,
///    sampled on a 17×17×17 lattice, warped forward by D; the box of the images padded by
///    `padding` of its longest side and one cell. Samples without preimage are +∞ (outside):
///    tetrahedra touching them emit nothing (stats.no_preimage; the mesh has a hole there,
///    reported in boundary_edges, rather than an invented surface). Normals ∝ J⁻ᵀ∇f.
///  - mesh mode: polygonises f over the rest bounds, then v' = D(v), n' ∝ cof(J(v))·n; the
///    triangles keep their orientation (a folding warp, det J < 0, turns them inside out).
/// In both modes stats.max_deviation measures |f(D⁻¹(v))|/|∇g(v)| on the output vertices.
/// \throw as polygonize(field, options).
PolygonizeResult polygonize(const FieldPtr& field, const std::shared_ptr<const Warp>& warp,
                            const PolygonizeOptions& options = {});

/// Largest |g(v)|/|∇g(v)| over the mesh's vertices (model units), skipping vertices where g is
/// +∞ (counted in `skipped`) or ∇g = 0 (counted too). For g a WarpedField this is the
/// first-order distance of the vertices from the exactly warped surface.
double surface_deviation(const Field& g, const TriangleMesh& mesh, std::size_t* skipped = nullptr);

/// The same measure at the triangles' centroids (how far the flat faces are from the surface).
double centroid_deviation(const Field& g, const TriangleMesh& mesh, std::size_t* skipped = nullptr);

/// Number of mesh edges that belong to exactly one triangle (0 for a closed mesh).
std::size_t boundary_edge_count(const TriangleMesh& mesh);

}  // namespace warpkit::implicit
