#pragma once
/// \file frames.h
/// Arc length and rotation-minimising frames of a Curve (issue 10, "Definitions").
///  - Arc length s(u) = ∫|C'|, by adaptive Gauss–Kronrod (7/15 points) on each Bézier span with
///    the Kronrod–Gauss difference as error estimate; its inverse u(s) by Newton on the parameter
///    (s'(u) = |C'(u)|) safeguarded by bisection. Both to 1e-10 relative to the length.
///  - The rotation-minimising frame (RMF, Bishop's parallel-transport frame): T = C'/|C'| and N
///    with no rotation about T, N' = −(N·T')T, B = T × N; integrated by double reflection on
///    adaptive steps with step-halving error control. \cite wang2008rmf, \cite bishop1975frame

#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <vector>

#include "warpkit/curves/curve.h"

namespace warpkit {

/// Arc length of a curve and its inverse; thread-safe after construction (queries are const).
class ArcLength {
 public:
  /// Integrates |C'| over every span (a copy of the curve is kept).
  explicit ArcLength(Curve curve);

  const Curve& curve() const { return curve_; }
  /// L = s(end), model units.
  double length() const { return length_; }
  /// s(u) = ∫_begin^u |C'|, u clamped to the domain. Accurate to 1e-10·L.
  double at(double u) const;
  /// The parameter u with s(u) = s (s clamped to [0, L]); where |C'| vanishes on an interval
  /// (coincident control points), the smallest such u. Accurate to 1e-10·L in s.
  double parameter(double s) const;
  /// The number of quadrature intervals the adaptive rule needed (for tests and benchmarks).
  std::size_t interval_count() const { return intervals_.size(); }

 private:
  struct Interval {
    double begin, end;  ///< parameter range, inside one span
    double length;      ///< s(begin)
    std::size_t span;
  };
  double integrate(const Interval& i, double to) const;
  Curve curve_;
  std::vector<Interval> intervals_;
  double length_ = 0;
};

/// A point of a curve with its orthonormal frame (T, N, B = T × N).
struct Frame {
  Vec3 point = Vec3::Zero();
  Vec3 tangent = Vec3::UnitX();
  Vec3 normal = Vec3::UnitY();
  Vec3 binormal = Vec3::UnitZ();
};

/// The minimal rotation taking unit d1 to unit d2 (about d1 × d2), applied to v. Rodrigues with
/// k = d1 × d2, c = d1·d2: v' = c·v + k × v + (k·v)/(1 + c)·k. When d2 = −d1 (a cusp turning
/// straight back, 1 + c ≤ 1e-12) the rotation is by π about `fallback_axis` (unit, ⊥ d1).
inline Vec3 minimal_rotation(const Vec3& d1, const Vec3& d2, const Vec3& v,
                             const Vec3& fallback_axis) {
  const double c = d1.dot(d2);
  if (1 + c <= 1e-12) return 2 * fallback_axis.dot(v) * fallback_axis - v;
  const Vec3 k = d1.cross(d2);
  return c * v + k.cross(v) + (k.dot(v) / (1 + c)) * k;
}

/// One double-reflection step (Wang, Jüttler, Zheng, Liu 2008, §4, "Algorithm: double
/// reflection"): the normal r₀ at (x₀, t₀) carried to (x₁, t₁). Reflect (r₀, t₀) in the plane
/// bisecting x₀x₁, then in the plane bisecting t_L and t₁. Fourth-order accurate; the result is
/// unit and orthogonal to t₁ up to rounding when r₀ ⊥ t₀ and t₀, t₁ are unit.
/// A chord shorter than 1e-6 of the points' magnitude has a direction blurred by rounding (the
/// first plane would be wrong by up to 1e-10 rad): there the minimal rotation t₀ → t₁ is used,
/// which differs from the RMF by O(|x₁ − x₀|³).
inline Vec3 double_reflection(const Vec3& x0, const Vec3& t0, const Vec3& r0, const Vec3& x1,
                              const Vec3& t1) {
  const Vec3 v1 = x1 - x0;
  const double c1 = v1.squaredNorm();
  if (c1 <= 1e-12 * std::max(x0.squaredNorm(), x1.squaredNorm()))
    return minimal_rotation(t0, t1, r0, r0.normalized());
  const Vec3 rl = r0 - (2 / c1) * v1.dot(r0) * v1;
  const Vec3 tl = t0 - (2 / c1) * v1.dot(t0) * v1;
  const Vec3 v2 = t1 - tl;
  const double c2 = v2.squaredNorm();
  return c2 > 0 ? Vec3(rl - (2 / c2) * v2.dot(rl) * v2) : rl;
}

/// Options of a rotation-minimising frame.
struct FrameOptions {
  /// N₀ = unit(up − (up·T₀)T₀); none: the world axis least aligned with T₀ (x before y before z
  /// on ties). |û·T₀| > 0.999 is an error.
  std::optional<Vec3> up;
  /// Closed curves only: add the roll −φ·t (t = s/L) so the frame is periodic, φ ∈ (−π, π] the
  /// signed angle about T₀ from N₀ to the transported N(L).
  bool close = true;
  double tolerance = 1e-10;  ///< bound on the angle error of N along the whole curve, radians
};

/// The RMF of a curve. Corners (Curve::corner_before: interior polyline vertices, C⁰ knots,
/// the seam of a closed polyline) turn N by the minimal rotation taking the arriving direction
/// d₁ to the leaving direction d₂ (a cusp, d₂ = −d₁: by π about N). Thread-safe after
/// construction.
class RotationMinimizingFrame {
 public:
  /// \throw InputError (file "<frame>", path "up") when up is zero or |û·T₀| > 0.999;
  /// (path "") when the curve has zero length.
  explicit RotationMinimizingFrame(Curve curve, const FrameOptions& options = {});

  const Curve& curve() const { return arc_.curve(); }
  const ArcLength& arc_length() const { return arc_; }
  /// The frame at parameter u (clamped to the domain), the one-sided limit `side` at a corner,
  /// with the closing roll on closed curves (FrameOptions::close).
  Frame at(double u, Side side = Side::above) const;
  /// The frame at u without the closing roll, from the transported normal only.
  Frame transported(double u, Side side = Side::above) const;
  /// φ ∈ (−π, π]: the signed angle about T₀ from N₀ to N transported once around a closed
  /// curve (0 for open curves). The roll added with FrameOptions::close is −φ·t.
  double closure_angle() const { return closure_; }
  /// The roll actually added at arc-length fraction t: −φ·t when closing, else 0.
  double roll_rate() const { return closing_ ? -closure_ : 0.0; }
  /// The integration nodes (parameter, point, unit tangent, unit normal), in order; a corner has
  /// two (arriving, leaving) at the same u.
  struct Node {
    double u;
    Vec3 point, tangent, normal;
  };
  const std::vector<Node>& nodes() const { return nodes_; }

 private:
  void integrate(double tolerance);
  ArcLength arc_;
  std::vector<Node> nodes_;
  double closure_ = 0;
  bool closing_ = false;
};

/// The world axis least aligned with unit t (x before y before z on ties).
Vec3 least_aligned_axis(const Vec3& t);

}  // namespace warpkit
