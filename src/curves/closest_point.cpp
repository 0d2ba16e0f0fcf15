#include "warpkit/curves/closest_point.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "curves/bernstein.h"

namespace warpkit {

CurveTree::CurveTree(Curve curve) : curve_(std::move(curve)) {
  const std::vector<BezierSpan>& spans = curve_.spans();
  std::vector<Vec3> lo(spans.size()), hi(spans.size());
  for (std::size_t k = 0; k < spans.size(); ++k) {
    lo[k] = hi[k] = spans[k].point(0);
    for (int i = 1; i <= spans[k].degree; ++i) {
      lo[k] = lo[k].cwiseMin(spans[k].point(i));
      hi[k] = hi[k].cwiseMax(spans[k].point(i));
    }
  }
  boxes_ = BoxTree(lo, hi);
  tie_ = 1e-12 * curve_.scale();
  chords_.resize(spans.size());
  for (std::size_t k = 0; k < spans.size(); ++k) {
    Chord& c = chords_[k];
    c.a = spans[k].point(0);
    c.d = spans[k].point(spans[k].degree) - c.a;
    c.deviation = 0;
    for (int i = 1; i < spans[k].degree; ++i)
      c.deviation = std::max(c.deviation, segment_distance(spans[k].point(i), c));
    // Rounding of the distances it is compared with (1e-14 of the coordinates' size).
    c.deviation += 1e-14 * (c.a.norm() + c.d.norm() + c.deviation);
  }
}

double CurveTree::segment_distance(const Vec3& p, const Chord& c) {
  const double dd = c.d.squaredNorm();
  const double t = dd > 0 ? std::clamp((p - c.a).dot(c.d) / dd, 0.0, 1.0) : 0.0;
  return (p - (c.a + t * c.d)).norm();
}

void CurveTree::solve_span(const Vec3& p, std::size_t k, double max_distance, double& best_distance,
                           double& best_parameter, std::size_t& best_span,
                           double& best_local) const {
  // Lower bound first: every point of the span lies within `deviation` of its chord (the
  // control points do, and the set within a distance of a segment is convex: convex hull
  // property), so a span whose chord is farther than the bound plus that cannot hold a better
  // point and is not solved.
  const double bound = std::min(best_distance + tie_, max_distance);
  if (segment_distance(p, chords_[k]) - chords_[k].deviation > bound) return;
  const BezierSpan& span = curve_.spans()[k];
  const double tie = tie_;
  auto consider = [&](double t) {
    // The ends are control points (de Casteljau at 0 and 1 returns them, bit for bit).
    const Vec3 c = t == 0.0   ? span.point(0)
                   : t == 1.0 ? span.point(span.degree)
                              : bernstein::span_point(span, t);
    const double d = (c - p).norm();
    const double u = t >= 1.0 ? span.end : span.begin + t * (span.end - span.begin);
    if (d < best_distance - tie || (d <= best_distance + tie && u < best_parameter)) {
      best_distance = d;
      best_parameter = u;
      best_span = k;
      best_local = t;
    }
  };
  consider(0.0);
  consider(1.0);
  bernstein::critical_point_minima(span, p, consider);
}

std::optional<CurvePoint> CurveTree::closest_point(const Vec3& p, double max_distance) const {
  double best_distance = std::numeric_limits<double>::infinity();
  double best_parameter = best_distance, best_local = 0;
  std::size_t best_span = 0;
  auto bound2 = [&]() {
    const double b = std::min(best_distance + tie_, max_distance);
    return b * b;
  };
  boxes_.search(p, bound2, [&](std::size_t span) {
    solve_span(p, span, max_distance, best_distance, best_parameter, best_span, best_local);
  });
  if (!(best_distance <= max_distance)) return std::nullopt;

  const std::vector<BezierSpan>& spans = curve_.spans();
  CurvePoint r;
  r.distance = best_distance;
  r.parameter = best_parameter;
  r.span = best_span;
  r.local = best_local;
  // A span end is the next span's start (the closed curve's end is its start).
  if (r.local >= 1.0) {
    if (r.span + 1 < spans.size()) {
      ++r.span;
      r.local = 0;
      r.parameter = spans[r.span].begin;
    } else if (curve_.closed()) {
      r.span = 0;
      r.local = 0;
      r.parameter = spans[0].begin;
    }
  }
  r.point = bernstein::span_point(spans[r.span], r.local);
  r.corner = r.local == 0.0 && curve_.corner_before(r.span);
  r.outgoing = curve_.direction(r.parameter, Side::above);
  if (r.corner)
    r.incoming = r.span == 0 ? curve_.direction(curve_.end(), Side::below)
                             : curve_.direction(r.parameter, Side::below);
  else
    r.incoming = r.outgoing;
  return r;
}

}  // namespace warpkit
