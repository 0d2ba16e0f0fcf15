#pragma once
/// \file closest_point.h
/// The exact closest point of a curve to a query point: a bounding-volume hierarchy over the
/// curve's Bézier spans (control-point boxes contain each span: convex hull property, weights
/// > 0), searched nearest-first with the bound min(best + tie tolerance, max_distance); a span
/// is solved only where its chord's distance less the control points' deviation from it is
/// within the bound; on each span Schneider's method: the critical points of |C(t) − P|² are
/// the roots of (C(t) − P)·C'(t), a Bernstein polynomial of degree 2p − 1 (rational: Q·(Q'w − Qw')
/// with Q = w·(C − P), degree 3p − 1), isolated by Descartes' rule of signs on the Bernstein
/// coefficients and de Casteljau subdivision, refined by bracketed Newton; both span ends are
/// always candidates. \cite schneider1990nearest, \cite piegl1997nurbs §6.1.

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "warpkit/core/box_tree.h"
#include "warpkit/curves/curve.h"

namespace warpkit {

/// The closest point of a curve to a query point.
struct CurvePoint {
  double parameter = 0;  ///< u* (the smallest one among ties, see CurveTree::closest_point)
  std::size_t span = 0;  ///< index of the Bézier span holding u* (the later one at a span boundary)
  double local = 0;      ///< u* in the span's local parameter, [0, 1]
  Vec3 point = Vec3::Zero();  ///< C(u*)
  double distance = 0;        ///< |P − C(u*)|, model units
  bool corner = false;        ///< u* is a C⁰ corner (Curve::corner_before(span)); local = 0 then
  Vec3 incoming = Vec3::Zero();  ///< unit direction arriving at the point (= outgoing off corners)
  Vec3 outgoing = Vec3::Zero();  ///< unit direction leaving the point (Curve::direction)
};

/// Closest-point queries on one curve; thread-safe after construction (queries are const).
class CurveTree {
 public:
  /// Builds the span hierarchy of `curve` (a copy of the curve is kept).
  explicit CurveTree(Curve curve);

  const Curve& curve() const { return curve_; }

  /// The global minimum of |P − C(u)| over the domain, if it is ≤ max_distance; otherwise
  /// nothing (and almost no work: spans whose boxes lie farther are never opened).
  /// Ties: minima whose distances agree within 1e-12·curve().scale() resolve to the smallest
  /// parameter. Parameters are accurate to ~1e-12 of the span width.
  std::optional<CurvePoint> closest_point(
      const Vec3& p, double max_distance = std::numeric_limits<double>::infinity()) const;

  /// Whether closest_point(p, max_distance) finds nothing for every p in the box [lo, hi]
  /// (a sufficient test, for a group of points at once: the curve's box lies beyond reach).
  bool beyond(const Vec3& lo, const Vec3& hi, double max_distance) const {
    return boxes_.beyond(lo, hi, max_distance * max_distance);
  }

 private:
  /// A span's chord a + t·d, t ∈ [0, 1] (its end points), and a bound on the distance of any
  /// of its points from the chord (the farthest control point's, rounding included).
  struct Chord {
    Vec3 a, d;
    double deviation;
  };
  static double segment_distance(const Vec3& p, const Chord& c);
  void solve_span(const Vec3& p, std::size_t span, double max_distance, double& best_distance,
                  double& best_parameter, std::size_t& best_span, double& best_local) const;
  Curve curve_;
  BoxTree boxes_;  ///< over the spans' control-point boxes
  std::vector<Chord> chords_;  ///< per span: the lower bound tried before solving it
  double tie_ = 0;
};

}  // namespace warpkit
