#include "warpkit/curves/curve.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/number_text.h"
#include "curves/curve_errors.h"
#include "warpkit/core/errors.h"
#include "warpkit/core/geometry.h"

namespace warpkit {

namespace {

using curve_detail::fail;
using curve_detail::fail_at;

}  // namespace

const char* curve_type_name(CurveType type) {
  switch (type) {
    case CurveType::polyline:
      return "polyline";
    case CurveType::bezier:
      return "bezier";
    case CurveType::bspline:
      break;
  }
  return "bspline";
}

Curve Curve::polyline(std::vector<Vec3> points, bool closed) {
  if (points.size() < (closed ? 3u : 2u))
    fail(std::string("a ") + (closed ? "closed " : "") + "polyline needs at least " +
         (closed ? "3" : "2") + " points, got " + std::to_string(points.size()));
  Curve c;
  c.type_ = CurveType::polyline;
  c.closed_ = closed;
  c.points_ = std::move(points);
  c.spline_.degree = 1;
  c.build();
  return c;
}

Curve Curve::bezier(std::vector<Vec3> points, std::vector<double> weights) {
  if (points.size() < 2 || points.size() > static_cast<std::size_t>(max_spline_degree) + 1)
    fail("a bezier curve needs 2 to " + std::to_string(max_spline_degree + 1) +
         " points (degree 1 to " + std::to_string(max_spline_degree) + "), got " +
         std::to_string(points.size()));
  Curve c;
  c.type_ = CurveType::bezier;
  c.points_ = std::move(points);
  c.given_weights_ = std::move(weights);
  c.spline_.degree = static_cast<int>(c.points_.size()) - 1;
  c.build();
  return c;
}

Curve Curve::bspline(int degree, std::vector<Vec3> points, std::vector<double> knots,
                     std::vector<double> weights, bool closed) {
  if (closed && !knots.empty())
    fail_at("knots", "cannot be given for a closed curve (uniform periodic knots are used)");
  if (closed && points.size() < 3)
    fail("a closed curve needs at least 3 points, got " + std::to_string(points.size()));
  Curve c;
  c.type_ = CurveType::bspline;
  c.closed_ = closed;
  c.points_ = std::move(points);
  c.given_knots_ = std::move(knots);
  c.given_weights_ = std::move(weights);
  c.spline_.degree = degree;
  c.build();
  return c;
}

void Curve::build() {
  const int p = spline_.degree;
  if (p < 1 || p > max_spline_degree)
    fail("degree must be between 1 and " + std::to_string(max_spline_degree) + ", got " +
         std::to_string(p));
  const std::size_t n = points_.size();
  for (std::size_t i = 0; i < n; ++i)
    if (!points_[i].allFinite()) fail("points[" + std::to_string(i) + "] is not finite");
  if (!given_weights_.empty() && given_weights_.size() != n)
    fail_at("weights", "expected " + std::to_string(n) + " values (one per point), got " +
                           std::to_string(given_weights_.size()));
  spline_.points = points_;
  spline_.weights = given_weights_;
  if (closed_) {
    // Periodic: wrap the first p points (weights), uniform knots (i − p)/n, domain [0, 1].
    if (n < static_cast<std::size_t>(p) + 1 && type_ != CurveType::polyline)
      fail("a closed degree-" + std::to_string(p) + " curve needs at least " +
           std::to_string(p + 1) + " points, got " + std::to_string(n));
    for (int i = 0; i < p; ++i) {
      spline_.points.push_back(points_[static_cast<std::size_t>(i)]);
      if (!given_weights_.empty())
        spline_.weights.push_back(given_weights_[static_cast<std::size_t>(i)]);
    }
    const std::size_t count = spline_.points.size() + static_cast<std::size_t>(p) + 1;
    spline_.knots.resize(count);
    for (std::size_t i = 0; i < count; ++i)
      spline_.knots[i] = (static_cast<double>(i) - p) / static_cast<double>(n);
    if (type_ == CurveType::polyline)  // vertex i at u = i
      for (double& k : spline_.knots) k *= static_cast<double>(n);
  } else if (type_ == CurveType::polyline) {
    spline_.knots.assign(n + 2, 0.0);
    for (std::size_t i = 1; i + 1 < n + 2; ++i) spline_.knots[i] = static_cast<double>(i - 1);
    spline_.knots[n + 1] = static_cast<double>(n - 1);
  } else if (given_knots_.empty()) {
    if (n < static_cast<std::size_t>(p) + 1)
      fail("a degree-" + std::to_string(p) + " curve needs at least " + std::to_string(p + 1) +
           " points, got " + std::to_string(n));
    spline_.knots = clamped_uniform_knots(n, p);
  } else {
    spline_.knots = given_knots_;
  }
  validate(spline_);
  spans_ = bezier_spans(spline_);
  corners_.assign(spans_.size(), false);
  for (std::size_t k = 1; k < spans_.size(); ++k) {
    const double u = spans_[k].begin;
    const auto count = std::count(spline_.knots.begin(), spline_.knots.end(), u);
    corners_[k] = count >= p;
  }
  if (closed_ && p == 1) corners_[0] = true;
  scale_ = control_point_scale(points_);
}

std::size_t Curve::span_index(double u, Side side) const {
  const std::size_t last = spans_.size() - 1;
  if (side == Side::above) {
    if (u >= spans_[last].begin) return last;
    // Largest k with begin_k ≤ u.
    std::size_t lo = 0, hi = last;
    while (lo < hi) {
      const std::size_t mid = (lo + hi + 1) / 2;
      if (spans_[mid].begin <= u)
        lo = mid;
      else
        hi = mid - 1;
    }
    return lo;
  }
  if (u <= spans_[0].end) return 0;
  // Smallest k with end_k ≥ u.
  std::size_t lo = 0, hi = last;
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (spans_[mid].end >= u)
      hi = mid;
    else
      lo = mid + 1;
  }
  return lo;
}

