#include "warpkit/curves/closest_point.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "curves/bernstein.h"

namespace warpkit {

namespace {

double box_distance2(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  return d.squaredNorm();
}

}  // namespace

CurveTree::CurveTree(Curve curve) : curve_(std::move(curve)) {
  const std::vector<BezierSpan>& spans = curve_.spans();
  span_lo_.resize(spans.size());
  span_hi_.resize(spans.size());
  for (std::size_t k = 0; k < spans.size(); ++k) {
    Vec3 lo = spans[k].point(0), hi = lo;
    for (int i = 1; i <= spans[k].degree; ++i) {
      lo = lo.cwiseMin(spans[k].point(i));
      hi = hi.cwiseMax(spans[k].point(i));
    }
    span_lo_[k] = lo;
    span_hi_[k] = hi;
  }
  tie_ = 1e-12 * curve_.scale();
  std::vector<int> order(spans.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  nodes_.reserve(2 * spans.size());
  build(order, 0, static_cast<int>(order.size()));
}

int CurveTree::build(std::vector<int>& order, int first, int last) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Vec3 lo = span_lo_[static_cast<std::size_t>(order[static_cast<std::size_t>(first)])], hi = span_hi_[static_cast<std::size_t>(order[static_cast<std::size_t>(first)])];
  for (int i = first + 1; i < last; ++i) {
    lo = lo.cwiseMin(span_lo_[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])]);
    hi = hi.cwiseMax(span_hi_[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])]);
  }
  nodes_[static_cast<std::size_t>(index)].lo = lo;
  nodes_[static_cast<std::size_t>(index)].hi = hi;
  if (last - first == 1) {
    nodes_[static_cast<std::size_t>(index)].span = order[static_cast<std::size_t>(first)];
    return index;
  }
  // Median split of the span-box centres along the widest axis of the node box.
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int mid = (first + last) / 2;
  std::nth_element(order.begin() + first, order.begin() + mid, order.begin() + last, [&](int a, int b) {
    return span_lo_[static_cast<std::size_t>(a)][axis] + span_hi_[static_cast<std::size_t>(a)][axis] <
           span_lo_[static_cast<std::size_t>(b)][axis] + span_hi_[static_cast<std::size_t>(b)][axis];
  });
  const int left = build(order, first, mid);
  const int right = build(order, mid, last);
  nodes_[static_cast<std::size_t>(index)].left = left;
  nodes_[static_cast<std::size_t>(index)].right = right;
  return index;
}

void CurveTree::solve_span(const Vec3& p, std::size_t k, double& best_distance, double& best_parameter,
                           std::size_t& best_span, double& best_local) const {
  const BezierSpan& span = curve_.spans()[k];
  const double tie = tie_;
  auto consider = [&](double t) {
    const Vec3 c = bernstein::span_point(span, t);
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

CurvePoint CurveTree::closest_point_on_span(const Vec3& p, std::size_t span) const {
  double d = std::numeric_limits<double>::infinity(), u = d, t = 0;
  std::size_t k = span;
  solve_span(p, span, d, u, k, t);
  CurvePoint r;
  r.parameter = u;
  r.span = k;
  r.local = t;
  r.point = bernstein::span_point(curve_.spans()[k], t);
  r.distance = d;
  return r;
}

std::optional<CurvePoint> CurveTree::closest_point(const Vec3& p, double max_distance) const {
  double best_distance = std::numeric_limits<double>::infinity();
  double best_parameter = best_distance, best_local = 0;
  std::size_t best_span = 0;
  auto bound2 = [&]() {
    const double b = std::min(best_distance + tie_, max_distance);
    return b * b;
  };
  // Best-first: a binary heap of (squared box distance, node), nearest first.
  thread_local std::vector<std::pair<double, int>> heap;
  heap.clear();
  auto greater = [](const std::pair<double, int>& a, const std::pair<double, int>& b) { return a.first > b.first; };
  const double root = box_distance2(p, nodes_[0].lo, nodes_[0].hi);
  if (root <= max_distance * max_distance) heap.emplace_back(root, 0);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), greater);
    const auto [lb, index] = heap.back();
    heap.pop_back();
    if (lb > bound2()) break;
    const Node& node = nodes_[static_cast<std::size_t>(index)];
    if (node.span >= 0) {
      solve_span(p, static_cast<std::size_t>(node.span), best_distance, best_parameter, best_span, best_local);
      continue;
    }
    for (int child : {node.left, node.right}) {
      const Node& c = nodes_[static_cast<std::size_t>(child)];
      const double d2 = box_distance2(p, c.lo, c.hi);
      if (d2 <= bound2()) {
        heap.emplace_back(d2, child);
        std::push_heap(heap.begin(), heap.end(), greater);
      }
    }
  }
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
    r.incoming = r.span == 0 ? curve_.direction(curve_.end(), Side::below) : curve_.direction(r.parameter, Side::below);
  else
    r.incoming = r.outgoing;
  return r;
}

}  // namespace warpkit
