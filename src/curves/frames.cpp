#include "warpkit/curves/frames.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/number_text.h"
#include "warpkit/core/errors.h"

namespace warpkit {

namespace {

// Gauss–Kronrod 7/15 on [−1, 1] (QUADPACK qk15): Kronrod nodes ±xk[i], xk[7] = 0; the Gauss
// nodes are the odd-indexed Kronrod nodes.
constexpr std::array<double, 8> xk = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
constexpr std::array<double, 8> wk = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr std::array<double, 4> wg = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

double speed(const BezierSpan& s, double u) {
  Vec3 p, d;
  bezier_point_derivative(s, std::clamp((u - s.begin) / (s.end - s.begin), 0.0, 1.0), p, d);
  return d.norm();
}

/// ∫_a^b |C'| by Kronrod 15, and |Kronrod − Gauss 7| as its error estimate.
double gauss_kronrod(const BezierSpan& s, double a, double b, double* error) {
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  double kronrod = wk[7] * speed(s, mid), gauss = wg[3] * speed(s, mid);
  for (int i = 0; i < 7; ++i) {
    const double f = speed(s, mid - half * xk[i]) + speed(s, mid + half * xk[i]);
    kronrod += wk[i] * f;
    if (i % 2 == 1) gauss += wg[i / 2] * f;
  }
  if (error) *error = std::fabs(kronrod - gauss) * half;
  return kronrod * half;
}

/// ∫_a^b |C'| by Gauss 7 (the Kronrod rule's embedded Gauss nodes xk[1], xk[3], xk[5], 0).
double gauss7(const BezierSpan& s, double a, double b) {
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  double gauss = wg[3] * speed(s, mid);
  for (int i = 1; i < 7; i += 2)
    gauss += wg[i / 2] * (speed(s, mid - half * xk[i]) + speed(s, mid + half * xk[i]));
  return gauss * half;
}

// The quadrature's target: 1e-13 of the length estimate, so the error estimate (which
// overstates the true error of a smooth integrand by orders of magnitude) keeps s(u) well inside
// the promised 1e-10·L.
constexpr double arc_tolerance = 1e-13;
// Intervals narrower than this fraction of their span are accepted as they are (a cusp of |C'|
// where the estimate converges slowly).
constexpr double narrowest_interval = 1e-12;

}  // namespace

ArcLength::ArcLength(Curve curve) : curve_(std::move(curve)) {
  // The control polygon's length bounds a polynomial curve's length: the absolute tolerance's
  // scale (rational curves: the same order of magnitude).
  double polygon = 0;
  const std::vector<Vec3>& pts = curve_.spline().points;
  for (std::size_t i = 1; i < pts.size(); ++i) polygon += (pts[i] - pts[i - 1]).norm();
  const double domain = curve_.end() - curve_.begin();
  const double tolerance = arc_tolerance * std::max(polygon, 1e-300);
  double s = 0;
  for (std::size_t k = 0; k < curve_.spans().size(); ++k) {
    const BezierSpan& span = curve_.spans()[k];
    // Depth-first bisection, kept in parameter order: a stack of pending intervals.
    std::vector<std::pair<double, double>> pending = {{span.begin, span.end}};
    while (!pending.empty()) {
      const auto [a, b] = pending.back();
      pending.pop_back();
      double error = 0;
      const double piece = gauss_kronrod(span, a, b, &error);
      if (error <= tolerance * (b - a) / domain ||
          b - a <= narrowest_interval * (span.end - span.begin)) {
        intervals_.push_back({a, b, s, k});
        s += piece;
      } else {
        const double mid = 0.5 * (a + b);
        pending.push_back({mid, b});
        pending.push_back({a, mid});
      }
    }
  }
  length_ = s;
}

double ArcLength::integrate(const Interval& i, double to) const {
  if (to <= i.begin) return i.length;
  // Gauss 7 within an accepted interval: its error there is about the accepted |K15 − G7|
  // (≤ 1e-13·L scaled to the interval) and shrinks like h¹⁴ on the part [begin, to], so
  // s(u) stays well inside 1e-10·L at half the cost of Kronrod 15 (the binding of every
  // wire point queries s(u*)).
  return i.length + gauss7(curve_.spans()[i.span], i.begin, std::min(to, i.end));
}

double ArcLength::at(double u) const {
  if (!(u > curve_.begin())) return 0;
  if (!(u < curve_.end())) return length_;
  // Last interval with begin ≤ u.
  const auto it = std::upper_bound(intervals_.begin(), intervals_.end(), u,
                                   [](double x, const Interval& i) { return x < i.begin; });
  return integrate(*(it - 1), u);
}

double ArcLength::parameter(double s) const {
  if (!(s > 0)) return curve_.begin();
  if (!(s < length_)) return curve_.end();
  // Last interval with length ≤ s: u lies in [begin, end] of it.
  const auto it = std::upper_bound(intervals_.begin(), intervals_.end(), s,
                                   [](double x, const Interval& i) { return x < i.length; });
  const Interval& in = *(it - 1);
  const double next = it == intervals_.end() ? length_ : it->length;
  const BezierSpan& span = curve_.spans()[in.span];
  double lo = in.begin, hi = in.end;
  double u = next > in.length
                 ? in.begin + (in.end - in.begin) * (s - in.length) / (next - in.length)
                 : in.begin;
  // Newton on f(u) = s(u) − s with f' = |C'(u)|, kept inside the bracket [lo, hi] where f
  // changes sign; a step leaving it (or a vanishing |C'|) bisects instead.
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double f = integrate(in, u) - s;
    if (std::fabs(f) <= 1e-15 * length_) return u;
    if (f > 0)
      hi = u;
    else
      lo = u;
    const double df = speed(span, u);
    double next_u = df > 0 ? u - f / df : 0.5 * (lo + hi);
    if (!(next_u > lo && next_u < hi)) next_u = 0.5 * (lo + hi);
    if (std::fabs(next_u - u) <= 1e-16 * std::max(1.0, std::fabs(u))) return next_u;
    u = next_u;
  }
  return u;
}

