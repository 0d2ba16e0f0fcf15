#pragma once
/// \file bernstein.h (internal)
/// Bernstein-polynomial tools of the closest-point searches: binomial tables, de Casteljau
/// evaluation, and the root isolation of Schneider's nearest-point method
/// \cite schneider1990nearest generalised to any degree and to rational spans.

#include <algorithm>
#include <array>
#include <cmath>

#include "curves/fixed_degree.h"
#include "warpkit/curves/bspline.h"

namespace warpkit::bernstein {

/// Degree of the critical-point polynomial: 2p − 1 (polynomial), 3p − 1 (rational).
constexpr int max_degree = 3 * max_spline_degree;

/// Binomial coefficients C(n, k), n ≤ max_degree, built at compile time (every product and
/// quotient is an integer below 2⁵³, so exact).
struct Binomials {
  double c[max_degree + 1][max_degree + 1] = {};
  constexpr Binomials() {
    for (int n = 0; n <= max_degree; ++n) {
      c[n][0] = 1;
      for (int k = 1; k <= max_degree; ++k) c[n][k] = k > n ? 0.0 : c[n][k - 1] * (n - k + 1) / k;
    }
  }
};
inline constexpr Binomials kBinomials{};

/// The degree the loops below run to: D when it is fixed at compile time (D > 0), else the
/// run-time d. With D fixed the loops unroll (the closest point on cubic spans, the wires
/// bind's inner loop); the operations are the same, so are the results.
template <int D>
constexpr int degree_of(int d) {
  return D > 0 ? D : d;
}

/// Point of a Bézier span at local t (homogeneous de Casteljau).
inline Vec3 span_point(const BezierSpan& span, double t) {
  const int p = span.degree;
  double w[max_spline_degree + 1][4];
  for (int i = 0; i <= p; ++i)
    for (int e = 0; e < 4; ++e)
      w[i][e] = span.control[static_cast<std::size_t>(i)][static_cast<std::size_t>(e)];
  const double s = 1 - t;
  for (int r = 1; r <= p; ++r)
    for (int i = 0; i <= p - r; ++i)
      for (int e = 0; e < 4; ++e) w[i][e] = s * w[i][e] + t * w[i + 1][e];
  return Vec3(w[0][0], w[0][1], w[0][2]) / w[0][3];
}

/// The degree-d Bernstein basis at s: values[i] = Bᵢᵈ(s) = C(d, i)·sⁱ(1 − s)^(d−i), i = 0..d, and,
/// when derivatives is not null, derivatives[i] = d·(Bᵢ₋₁ᵈ⁻¹(s) − Bᵢᵈ⁻¹(s)), by the triangle
/// Bᵢʳ = (1 − s)·Bᵢʳ⁻¹ + s·Bᵢ₋₁ʳ⁻¹ (Piegl & Tiller A1.3). \pre d ≥ 0; arrays of d + 1 entries.
inline void basis(int d, double s, double* values, double* derivatives) {
  const double r = 1 - s;
  values[0] = 1;
  auto raise = [&](int to) {  // degree to − 1 → to
    double carried = 0;
    for (int i = 0; i < to; ++i) {
      const double v = values[i];
      values[i] = carried + r * v;
      carried = s * v;
    }
    values[to] = carried;
  };
  for (int degree = 1; degree < d; ++degree) raise(degree);
  if (derivatives) {
    if (d == 0) {
      derivatives[0] = 0;
    } else {
      derivatives[0] = -d * values[0];
      for (int i = 1; i < d; ++i) derivatives[i] = d * (values[i - 1] - values[i]);
      derivatives[d] = d * values[d - 1];
    }
  }
  if (d >= 1) raise(d);
}

/// Value and derivative of the degree-d Bernstein polynomial c at s ∈ [0, 1] (D: degree_of).
template <int D = 0>
inline double evaluate(const double* c, int d_, double s, double& derivative) {
  const int d = degree_of<D>(d_);
  double w[max_degree + 1];
  std::copy(c, c + d + 1, w);
  const double r = 1 - s;
  for (int level = 1; level < d; ++level)
    for (int i = 0; i <= d - level; ++i) w[i] = r * w[i] + s * w[i + 1];
  if (d == 0) {
    derivative = 0;
    return w[0];
  }
  derivative = d * (w[1] - w[0]);
  return r * w[0] + s * w[1];
}

/// Splits c (degree d, on [0, 1]) at ½ into left and right halves (de Casteljau; D: degree_of).
template <int D = 0>
inline void split(const double* c, int d_, double* left, double* right) {
  const int d = degree_of<D>(d_);
  double w[max_degree + 1];
  std::copy(c, c + d + 1, w);
  for (int level = 0; level <= d; ++level) {
    left[level] = w[0];
    right[d - level] = w[d - level];
    for (int i = 0; i < d - level; ++i) w[i] = 0.5 * (w[i] + w[i + 1]);
  }
}

/// Newton steps at most this long (local parameter) end the refinement: quadratic convergence
/// puts the root within rounding of the step's end, far inside the promised 1e-12 of the span.
constexpr double converged_step = 1e-15;

/// The single root in (0, 1) of c, given c(0) < 0 < c(1) and one sign change: Newton steps
/// kept inside a shrinking bracket, bisection where Newton leaves it. A Newton step below
/// converged_step ends it (without that test a root approached from one side, where the step
/// lands on the bracket's end in rounding, fell back to bisection: ~30 more evaluations).
template <int D = 0>
inline double refine_root(const double* c, int d_) {
  const int d = degree_of<D>(d_);
  double lo = 0, hi = 1;
  double s = c[0] / (c[0] - c[d]);  // regula falsi start, inside (0, 1)
  for (int it = 0; it < 100; ++it) {
    double df = 0;
    const double f = evaluate<D>(c, d, s, df);
    if (f == 0) return s;
    if (f < 0)
      lo = s;
    else
      hi = s;
    double next = 0.5 * (lo + hi);
    if (df != 0) {
      const double step = f / df;
      if (std::abs(step) <= converged_step) return std::clamp(s - step, lo, hi);
      const double newton = s - step;
      if (newton > lo && newton < hi) next = newton;
    }
    if (hi - lo <= 1e-16 || next == s) return next;
    s = next;
  }
  return s;
}

/// Calls minimum(s) for every local minimum of the squared distance, i.e. every root where
/// the critical-point polynomial c (degree d) changes sign from − to +, with s mapped from
/// the sub-interval [a, b] of [0, 1]. Depth-limited: an interval too small to split is
/// reported by its midpoint (the caller compares distances, so an extra candidate is harmless).
/// `noise`: coefficients all within it mean g vanishes on the interval up to rounding (e.g. P
/// at the centre of a circular arc): the distance is constant there, the ends are reported and
/// the interval is not split (noise signs would split it without end). `budget` caps the
/// number of sub-intervals visited in any case. D: degree_of.
template <int D = 0, class F>
void isolate(const double* c, int d_, double a, double b, int depth, F& minimum, double noise,
             int& budget) {
  const int d = degree_of<D>(d_);
  if (--budget < 0) {
    minimum(0.5 * (a + b));
    return;
  }
  double largest = 0;
  for (int k = 0; k <= d; ++k) largest = std::max(largest, std::abs(c[k]));
  if (largest <= noise) {
    minimum(a);
    minimum(b);
    return;
  }
  int changes = 0, last = 0;
  for (int k = 0; k <= d; ++k) {
    const int sign = (c[k] > 0) - (c[k] < 0);
    if (sign == 0) continue;
    if (last != 0 && sign != last) ++changes;
    last = sign;
  }
  if (c[0] == 0) minimum(a);
  if (c[d] == 0) minimum(b);
  if (changes == 0) return;
  if (changes == 1 && c[0] != 0 && c[d] != 0) {
    // Descartes' rule for the Bernstein basis: one sign change, exactly one simple root.
    if (c[0] < 0) minimum(a + (b - a) * refine_root<D>(c, d));
    return;
  }
  if (depth >= 60 || b - a <= 1e-15) {
    minimum(0.5 * (a + b));
    return;
  }
  double left[max_degree + 1], right[max_degree + 1];
  split<D>(c, d, left, right);
  const double m = 0.5 * (a + b);
  isolate<D>(left, d, a, m, depth + 1, minimum, noise, budget);
  isolate<D>(right, d, m, b, depth + 1, minimum, noise, budget);
}

/// Builds the Bernstein coefficients of the critical-point polynomial of a span for the query
/// point P (its sign is the sign of d/dt |C(t) − P|²) and returns its degree; `magnitude`
/// receives a bound on the size of the products summed, the scale of its rounding errors.
///  polynomial (equal weights): g = Q·Q', Q = C − P, degree 2p − 1;
///  rational: g = Q·(Q'w − Qw'), Q = w·(C − P) (homogeneous), degree 3p − 1, since
///  d/dt |Q/w|² = 2 Q·(Q'w − Qw')/w³ and w > 0.
/// Degree: the span's degree, fixed at compile time when > 0 (\pre then equal to span.degree).
template <int Degree = 0>
inline int critical_polynomial(const BezierSpan& span, const Vec3& P, double* g,
                               double& magnitude) {
  const int p = degree_of<Degree>(span.degree);
  const Binomials& B = kBinomials;
  double q[max_spline_degree + 1][3], w[max_spline_degree + 1];
  bool rational = false;
  for (int i = 0; i <= p; ++i) {
    w[i] = span.control[static_cast<std::size_t>(i)][3];
    for (int e = 0; e < 3; ++e)
      q[i][e] =
          span.control[static_cast<std::size_t>(i)][static_cast<std::size_t>(e)] - w[i] * P[e];
    rational = rational || w[i] != w[0];
  }
  double dq[max_spline_degree][3];
  for (int j = 0; j < p; ++j)
    for (int e = 0; e < 3; ++e) dq[j][e] = q[j + 1][e] - q[j][e];
  double q_max = 0, dq_max = 0, w_max = 0, dw_max = 0;
  for (int i = 0; i <= p; ++i) {
    q_max = std::max(q_max, std::abs(q[i][0]) + std::abs(q[i][1]) + std::abs(q[i][2]));
    w_max = std::max(w_max, std::abs(w[i]));
  }
  for (int j = 0; j < p; ++j) {
    dq_max = std::max(dq_max, std::abs(dq[j][0]) + std::abs(dq[j][1]) + std::abs(dq[j][2]));
    dw_max = std::max(dw_max, std::abs(w[j + 1] - w[j]));
  }
  magnitude = rational ? q_max * (dq_max * w_max + dw_max * q_max) : q_max * dq_max;
  if (!rational) {
    const int d = 2 * p - 1;
    for (int k = 0; k <= d; ++k) g[k] = 0;
    for (int i = 0; i <= p; ++i)
      for (int j = 0; j < p; ++j)
        g[i + j] += B.c[p][i] * B.c[p - 1][j] *
                    (q[i][0] * dq[j][0] + q[i][1] * dq[j][1] + q[i][2] * dq[j][2]);
    for (int k = 0; k <= d; ++k) g[k] /= B.c[d][k];
    return d;
  }
  // E = Q'w − Qw' (degree 2p − 1 representation; the derivative factor p dropped).
  const int de = 2 * p - 1;
  double E[2 * max_spline_degree][3] = {};
  for (int i = 0; i < p; ++i) {
    const double dw = w[i + 1] - w[i];
    for (int j = 0; j <= p; ++j) {
      const double f = B.c[p - 1][i] * B.c[p][j];
      for (int e = 0; e < 3; ++e) E[i + j][e] += f * (dq[i][e] * w[j] - dw * q[j][e]);
    }
  }
  for (int k = 0; k <= de; ++k)
    for (int e = 0; e < 3; ++e) E[k][e] /= B.c[de][k];
  const int d = p + de;
  for (int k = 0; k <= d; ++k) g[k] = 0;
  for (int i = 0; i <= p; ++i)
    for (int j = 0; j <= de; ++j)
      g[i + j] +=
          B.c[p][i] * B.c[de][j] * (q[i][0] * E[j][0] + q[i][1] * E[j][1] + q[i][2] * E[j][2]);
  for (int k = 0; k <= d; ++k) g[k] /= B.c[d][k];
  return d;
}

/// critical_point_minima for spans of degree Degree (> 0: fixed at compile time, the
/// polynomial's degree 2·Degree − 1 or, rational, 3·Degree − 1 with it; 0: any degree).
template <int Degree, class F>
void critical_point_minima_of_degree(const BezierSpan& span, const Vec3& P, F& minimum) {
  double g[max_degree + 1];
  double magnitude = 0;
  const int d = critical_polynomial<Degree>(span, P, g, magnitude);
  int budget = 4096;
  const double noise = 1e-13 * magnitude;
  if constexpr (Degree == 0)
    isolate(g, d, 0.0, 1.0, 0, minimum, noise, budget);
  else if (d == 2 * Degree - 1)
    isolate<2 * Degree - 1>(g, d, 0.0, 1.0, 0, minimum, noise, budget);
  else
    isolate<3 * Degree - 1>(g, d, 0.0, 1.0, 0, minimum, noise, budget);
}

/// Calls minimum(t) for each interior local minimum t ∈ (0, 1) of |C(t) − P|² on the span
/// (degrees 1–3 in loops of fixed length: with_degree).
template <class F>
void critical_point_minima(const BezierSpan& span, const Vec3& P, F& minimum) {
  with_degree(span.degree, [&](auto D) {
    critical_point_minima_of_degree<decltype(D)::value>(span, P, minimum);
  });
}

}  // namespace warpkit::bernstein
