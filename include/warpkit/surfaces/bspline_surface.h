#pragma once
/// \file bspline_surface.h
/// Tensor-product B-spline and NURBS surfaces, decomposed into rational Bézier patches for
/// evaluation, partial derivatives, normals and closest points. A Bézier surface is the
/// B-spline surface with one clamped patch. \cite piegl1997nurbs (A3.5, A4.4, eq. 4.20).

#include <array>
#include <cstddef>
#include <vector>

#include "warpkit/curves/bspline.h"

namespace warpkit {

/// The rig's surface types (`"type"` of a SURFACE).
enum class SurfaceType { bspline_surface, bezier_surface };

/// One rational Bézier patch on [u0, u1] × [v0, v1] of the surface parameters.
struct BezierPatch {
  double u0 = 0, u1 = 1, v0 = 0, v1 = 1;
  int degree_u = 0, degree_v = 0;
  /// (degree_u + 1)·(degree_v + 1) homogeneous points (w·x, w·y, w·z, w), index a·(degree_v + 1) +
  /// b.
  std::vector<std::array<double, 4>> control;
};

/// Point and derivatives of a patch at local (s, t) ∈ [0, 1]², with respect to the surface
/// parameters u, v: d[k][l] = ∂^(k+l) S / ∂u^k ∂v^l for k + l ≤ 2.
void patch_derivatives(const BezierPatch& patch, double s, double t, Vec3 d[3][3]);
/// Point of a patch at local (s, t).
Vec3 patch_point(const BezierPatch& patch, double s, double t);

class Surface {
 public:
  /// A B-spline surface with count_u × count_v control points (index i·count_v + j), degrees
  /// (degree_u, degree_v) in [1, max_spline_degree]; empty knots: clamped uniform on [0, 1];
  /// empty weights: polynomial. \throw InputError (file "<surface>", path = the field) as
  /// validate() in each direction, and on a point count other than count_u·count_v.
  static Surface bspline(int degree_u, int degree_v, std::size_t count_u, std::size_t count_v,
                         std::vector<Vec3> points, std::vector<double> knots_u = {},
                         std::vector<double> knots_v = {}, std::vector<double> weights = {});
  /// A Bézier surface of degrees (count_u − 1, count_v − 1).
  static Surface bezier(std::size_t count_u, std::size_t count_v, std::vector<Vec3> points,
                        std::vector<double> weights = {});

  SurfaceType type() const { return type_; }
  int degree_u() const { return degree_u_; }
  int degree_v() const { return degree_v_; }
  std::size_t count_u() const { return count_u_; }
  std::size_t count_v() const { return count_v_; }
  const std::vector<Vec3>& points() const { return points_; }
  const std::vector<double>& knots_u() const { return knots_u_; }
  const std::vector<double>& knots_v() const { return knots_v_; }
  const std::vector<double>& weights() const { return weights_; }
  const std::vector<BezierPatch>& patches() const { return patches_; }

  /// Index of the patch holding (u, v) (clamped to the domain).
  std::size_t patch_index(double u, double v) const;
  Vec3 point(double u, double v) const;
  /// d[k][l] = ∂^(k+l) S / ∂u^k ∂v^l at (u, v), k + l ≤ 2.
  void derivatives(double u, double v, Vec3 d[3][3]) const;
  /// unit(S_u × S_v); zero where the surface is degenerate (|S_u × S_v| ≤ 1e-14·scale²/area).
  Vec3 normal(double u, double v) const;
  /// The same surface through other points. \throw InputError when the count differs.
  Surface with_points(std::vector<Vec3> points) const;
  /// Diagonal of the control points' bounding box (1 when 0).
  double scale() const { return scale_; }

 private:
  Surface() = default;
  void build();
  SurfaceType type_ = SurfaceType::bspline_surface;
  int degree_u_ = 3, degree_v_ = 3;
  std::size_t count_u_ = 0, count_v_ = 0;
  std::vector<Vec3> points_;
  std::vector<double> knots_u_, knots_v_, weights_;
  std::vector<BezierPatch> patches_;
  std::vector<double> breaks_u_, breaks_v_;  ///< patch boundaries in u and v
  double scale_ = 1;
};

/// The unit normal of a patch at local (s, t), zero where degenerate (see Surface::normal).
Vec3 patch_normal(const BezierPatch& patch, double s, double t, double scale);

/// Checks that `deformed` can stand for `reference`: same type, size, degrees, knots, weights.
/// \throw InputError (file "<surface>") saying what differs.
void check_same_structure(const Surface& reference, const Surface& deformed);

}  // namespace warpkit