// ---------------------------------------------------------------------------------------------

Vec3 least_aligned_axis(const Vec3& t) {
  int e = 0;
  const Vec3 m = t.cwiseAbs();
  if (m[1] < m[e]) e = 1;
  if (m[2] < m[e]) e = 2;
  return Vec3::Unit(e);
}

namespace {

// |û·T₀| above this leaves N₀ = unit(up − (up·T₀)T₀) ill-defined (issue 10).
constexpr double parallel_up = 0.999;
// A step's error estimate below this is rounding (unit vectors, ~20 ulps), not truncation:
// tolerances below it would halve steps without end.
constexpr double rounding_floor = 4e-15;

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw InputError::at_path("<frame>", path, message);
}

Vec3 orthonormal(const Vec3& n, const Vec3& t) { return (n - n.dot(t) * t).normalized(); }

}  // namespace

RotationMinimizingFrame::RotationMinimizingFrame(Curve curve, const FrameOptions& options)
    : arc_(std::move(curve)) {
  const Curve& c = arc_.curve();
  if (!(arc_.length() > 0)) fail("", "the curve has zero length");
  const Vec3 t0 = c.direction(c.begin(), Side::above);
  Vec3 up = options.up ? *options.up : least_aligned_axis(t0);
  if (!(up.norm() > 0)) fail("up", "must not be zero");
  up.normalize();
  const double cosine = std::fabs(up.dot(t0));
  if (cosine > parallel_up)
    fail("up", "nearly parallel to the curve's start tangent (|up·T0| = " + number_text(cosine) +
                   " > 0.999)");
  nodes_.push_back({c.begin(), c.point(c.begin()), t0, orthonormal(up, t0)});
  integrate(options.tolerance);
  closing_ = c.closed() && options.close;
}

