#pragma once
/// \file closest_point.h
/// The closest point of a B-spline surface to a query point: a bounding-volume hierarchy over
/// the Bézier patches (control-point boxes contain each patch), searched nearest-first with the
/// bound min(best + tie tolerance, max_distance); inside a patch, branch and bound by de
/// Casteljau subdivision (sub-patches whose control boxes lie beyond the bound are dropped) down
/// to 1/8 × 1/8 cells, each polished by safeguarded Newton on |S − P|² (The NURBS Book §6.1)
/// and then by Newton on the stationarity condition (S − P)·S_u = (S − P)·S_v = 0 itself while
/// its residual decreases (the distance alone stops changing in floating point with the
/// parameters still ~1e-8 off); the surface's boundary curves are searched exactly as curves
/// (curves/closest_point.h), since a boundary minimum is not an orthogonal projection.
/// \cite piegl1997nurbs §6.1, \cite schneider1990nearest

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "warpkit/core/box_tree.h"
#include "warpkit/surfaces/bspline_surface.h"

namespace warpkit {

struct SurfacePoint {
  double u = 0, v = 0;              ///< surface parameters of the closest point
  std::size_t patch = 0;            ///< patch holding it
  double local_u = 0, local_v = 0;  ///< its local parameters in the patch, [0, 1]²
  Vec3 point = Vec3::Zero();        ///< S(u, v)
  double distance = 0;              ///< |P − S(u, v)|, model units
};

class SurfaceTree {
 public:
  explicit SurfaceTree(Surface surface);
  const Surface& surface() const { return surface_; }

  /// The minimum of |P − S(u, v)| if ≤ max_distance. Ties (distances within
  /// 1e-12·surface().scale()): smallest u, then smallest v — on a medial axis (P equidistant
  /// from several minima, e.g. the centre of a sphere) that is the minimum returned, and the
  /// closest point jumps there. An interior minimum is stationary to
  /// max(|(S − P)·Ŝ_u|, |(S − P)·Ŝ_v|) ≤ 1e-14·(|S − P| + surface().scale()); where it is well
  /// conditioned (|S − P| well below the radii of curvature) the parameters are accurate to
  /// ~1e-13 of the patch.
  std::optional<SurfacePoint> closest_point(
      const Vec3& p, double max_distance = std::numeric_limits<double>::infinity()) const;

 private:
  struct Best;
  void solve_patch(const Vec3& p, std::size_t patch, Best& best, double max_distance) const;
  Surface surface_;
  BoxTree boxes_;  ///< over the patches' control-point boxes
  /// The four boundary curves of each patch that lies on the surface's boundary (else empty):
  /// edge e = 0 (u = u0), 1 (u = u1), 2 (v = v0), 3 (v = v1).
  std::vector<std::array<std::vector<BezierSpan>, 4>> edges_;
  double tie_ = 0;
};

}  // namespace warpkit
