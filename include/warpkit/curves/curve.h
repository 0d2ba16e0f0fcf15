#pragma once
/// \file curve.h
/// The curves a wire is made of: polylines, Bézier curves and (rational) B-splines, open or
/// closed, all held as one B-spline and its Bézier spans. Parameters: a polyline's vertex i sits
/// at u = i; Bézier curves and B-splines with default knots run over [0, 1].

#include <cstddef>
#include <vector>

#include "warpkit/curves/bspline.h"

namespace warpkit {

/// The rig's curve types (`"type"` of a CURVE).
enum class CurveType { polyline, bezier, bspline };

/// Which one-sided limit to take at a parameter where the curve may have a corner.
enum class Side { below, above };  ///< u → u₀⁻ or u → u₀⁺

class Curve {
 public:
  /// Straight segments through `points` (≥ 2; ≥ 3 when closed, the last joined to the first).
  /// \throw InputError (file "<curve>") on too few or non-finite points.
  static Curve polyline(std::vector<Vec3> points, bool closed = false);
  /// A Bézier curve of degree points − 1 (2 ≤ points ≤ max_spline_degree + 1), rational when
  /// weights are given (one > 0 per point). \throw InputError as validate() (bspline.h).
  static Curve bezier(std::vector<Vec3> points, std::vector<double> weights = {});
  /// A B-spline of `degree`; `knots` empty means clamped uniform on [0, 1]; `weights` empty
  /// means polynomial. Closed: uniform periodic knots over [0, 1] with the first `degree`
  /// points wrapped (then `knots` must be empty), C^(degree−1) at the seam.
  /// \throw InputError as validate() (bspline.h), and for knots given with closed = true.
  static Curve bspline(int degree, std::vector<Vec3> points, std::vector<double> knots = {},
                       std::vector<double> weights = {}, bool closed = false);

  CurveType type() const { return type_; }
  bool closed() const { return closed_; }
  int degree() const { return spline_.degree; }
  /// The points as given (a closed curve's wrapped copies excluded).
  const std::vector<Vec3>& points() const { return points_; }
  /// The knots and weights as given to bspline()/bezier() (empty: the defaults).
  const std::vector<double>& given_knots() const { return given_knots_; }
  const std::vector<double>& given_weights() const { return given_weights_; }
  /// The B-spline the curve is evaluated as (wrapped control points for closed curves).
  const std::vector<BezierSpan>& spans() const { return spans_; }
  const BSpline& spline() const { return spline_; }
  double begin() const { return spans_.front().begin; }
  double end() const { return spans_.back().end; }

  /// Index of the span holding u (clamped to the domain); at a span boundary, the span after it
  /// (Side::above) or before it (Side::below).
  std::size_t span_index(double u, Side side = Side::above) const;
  Vec3 point(double u) const;
  /// dC/du, the one-sided limit at span boundaries.
  Vec3 derivative(double u, Side side = Side::above) const;
  /// Derivatives 0..order (order ≤ max_spline_degree) at u into out[0..order].
  void derivatives(double u, int order, Vec3* out, Side side = Side::above) const;
  /// The unit tangent direction as the one-sided limit of C'/|C'|. Where C' vanishes
  /// (coincident control points) the limit is the direction of the first non-vanishing higher
  /// derivative C^(k), times (−1)^(k−1) from below; zero when every derivative vanishes.
  Vec3 direction(double u, Side side = Side::above) const;
  /// True when the curve has a C⁰ corner where span `span` begins: an interior polyline vertex,
  /// a knot of multiplicity ≥ degree, or (span 0) the seam of a closed degree-1 curve.
  bool corner_before(std::size_t span) const { return corners_[span]; }
  /// The same curve (type, degree, knots, weights, closed) through other points.
  /// \throw InputError when the point count differs.
  Curve with_points(std::vector<Vec3> points) const;
  /// Diagonal of the control points' bounding box (1 when it is 0): the length scale of
  /// tolerances such as the closest-point tie rule.
  double scale() const { return scale_; }

 private:
  Curve() = default;
  void build();
  CurveType type_ = CurveType::bspline;
  bool closed_ = false;
  std::vector<Vec3> points_;
  std::vector<double> given_knots_, given_weights_;
  BSpline spline_;
  std::vector<BezierSpan> spans_;
  std::vector<bool> corners_;
  double scale_ = 1;
};

/// Checks that `deformed` can stand for `reference` in a wire: same type, closedness, point
/// count, degree, knots and weights; only the points may differ.
/// \throw InputError (file "<curve>") saying what differs, e.g.
/// `deformed has 5 points but reference has 6`.
void check_same_structure(const Curve& reference, const Curve& deformed);

/// The rig name of a curve type: "polyline", "bezier", "bspline".
const char* curve_type_name(CurveType type);

}  // namespace warpkit