namespace {
double local_parameter(const BezierSpan& s, double u) {
  return std::clamp((u - s.begin) / (s.end - s.begin), 0.0, 1.0);
}
}  // namespace

Vec3 Curve::point(double u) const {
  Vec3 d[1];
  derivatives(u, 0, d);
  return d[0];
}

Vec3 Curve::derivative(double u, Side side) const {
  const BezierSpan& s = spans_[span_index(u, side)];
  Vec3 point, der;
  bezier_point_derivative(s, local_parameter(s, u), point, der);
  return der;
}

void Curve::derivatives(double u, int order, Vec3* out, Side side) const {
  const BezierSpan& s = spans_[span_index(u, side)];
  bezier_derivatives(s, local_parameter(s, u), order, out);
}

Vec3 Curve::direction(double u, Side side) const {
  const std::size_t k = span_index(u, side);
  const BezierSpan& s = spans_[k];
  const int p = spline_.degree;
  Vec3 d[max_spline_degree + 1];
  const double h = s.end - s.begin;
  // The first derivative alone almost everywhere (bezier_derivatives computes each order
  // independently: the same bits as the full call below).
  bezier_derivatives(s, local_parameter(s, u), 1, d);
  if (d[1].norm() * h > 1e-12 * scale_) return d[1].normalized();
  bezier_derivatives(s, local_parameter(s, u), p, d);
  double hk = 1;
  for (int order = 1; order <= p; ++order) {
    hk *= h;
    // |C^(k)|·h^k is the size of the k-th derivative in the span's local parameter.
    if (d[order].norm() * hk > 1e-12 * scale_) {
      const double sign = (side == Side::below && order % 2 == 0) ? -1.0 : 1.0;
      return sign * d[order].normalized();
    }
  }
  return Vec3::Zero();
}

Curve Curve::with_points(std::vector<Vec3> points) const {
  if (points.size() != points_.size())
    fail("expected " + std::to_string(points_.size()) + " points, got " +
         std::to_string(points.size()));
  Curve c = *this;
  c.points_ = std::move(points);
  c.build();
  return c;
}

void check_same_structure(const Curve& r, const Curve& d) {
  if (r.type() != d.type())
    fail(std::string("deformed is a ") + curve_type_name(d.type()) + " but reference is a " +
         curve_type_name(r.type()));
  if (r.closed() != d.closed())
    fail(std::string("deformed is ") + (d.closed() ? "closed" : "open") + " but reference is " +
         (r.closed() ? "closed" : "open"));
  if (r.points().size() != d.points().size())
    fail("deformed has " + std::to_string(d.points().size()) + " points but reference has " +
         std::to_string(r.points().size()));
  if (r.degree() != d.degree())
    fail("deformed has degree " + std::to_string(d.degree()) + " but reference has degree " +
         std::to_string(r.degree()));
  const std::vector<double>& rk = r.spline().knots;
  const std::vector<double>& dk = d.spline().knots;
  for (std::size_t i = 0; i < rk.size(); ++i)
    if (rk[i] != dk[i])
      fail("deformed knots differ from reference knots at knots[" + std::to_string(i) +
           "]: " + number_text(dk[i]) + " vs " + number_text(rk[i]));
  if (r.spline().rational() != d.spline().rational())
    fail(std::string("deformed ") + (d.spline().rational() ? "has" : "has no") +
         " weights but reference " + (r.spline().rational() ? "has" : "has none"));
  for (std::size_t i = 0; i < r.spline().weights.size(); ++i)
    if (r.spline().weights[i] != d.spline().weights[i])
      fail("deformed weights differ from reference weights at weights[" + std::to_string(i) +
           "]: " + number_text(d.spline().weights[i]) + " vs " +
           number_text(r.spline().weights[i]));
}

}  // namespace warpkit
