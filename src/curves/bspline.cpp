#include "warpkit/curves/bspline.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/number_text.h"
#include "curves/curve_errors.h"
#include "curves/fixed_degree.h"
#include "warpkit/core/errors.h"

namespace warpkit {

namespace {

using curve_detail::fail;
using curve_detail::fail_at;

using H = Eigen::Vector4d;

H homogeneous(const BSpline& s, std::size_t i) {
  const double w = s.weight(i);
  return H(w * s.points[i].x(), w * s.points[i].y(), w * s.points[i].z(), w);
}

double binomial(int n, int k) {
  double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

}  // namespace

void validate(const BSpline& s) {
  if (s.degree < 1 || s.degree > max_spline_degree)
    fail("degree must be between 1 and " + std::to_string(max_spline_degree) + ", got " +
         std::to_string(s.degree));
  const std::size_t p = static_cast<std::size_t>(s.degree);
  const std::size_t n = s.points.size();
  if (n < p + 1)
    fail("a degree-" + std::to_string(p) + " curve needs at least " + std::to_string(p + 1) +
         " points, got " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i)
    if (!s.points[i].allFinite()) fail("points[" + std::to_string(i) + "] is not finite");
  if (s.knots.size() != n + p + 1)
    fail_at("knots", "expected " + std::to_string(n + p + 1) +
                         " values (points + degree + 1), got " + std::to_string(s.knots.size()));
  for (std::size_t i = 0; i < s.knots.size(); ++i) {
    if (!std::isfinite(s.knots[i])) fail("knots[" + std::to_string(i) + "] is not finite");
    if (i > 0 && s.knots[i] < s.knots[i - 1])
      fail_at("knots[" + std::to_string(i) + "]", "must be non-decreasing, got " +
                                                      number_text(s.knots[i]) + " after " +
                                                      number_text(s.knots[i - 1]));
  }
  if (!(s.knots[p] < s.knots[n]))
    fail_at("knots", "empty domain, knots[" + std::to_string(p) + "] = knots[" + std::to_string(n) +
                         "] = " + number_text(s.knots[p]));
  // Inside the domain a knot of multiplicity > p disconnects the curve.
  for (std::size_t i = 0; i < s.knots.size();) {
    std::size_t j = i;
    while (j < s.knots.size() && s.knots[j] == s.knots[i]) ++j;
    if (s.knots[i] > s.knots[p] && s.knots[i] < s.knots[n] && j - i > p)
      fail_at("knots[" + std::to_string(i) + "]",
              "interior knot " + number_text(s.knots[i]) + " repeated " + std::to_string(j - i) +
                  " times, at most degree (" + std::to_string(p) + ") allowed");
    i = j;
  }
  if (!s.weights.empty()) {
    if (s.weights.size() != n)
      fail_at("weights", "expected " + std::to_string(n) + " values (one per point), got " +
                             std::to_string(s.weights.size()));
    for (std::size_t i = 0; i < n; ++i)
      if (!(s.weights[i] > 0) || !std::isfinite(s.weights[i]))
        fail_at("weights[" + std::to_string(i) + "]",
                "must be finite and > 0, got " + number_text(s.weights[i]));
  }
}

std::vector<double> clamped_uniform_knots(std::size_t point_count, int degree) {
  const std::size_t p = static_cast<std::size_t>(degree);
  const std::size_t spans = point_count - p;
  std::vector<double> knots(point_count + p + 1, 0.0);
  for (std::size_t i = 0; i < knots.size(); ++i) {
    if (i <= p)
      knots[i] = 0.0;
    else if (i >= point_count)
      knots[i] = 1.0;
    else
      knots[i] = static_cast<double>(i - p) / static_cast<double>(spans);
  }
  return knots;
}

std::size_t find_knot_span(const BSpline& s, double u) {
  return find_knot_span(s.knots, s.degree, s.points.size(), u);
}

std::size_t find_knot_span(const std::vector<double>& knots, int degree, std::size_t n, double u) {
  const std::size_t p = static_cast<std::size_t>(degree);
  u = std::clamp(u, knots[p], knots[n]);
  if (u >= knots[n]) {
    std::size_t k = n - 1;
    while (k > p && !(knots[k] < knots[k + 1])) --k;
    return k;
  }
  // Largest k in [p, n−1] with knots[k] ≤ u.
  auto it = std::upper_bound(knots.begin() + static_cast<long>(p),
                             knots.begin() + static_cast<long>(n), u);
  return static_cast<std::size_t>(it - knots.begin()) - 1;
}

void basis_functions(const std::vector<double>& knots, int degree, std::size_t span, double u,
                     double* basis) {
  const std::size_t p = static_cast<std::size_t>(degree), i = span;
  std::array<double, max_spline_degree + 1> left{}, right{};
  basis[0] = 1;
  for (std::size_t j = 1; j <= p; ++j) {
    left[j] = u - knots[i + 1 - j];
    right[j] = knots[i + j] - u;
    double saved = 0;
    for (std::size_t k = 0; k < j; ++k) {
      // right[k+1] + left[j-k] = knots[i+k+1] − knots[i+k+1−j] > 0: the span is not empty.
      const double t = basis[k] / (right[k + 1] + left[j - k]);
      basis[k] = saved + right[k + 1] * t;
      saved = left[j - k] * t;
    }
    basis[j] = saved;
  }
}

Vec3 de_boor(const BSpline& s, double u) {
  const int p = s.degree;
  u = std::clamp(u, s.domain_begin(), s.domain_end());
  const std::size_t k = find_knot_span(s, u);
  std::vector<H> d(static_cast<std::size_t>(p) + 1);
  for (int j = 0; j <= p; ++j)
    d[static_cast<std::size_t>(j)] =
        homogeneous(s, k - static_cast<std::size_t>(p) + static_cast<std::size_t>(j));
  for (int r = 1; r <= p; ++r) {
    for (int j = p; j >= r; --j) {
      const std::size_t i = k - static_cast<std::size_t>(p) + static_cast<std::size_t>(j);
      const double a =
          (u - s.knots[i]) / (s.knots[i + static_cast<std::size_t>(p - r) + 1] - s.knots[i]);
      d[static_cast<std::size_t>(j)] =
          (1 - a) * d[static_cast<std::size_t>(j - 1)] + a * d[static_cast<std::size_t>(j)];
    }
  }
  const H& h = d[static_cast<std::size_t>(p)];
  return h.head<3>() / h[3];
}

BSpline insert_knot(const BSpline& s, double u, int times) {
  BSpline out = s;
  for (int t = 0; t < times; ++t) {
    const BSpline cur = out;
    const std::size_t p = static_cast<std::size_t>(cur.degree);
    const std::size_t n = cur.points.size();
    std::size_t k = find_knot_span(cur, u);
    // Insert after any existing copies of u (The NURBS Book A5.1 uses the span with knots[k] ≤ u).
    std::vector<H> q(n + 1);
    for (std::size_t i = 0; i <= n; ++i) {
      if (i + p <= k)
        q[i] = homogeneous(cur, i);
      else if (i > k)
        q[i] = homogeneous(cur, i - 1);
      else {
        const double a = (u - cur.knots[i]) / (cur.knots[i + p] - cur.knots[i]);
        q[i] = a * homogeneous(cur, i) + (1 - a) * homogeneous(cur, i - 1);
      }
    }
    out.knots.insert(out.knots.begin() + static_cast<long>(k) + 1, u);
    out.points.resize(n + 1);
    if (cur.rational()) out.weights.resize(n + 1);
    for (std::size_t i = 0; i <= n; ++i) {
      out.points[i] = q[i].head<3>() / q[i][3];
      if (cur.rational()) out.weights[i] = q[i][3];
    }
  }
  return out;
}

std::vector<BezierSpan> bezier_spans(const BSpline& s) {
  const int p = s.degree;
  const std::size_t n = s.points.size();
  std::vector<BezierSpan> spans;
  std::vector<H> d(static_cast<std::size_t>(p) + 1);
  std::vector<double> args(static_cast<std::size_t>(p) + 1);
  for (std::size_t k = static_cast<std::size_t>(p); k < n; ++k) {
    const double a = s.knots[k], b = s.knots[k + 1];
    if (!(a < b)) continue;
    BezierSpan span;
    span.begin = a;
    span.end = b;
    span.degree = p;
    for (int c = 0; c <= p; ++c) {
      // Blossom f(a^(p−c), b^c) by de Boor's recursion with argument args[r] at level r.
      for (int r = 1; r <= p; ++r) args[static_cast<std::size_t>(r)] = r <= p - c ? a : b;
      for (int j = 0; j <= p; ++j)
        d[static_cast<std::size_t>(j)] =
            homogeneous(s, k - static_cast<std::size_t>(p) + static_cast<std::size_t>(j));
      for (int r = 1; r <= p; ++r) {
        const double x = args[static_cast<std::size_t>(r)];
        for (int j = p; j >= r; --j) {
          const std::size_t i = k - static_cast<std::size_t>(p) + static_cast<std::size_t>(j);
          const double al =
              (x - s.knots[i]) / (s.knots[i + static_cast<std::size_t>(p - r) + 1] - s.knots[i]);
          d[static_cast<std::size_t>(j)] =
              (1 - al) * d[static_cast<std::size_t>(j - 1)] + al * d[static_cast<std::size_t>(j)];
        }
      }
      for (int e = 0; e < 4; ++e)
        span.control[static_cast<std::size_t>(c)][static_cast<std::size_t>(e)] =
            d[static_cast<std::size_t>(p)][e];
    }
    spans.push_back(span);
  }
  return spans;
}

namespace {

/// homogeneous_bezier_derivatives for degree P (0: the run-time `degree`). With P fixed the
/// loops are unrolled and the arrays small, for the same operations in the same order (the same
/// bits): the cubic spans of wires and paths take it on every influence of a deform with
/// Jacobians, where the generic loops and their 16-point copies were 15 % of the time.
template <int P>
void homogeneous_derivatives_of_degree(const std::array<double, 4>* control, int degree, double t,
                                       int order, double length, std::array<double, 4>* out) {
  const int p = P > 0 ? P : degree;
  std::array<double, 4> w[(P > 0 ? P : max_spline_degree) + 1];
  for (int k = 0; k <= order; ++k) {
    if (k > p) {
      out[k] = {0, 0, 0, 0};
      continue;
    }
    std::copy(control, control + p + 1, w);
    // The k-th forward differences, then de Casteljau on them: d^k/dt^k = p!/(p−k)!·Δ^k.
    for (int r = 0; r < k; ++r)
      for (int i = 0; i < p - r; ++i)
        for (std::size_t e = 0; e < 4; ++e) w[i][e] = w[i + 1][e] - w[i][e];
    const int m = p - k;
    for (int r = 1; r <= m; ++r)
      for (int i = 0; i <= m - r; ++i)
        for (std::size_t e = 0; e < 4; ++e) w[i][e] = (1 - t) * w[i][e] + t * w[i + 1][e];
    double factor = 1;
    for (int i = 0; i < k; ++i) factor *= static_cast<double>(p - i) / length;
    for (std::size_t e = 0; e < 4; ++e) out[k][e] = factor * w[0][e];
  }
}

}  // namespace

void homogeneous_bezier_derivatives(const std::array<double, 4>* control, int p, double t,
                                    int order, double length, std::array<double, 4>* out) {
  with_degree(p, [&](auto P) {
    homogeneous_derivatives_of_degree<decltype(P)::value>(control, p, t, order, length, out);
  });
}

void bezier_derivatives(const BezierSpan& span, double t, int order, Vec3* out) {
  // Homogeneous derivatives A^(k), w^(k) with respect to u (entries 0..order written before
  // any is read: no zero-fill of the 16 entries on every call).
  std::array<std::array<double, 4>, max_spline_degree + 1> h;
  homogeneous_bezier_derivatives(span.control.data(), span.degree, t, order, span.end - span.begin,
                                 h.data());
  // A polynomial span (every weight 1, so w = 1 and w^(k) = 0 exactly) is its homogeneous
  // derivatives: the quotient rule below would subtract zero terms and divide by 1 (the same
  // values; only a −0 coordinate could come out +0 there). Wires deform with Jacobians: −3 %.
  bool polynomial = h[0][3] == 1;
  for (int k = 1; k <= order && polynomial; ++k) polynomial = h[static_cast<std::size_t>(k)][3] == 0;
  if (polynomial) {
    for (int k = 0; k <= order; ++k)
      out[k] = Vec3(h[static_cast<std::size_t>(k)][0], h[static_cast<std::size_t>(k)][1],
                    h[static_cast<std::size_t>(k)][2]);
    return;
  }
  std::array<H, max_spline_degree + 1> a;
  for (int k = 0; k <= order; ++k)
    a[static_cast<std::size_t>(k)] =
        H(h[static_cast<std::size_t>(k)][0], h[static_cast<std::size_t>(k)][1],
          h[static_cast<std::size_t>(k)][2], h[static_cast<std::size_t>(k)][3]);
  // Quotient rule (The NURBS Book eq. 4.8): C^(k) = (A^(k) − Σ_{i=1..k} C(k,i) w^(i) C^(k−i)) / w.
  const double w = a[0][3];
  for (int k = 0; k <= order; ++k) {
    Vec3 v = a[static_cast<std::size_t>(k)].head<3>();
    for (int i = 1; i <= k; ++i)
      v -= binomial(k, i) * a[static_cast<std::size_t>(i)][3] * out[k - i];
    out[k] = v / w;
  }
}

namespace {

/// bezier_point_derivative for degree P (1–3: fixed trip counts, the same operations in the same
/// order as the generic P = 0, so the same bits; the wires deform evaluates W so per influence).
template <int P>
void point_derivative_of_degree(const BezierSpan& span, double t, Vec3& point, Vec3& derivative) {
  const int p = P > 0 ? P : span.degree;
  double w[(P > 0 ? P : max_spline_degree) + 1][4];
  for (int i = 0; i <= p; ++i)
    for (int e = 0; e < 4; ++e)
      w[i][e] = span.control[static_cast<std::size_t>(i)][static_cast<std::size_t>(e)];
  const double s = 1 - t;
  for (int r = 1; r < p; ++r)
    for (int i = 0; i <= p - r; ++i)
      for (int e = 0; e < 4; ++e) w[i][e] = s * w[i][e] + t * w[i + 1][e];
  // Last level: A = s·w0 + t·w1, A' = p·(w1 − w0) (local t).
  double A[4], dA[4];
  for (int e = 0; e < 4; ++e) {
    A[e] = s * w[0][e] + t * w[1][e];
    dA[e] = p * (w[1][e] - w[0][e]);
  }
  const double inv_h = 1.0 / (span.end - span.begin);
  point = Vec3(A[0], A[1], A[2]) / A[3];
  derivative = (Vec3(dA[0], dA[1], dA[2]) - dA[3] * point) / A[3] * inv_h;
}

}  // namespace

void bezier_point_derivative(const BezierSpan& span, double t, Vec3& point, Vec3& derivative) {
  with_degree(span.degree, [&](auto P) {
    point_derivative_of_degree<decltype(P)::value>(span, t, point, derivative);
  });
}

}  // namespace warpkit
