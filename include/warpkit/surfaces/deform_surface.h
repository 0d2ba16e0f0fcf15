#pragma once
/// \file deform_surface.h
/// Deforming parametric (B-spline, Bézier, NURBS) surfaces by a warp D, three ways
/// (docs/representations.md):
///  - control: warp the control points. Cheap, a surface of the same kind, but not D∘S;
///  - exact: tessellate S and warp the samples: a triangle mesh whose vertices lie exactly on
///    D∘S (the polygon-mesh path);
///  - refit: warp dense samples of S and fit a surface of the same degrees to them by least
///    squares, halving every knot span until the fit is within a tolerance of D∘S.
/// Every mode can measure its deviation from the exactly warped surface D(S(u, v)) on a dense
/// grid of (u, v): a parametric distance |R(u, v) − D(S(u, v))| between points at the same
/// parameters, an upper bound of the geometric (closest-point) distance between the surfaces.
/// \cite barr1984global (normals by the cofactor matrix), \cite piegl1997nurbs (A2.2, §9.4).

#include <cstddef>
#include <optional>
#include <vector>

#include "warpkit/core/warp.h"
#include "warpkit/mesh/triangle_mesh.h"
#include "warpkit/surfaces/bspline_surface.h"

namespace warpkit {

/// How deform_surface represents the deformed surface.
enum class SurfaceMode {
  control,  ///< warp the control points (not the weighted ones): a surface of the same kind
  exact,    ///< tessellate, warp the vertices (normals by cof(J)): a triangle mesh on D∘S
  refit     ///< least-squares fit of warped samples, refining knots to a tolerance: a surface
};

struct SurfaceDeformOptions {
  SurfaceMode mode = SurfaceMode::control;
  int tessellation = 16;   ///< N ≥ 1: exact mode's quads per patch side (N×N per patch)
  double tolerance = 0.0;  ///< refit: largest deviation allowed, model units; 0: relative
  double relative_tolerance = 1e-4;  ///< refit, when tolerance = 0: fraction of the diagonal of the
                                     ///< bounding box of D(S) on the first check grid
  int fit_samples = 0;               ///< refit: least-squares samples per knot span and direction;
                                     ///< 0: 2·degree + 2 (≥ degree + 1 keeps the fit well posed)
  int check_samples = 16;            ///< refit: intervals per knot span and direction of the grid
                                     ///< on which the fitter measures its deviation
  std::size_t max_control_points = 40000;  ///< refit: never refine beyond this many control points
  bool measure_deviation = false;          ///< fill stats.max_deviation (one more dense warp)
  int deviation_samples = 64;              ///< stats grid: max(deviation_samples, 2N) intervals per
                               ///< patch side of the input surface (2N: every mesh edge's midpoint)
};

struct SurfaceDeformStats {
  double seconds = 0.0;            ///< wall time of the mode (warping, tessellating or fitting)
  double deviation_seconds = 0.0;  ///< wall time of measuring max_deviation
  /// max |R(u, v) − D(S(u, v))| over the stats grid, model units (R the result: the surface, or
  /// the mesh at the point with texture coordinates (u, v)); 0 unless measure_deviation.
  double max_deviation = 0.0;
  double diagonal = 0.0;                    ///< bounding-box diagonal of D(S) on the stats grid
  std::size_t grid_u = 0, grid_v = 0;       ///< stats grid points in u and v
  std::size_t control_points = 0;           ///< of the result surface (control, refit)
  std::size_t vertices = 0, triangles = 0;  ///< of the result mesh (exact)
  int refinements = 0;         ///< refit: rounds of knot refinement (each halves every span)
  double tolerance = 0.0;      ///< refit: the tolerance applied, model units
  double fit_deviation = 0.0;  ///< refit: the deviation on the fitter's own check grid
  bool tolerance_met = true;   ///< refit: false when max_control_points stopped refinement
};

struct SurfaceDeformResult {
  std::optional<Surface> surface;  ///< control and refit
  TriangleMesh mesh;               ///< exact (else empty)
  SurfaceDeformStats stats;
};

/// Deforms `surface` by `warp` in options.mode:
///  - control: Surface::with_points(D(P_ij)); weights, knots and type unchanged. For a rational
///    surface the Cartesian control points P_ij are warped, not w_ij·P_ij.
///  - exact: tessellate_warped(surface, warp, options.tessellation).
///  - refit: samples D(S(u, v)) at fit_samples points per knot span and direction (span
///    interiors); control points by least squares with the surface's degrees, knots and weights
///    (rational: the homogeneous points w_ij·P_ij fitted to W(u, v)·D(S(u, v)), W the weight
///    function, so the result has S's denominator). The tensor grid makes the problem separable:
///    P = B_u⁺ Q B_vᵀ⁺, two dense QR solves. While the deviation on the check grid exceeds the
///    tolerance, a knot is inserted in the middle of every knot span in u and v (weights by knot
///    insertion, The NURBS Book A5.1) and the fit repeated, unless that would exceed
///    max_control_points (stats.tolerance_met = false). A Bézier input stays a bezier_surface
///    while no knot is inserted, else becomes a bspline_surface.
/// With measure_deviation, stats.max_deviation is the parametric deviation from D∘S.
/// \pre the warp is defined on the surface (check with Warp::check_domain).
/// \throw std::invalid_argument on tessellation < 1, deviation_samples < 1, fit_samples < 0,
///        check_samples < 1, tolerance < 0 or relative_tolerance ≤ 0 (refit).
SurfaceDeformResult deform_surface(const Surface& surface, const Warp& warp,
                                   const SurfaceDeformOptions& options = {});

/// Parameters of a tessellation grid along one direction: each distinct knot span of the
/// domain [knots[degree], knots[count]] cut into `intervals` equal parts, span ends included
/// once (spans·intervals + 1 values, increasing). \pre intervals ≥ 1.
std::vector<double> span_grid(const std::vector<double>& knots, int degree, std::size_t count,
                              int intervals);

/// S(u, v) at every (u, v) of span_grid(…, intervals) in u and v, row a·(grid v count) + b.
/// \throw std::invalid_argument on intervals < 1.
PointMatrix sample_grid(const Surface& surface, int intervals);

/// The surface as a triangle mesh: vertices S(u, v) on span_grid(…, n) in u and v (vertex
/// index a·(grid v count) + b; shared along patch borders, so the mesh is crack-free), uvs
/// (u, v), unit normals Surface::normal (zero where degenerate), two triangles per grid cell,
/// counter-clockwise about S_u × S_v. \throw std::invalid_argument on n < 1.
TriangleMesh tessellate(const Surface& surface, int n);

/// The exactly warped tessellation: tessellate(surface, n) with every vertex moved to D(S(u, v))
/// and every normal to cof(J)·n / |cof(J)·n|, cof(J) = det(J)·J⁻ᵀ, J = ∂D/∂p at S(u, v)
/// (Barr 1984); a zero normal stays zero. Triangles as tessellate.
/// \throw std::invalid_argument on n < 1.
TriangleMesh tessellate_warped(const Surface& surface, const Warp& warp, int n);

/// max over the grid span_grid(…, intervals) of `reference` in u and v of
/// |result(u, v) − D(reference(u, v))|, model units. \pre result has reference's domain.
double parametric_deviation(const Surface& result, const Surface& reference, const Warp& warp,
                            int intervals);

}  // namespace warpkit