void RotationMinimizingFrame::integrate(double tolerance) {
  const Curve& c = arc_.curve();
  const double length = arc_.length(), domain = c.end() - c.begin();
  // Half the budget for the steps' local errors (measured by step halving; the error of the
  // accepted two half steps is about a fifteenth of the estimate), spread by arc length.
  const double budget = 0.5 * tolerance;
  for (std::size_t k = 0; k < c.spans().size(); ++k) {
    const BezierSpan& span = c.spans()[k];
    if (k > 0 && c.corner_before(k)) {
      const Node& arriving = nodes_.back();
      const Vec3 leaving = c.direction(span.begin, Side::above);
      nodes_.push_back({span.begin, arriving.point, leaving,
                        orthonormal(minimal_rotation(arriving.tangent, leaving, arriving.normal,
                                                     arriving.normal),
                                    leaving)});
    }
    const double a = span.begin, b = span.end;
    double h = (b - a) / 4;
    double u = a;
    while (u < b) {
      // The last step ends exactly at b (no sliver of a step left over).
      if (u + h >= b || b - (u + h) < 1e-9 * (b - a)) h = b - u;
      const Node& n0 = nodes_.back();
      const double um = u + 0.5 * h, u1 = u + h >= b ? b : u + h;
      const Vec3 xm = c.point(um), x1 = c.point(u1);
      const Vec3 tm = c.direction(um, Side::above), t1 = c.direction(u1, Side::below);
      const Vec3 full = double_reflection(n0.point, n0.tangent, n0.normal, x1, t1);
      const Vec3 nm = orthonormal(double_reflection(n0.point, n0.tangent, n0.normal, xm, tm), tm);
      const Vec3 n1 = orthonormal(double_reflection(xm, tm, nm, x1, t1), t1);
      const double error = (full - n1).norm();
      // Floor: rounding in one step (a few ulps of a unit vector) is no truncation error.
      const double allowed =
          std::max(budget * std::max((x1 - n0.point).norm() / length, h / domain), rounding_floor);
      if (error <= allowed || h <= narrowest_interval * (b - a)) {
        nodes_.push_back({um, xm, tm, nm});
        nodes_.push_back({u1, x1, t1, n1});
        u = u1;
        if (error < allowed / 32) h *= 2;
      } else {
        h *= 0.5;
      }
    }
  }
  if (!c.closed()) return;
  const Node& start = nodes_.front();
  Vec3 end = nodes_.back().normal;
  if (c.corner_before(0))  // the seam of a closed polyline
    end = minimal_rotation(nodes_.back().tangent, start.tangent, end, end);
  end = orthonormal(end, start.tangent);
  closure_ = std::atan2(start.normal.cross(end).dot(start.tangent), start.normal.dot(end));
}

Frame RotationMinimizingFrame::transported(double u, Side side) const {
  const Curve& c = arc_.curve();
  u = std::clamp(u, c.begin(), c.end());
  // The node to start from: the last one at or before u (side above: at a corner the leaving
  // node; side below: the last one strictly before u, so a corner's arriving frame is reached).
  std::size_t i;
  if (side == Side::above) {
    const auto it = std::upper_bound(nodes_.begin(), nodes_.end(), u,
                                     [](double x, const Node& n) { return x < n.u; });
    i = static_cast<std::size_t>(it - nodes_.begin()) - 1;
  } else {
    const auto it = std::lower_bound(nodes_.begin(), nodes_.end(), u,
                                     [](const Node& n, double x) { return n.u < x; });
    i = it == nodes_.begin() ? 0 : static_cast<std::size_t>(it - nodes_.begin()) - 1;
  }
  const Node& n = nodes_[i];
  Frame f;
  f.point = c.point(u);
  f.tangent = c.direction(u, side);
  f.normal =
      orthonormal(double_reflection(n.point, n.tangent, n.normal, f.point, f.tangent), f.tangent);
  f.binormal = f.tangent.cross(f.normal);
  return f;
}

Frame RotationMinimizingFrame::at(double u, Side side) const {
  Frame f = transported(u, side);
  if (!closing_ || closure_ == 0) return f;
  const double roll = -closure_ * arc_.at(u) / arc_.length();
  const double cs = std::cos(roll), sn = std::sin(roll);
  const Vec3 n = cs * f.normal + sn * f.binormal;
  f.binormal = -sn * f.normal + cs * f.binormal;
  f.normal = n;
  return f;
}

}  // namespace warpkit
