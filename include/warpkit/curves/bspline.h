#pragma once
/// \file bspline.h
/// B-spline and NURBS curves: validation, de Boor evaluation, Boehm knot insertion and the
/// decomposition into Bézier spans that evaluation, derivatives and closest points run on.
/// A Bézier curve is the B-spline with one clamped span (knots 0…0 1…1).
/// \cite piegl1997nurbs (The NURBS Book, A2.1, A4.1, A5.1).

#include <array>
#include <cstddef>
#include <vector>

#include "warpkit/core/types.h"

namespace warpkit {

/// Highest accepted degree. Higher degrees are numerically useless for modelling and would make
/// the Bernstein polynomials of the closest-point search (degree 3p−1) ill-conditioned.
constexpr int max_spline_degree = 15;

/// A non-uniform rational B-spline curve of degree p with n control points.
struct BSpline {
  int degree = 3;               ///< p, 1 ≤ p ≤ max_spline_degree
  std::vector<double> knots;    ///< n + p + 1 non-decreasing values; domain [knots[p], knots[n]]
  std::vector<Vec3> points;     ///< n ≥ p + 1 control points, model units
  std::vector<double> weights;  ///< empty (polynomial) or n weights > 0 (rational, NURBS)

  bool rational() const { return !weights.empty(); }
  double weight(std::size_t i) const { return weights.empty() ? 1.0 : weights[i]; }
  double domain_begin() const { return knots[static_cast<std::size_t>(degree)]; }
  double domain_end() const { return knots[points.size()]; }
};

/// Checks a spline's sizes, knots and weights.
/// \throw InputError (file "<curve>", no path) naming the offending field: degree outside
/// [1, max_spline_degree], fewer than p + 1 points, wrong knot count, decreasing knots, an
/// interior knot repeated more than p times (the curve would break apart), an empty domain,
/// non-finite values, weights of the wrong count or ≤ 0.
void validate(const BSpline& spline);

/// Clamped uniform knots on [0, 1] for `point_count` control points of degree `degree`.
/// \pre point_count ≥ degree + 1.
std::vector<double> clamped_uniform_knots(std::size_t point_count, int degree);

/// Index k of the knot span [knots[k], knots[k+1]) holding u, p ≤ k < n, with
/// knots[k] < knots[k+1]; u is clamped to the domain, and u = domain end gives the last span.
std::size_t find_knot_span(const BSpline& spline, double u);

/// find_knot_span on a bare knot vector (one direction of a surface): `knots` holds
/// count + degree + 1 non-decreasing values with a non-empty domain [knots[degree], knots[count]].
std::size_t find_knot_span(const std::vector<double>& knots, int degree, std::size_t count,
                           double u);

/// The degree + 1 B-spline basis functions that can be non-zero on knot span `span`,
/// N_{span−p+k, p}(u) in basis[k] for k = 0..p (The NURBS Book A2.2; they sum to 1).
/// \pre span from find_knot_span(knots, degree, count, u); basis holds degree + 1 values.
void basis_functions(const std::vector<double>& knots, int degree, std::size_t span, double u,
                     double* basis);

/// The curve point at u by de Boor's algorithm on homogeneous points (The NURBS Book A4.1);
/// u is clamped to the domain. The reference evaluation, independent of bezier_spans().
Vec3 de_boor(const BSpline& spline, double u);

/// The same curve with the knot u inserted `times` times (Boehm; The NURBS Book A5.1).
/// \pre u inside the domain, the resulting multiplicity ≤ degree + 1.
BSpline insert_knot(const BSpline& spline, double u, int times = 1);

/// One polynomial (or rational) piece of a spline: a Bézier curve on [begin, end] of the
/// spline's parameter, with homogeneous control points (w·x, w·y, w·z, w).
struct BezierSpan {
  double begin = 0;  ///< spline parameter at the span's start
  double end = 1;    ///< spline parameter at the span's end (> begin)
  int degree = 0;
  std::array<std::array<double, 4>, max_spline_degree + 1> control{};  ///< degree + 1 used

  Vec3 point(int i) const {
    return Vec3(control[i][0], control[i][1], control[i][2]) / control[i][3];
  }
  double weight(int i) const { return control[static_cast<std::size_t>(i)][3]; }
};

/// The Bézier spans of a spline, one per non-empty knot interval of the domain, in order.
/// Computed by blossoming (each Bézier point is the blossom at (begin^(p−i), end^i)), which
/// is knot insertion to full multiplicity without building the intermediate splines.
std::vector<BezierSpan> bezier_spans(const BSpline& spline);

/// Derivatives 0..order (order ≤ max_spline_degree) of the homogeneous Bézier curve with control
/// points control[0..degree] (w·x, w·y, w·z, w) at t ∈ [0, 1], with respect to u = t·length (so
/// length = 1 gives derivatives in t): forward differences, then de Casteljau on the differences
/// (The NURBS Book eq. 1.9, A1.5). out has order + 1 entries; orders above the degree are zero.
/// The one de Casteljau evaluation behind curve and surface derivatives.
void homogeneous_bezier_derivatives(const std::array<double, 4>* control, int degree, double t,
                                    int order, double length, std::array<double, 4>* out);

/// Derivatives 0..order (order ≤ max_spline_degree) of a Bézier span at local t ∈ [0,1], with
/// respect to the spline parameter u = begin + t·(end − begin); rational spans by the quotient rule
/// (The NURBS Book eq. 4.8). out has order + 1 entries.
void bezier_derivatives(const BezierSpan& span, double t, int order, Vec3* out);

/// Point and first derivative (with respect to u) of a span at local t: the fast path.
void bezier_point_derivative(const BezierSpan& span, double t, Vec3& point, Vec3& derivative);

}  // namespace warpkit
