#pragma once
/// \file barr.h
/// Barr's global deformations: taper, twist and bend (A. H. Barr, "Global and Local Deformations
/// of Solid Primitives", SIGGRAPH 84), with exact Jacobians and closed-form inverses.
/// \cite barr1984global
///
/// All three work in local coordinates q = p − origin with a = q[axis], â = clamp(a, lo, hi)
/// (axis_frame.h); the result is moved back by + origin. Wrap one in MapWarp<T> for batches.

#include <cmath>
#include <optional>

#include "warpkit/core/warp.h"
#include "warpkit/warps/axis_frame.h"

namespace warpkit {

/// Twist: θ = k·â; the two other coordinates (b, c) turn by θ about the axis:
/// b' = b cos θ − c sin θ, c' = b sin θ + c cos θ (Barr eq. for twist). det J = 1.
class Twist {
 public:
  struct Options {
    Axis axis = Axis::z;
    Vec3 origin = Vec3::Zero();  ///< model units
    double rate = 0.0;           ///< k, radians per model unit along the axis
    AxisRange range;             ///< where θ varies; outside, θ stays at its end value
  };
  static constexpr const char* type_name = "twist";

  /// \throw std::invalid_argument if rate is not finite or range.lo > range.hi.
  explicit Twist(const Options& options);
  const Options& options() const { return options_; }

  Vec3 apply(const Vec3& p) const {
    // Displacement added to p (not q' + origin), so k = 0 returns p bit for bit.
    const Vec3 q = p - options_.origin;
    const double theta = options_.rate * options_.range.clamp(q[ix_.a]);
    const double cm1 = -2.0 * std::sin(0.5 * theta) * std::sin(0.5 * theta);  // cos θ − 1, accurately
    const double sn = std::sin(theta);
    const double b = q[ix_.b], c = q[ix_.c];
    Vec3 r = p;
    r[ix_.b] += b * cm1 - c * sn;
    r[ix_.c] += b * sn + c * cm1;
    return r;
  }
  /// Needs θ'(a) = k inside the range (ends included), 0 outside (Barr: the normal needs θ', not θ).
  Mat3 jacobian(const Vec3& p) const {
    const Vec3 q = p - options_.origin;
    const double a = q[ix_.a];
    const double theta = options_.rate * options_.range.clamp(a);
    const double dtheta = options_.range.contains(a) ? options_.rate : 0.0;
    const double cs = std::cos(theta), sn = std::sin(theta);
    const double b = q[ix_.b], c = q[ix_.c];
    Mat3 j = Mat3::Zero();
    j(ix_.a, ix_.a) = 1.0;
    j(ix_.b, ix_.b) = cs;
    j(ix_.b, ix_.c) = -sn;
    j(ix_.c, ix_.b) = sn;
    j(ix_.c, ix_.c) = cs;
    j(ix_.b, ix_.a) = -dtheta * (b * sn + c * cs);
    j(ix_.c, ix_.a) = dtheta * (b * cs - c * sn);
    return j;
  }
  /// Always exists: a is unchanged, so θ is known; turn back by −θ.
  std::optional<Vec3> inverse(const Vec3& p) const {
    const Vec3 q = p - options_.origin;
    const double theta = options_.rate * options_.range.clamp(q[ix_.a]);
    const double cm1 = -2.0 * std::sin(0.5 * theta) * std::sin(0.5 * theta);
    const double sn = std::sin(theta);
    const double b = q[ix_.b], c = q[ix_.c];
    Vec3 r = p;
    r[ix_.b] += b * cm1 + c * sn;
    r[ix_.c] += -b * sn + c * cm1;
    return r;
  }
  DomainReport check_domain(ConstPointsView) const { return {}; }
  /// Batch loops (MapWarp calls them): vectorised with run-time dispatch (warps/simd.h) where
  /// the build has Highway and SLEEF, else the per-point formulas above, in parallel. Within
  /// 1e-15 of the bounding box of the per-point results; the same bits for any thread count.
  /// \pre in.rows() == out.rows() (in and out may be the same buffer); jacobians has in.rows().
  void apply(ConstPointsView in, PointsView out) const;
  void apply(ConstPointsViewF in, PointsViewF out) const;
  void jacobian(ConstPointsView in, Mat3* jacobians) const;

 private:
  Options options_;
  AxisIndices ix_;
};

/// Taper: s = 1 + k·â scales the two other coordinates: b' = s·b, c' = s·c. det J = s².
/// s < 0 on the input is an error (check_domain reports it); s = 0 is an apex.
class Taper {
 public:
  struct Options {
    Axis axis = Axis::z;
    Vec3 origin = Vec3::Zero();  ///< model units
    double rate = 0.0;           ///< k, relative scale change per model unit along the axis
    AxisRange range;
  };
  static constexpr const char* type_name = "taper";

  /// \throw std::invalid_argument if rate is not finite or range.lo > range.hi.
  explicit Taper(const Options& options);
  const Options& options() const { return options_; }

  /// s(a) = 1 + k·clamp(a, lo, hi).
  double scale_at(double a) const { return 1.0 + options_.rate * options_.range.clamp(a); }

  Vec3 apply(const Vec3& p) const {
    const Vec3 q = p - options_.origin;
    const double ds = options_.rate * options_.range.clamp(q[ix_.a]);  // s − 1
    Vec3 r = p;
    r[ix_.b] += ds * q[ix_.b];
    r[ix_.c] += ds * q[ix_.c];
    return r;
  }
  Mat3 jacobian(const Vec3& p) const {
    const Vec3 q = p - options_.origin;
    const double a = q[ix_.a];
    const double s = scale_at(a);
    const double ds = options_.range.contains(a) ? options_.rate : 0.0;
    Mat3 j = Mat3::Zero();
    j(ix_.a, ix_.a) = 1.0;
    j(ix_.b, ix_.b) = s;
    j(ix_.c, ix_.c) = s;
    j(ix_.b, ix_.a) = ds * q[ix_.b];
    j(ix_.c, ix_.a) = ds * q[ix_.c];
    return j;
  }
  /// Exists where s > 0 (a is unchanged, so s is known): b = b'/s.
  std::optional<Vec3> inverse(const Vec3& p) const {
    const Vec3 q = p - options_.origin;
    const double s = scale_at(q[ix_.a]);
    if (!(s > 0.0)) return std::nullopt;
    Vec3 r = p;
    r[ix_.b] += q[ix_.b] * (1.0 / s - 1.0);
    r[ix_.c] += q[ix_.c] * (1.0 / s - 1.0);
    return r;
  }
  /// invalid: points where s < 0.
  DomainReport check_domain(ConstPointsView in) const;
  /// Batch loops (MapWarp calls them): vectorised with run-time dispatch (warps/simd.h) where
  /// the build has Highway and SLEEF, else the per-point formulas above, in parallel. Within
  /// 1e-15 of the bounding box of the per-point results; the same bits for any thread count.
  /// \pre in.rows() == out.rows() (in and out may be the same buffer); jacobians has in.rows().
  void apply(ConstPointsView in, PointsView out) const;
  void apply(ConstPointsViewF in, PointsViewF out) const;
  void jacobian(ConstPointsView in, Mat3* jacobians) const;

 private:
  Options options_;
  AxisIndices ix_;
};

/// Bend (Barr's bend with y0 = 0): in Barr's notation y = q[axis], z = q[toward], x the third
/// coordinate; ŷ = clamp(y, ymin, ymax), θ = kŷ, C = cos θ, S = sin θ;
///   Y = −S(z − 1/k) + C(y − ŷ),  Z = C(z − 1/k) + 1/k + S(y − ŷ),  X = x.
/// Inside the range the object wraps around the centre of curvature (y, z) = (0, 1/k), on the
/// `toward` side for k > 0; outside it continues straight along the end tangent.
/// det J = 1 − k̂z (k̂ = k inside the range, 0 outside): the bend folds where kz ≥ 1.
/// Evaluated in a form without 1/k, so k → 0 tends smoothly to the identity.
class Bend {
 public:
  struct Options {
    Axis axis = Axis::z;         ///< Barr's y: the direction along which the object bends
    Axis toward = Axis::x;       ///< Barr's z: the side of the centre of curvature for k > 0
    Vec3 origin = Vec3::Zero();  ///< model units
    double rate = 0.0;           ///< k, curvature in 1 / model units (bend angle = k·length)
    AxisRange range;
  };
  static constexpr const char* type_name = "bend";

  /// \throw std::invalid_argument if rate is not finite, range.lo > range.hi or toward == axis.
  explicit Bend(const Options& options);
  const Options& options() const { return options_; }

  Vec3 apply(const Vec3& p) const {
    if (options_.rate == 0.0) return p;  // the k → 0 limit, exactly
    const Vec3 q = p - options_.origin;
    const double y = q[iy_], z = q[iz_];
    const double yh = options_.range.clamp(y);
    const double theta = options_.rate * yh;
    const double cs = std::cos(theta), sn = std::sin(theta);
    Vec3 r = q;
    // S/k = ŷ·sinc(θ), (1 − C)/k = ŷ·sin(θ/2)·sinc(θ/2): Barr's formulas without dividing by k.
    r[iy_] = -sn * z + yh * sinc(theta) + cs * (y - yh);
    r[iz_] = cs * z + yh * std::sin(0.5 * theta) * sinc(0.5 * theta) + sn * (y - yh);
    return r + options_.origin;
  }
  Mat3 jacobian(const Vec3& p) const {
    const Vec3 q = p - options_.origin;
    const double y = q[iy_], z = q[iz_];
    const double theta = options_.rate * options_.range.clamp(y);
    const double cs = std::cos(theta), sn = std::sin(theta);
    // ∂(Y,Z)/∂y = (C, S)·(1 − k̂z), ∂(Y,Z)/∂z = (−S, C).
    const double stretch = options_.range.contains(y) ? 1.0 - options_.rate * z : 1.0;
    Mat3 j = Mat3::Zero();
    j(ix_, ix_) = 1.0;
    j(iy_, iy_) = cs * stretch;
    j(iz_, iy_) = sn * stretch;
    j(iy_, iz_) = -sn;
    j(iz_, iz_) = cs;
    return j;
  }
  /// Closed form: θ̃ = atan2(k·Y, 1 − k·Z) (Barr's atan2(Y − y0, 1/k − Z) multiplied through by k),
  /// clamped to the bend range, then the rotation undone. Exists where 1 − kz > 0 and |kŷ| < π;
  /// elsewhere (and wherever the candidate does not map back onto p) there is no preimage.
  std::optional<Vec3> inverse(const Vec3& p) const;
  /// folded: points inside the range with k·z ≥ 1.
  DomainReport check_domain(ConstPointsView in) const;
  /// Batch loops (MapWarp calls them): vectorised with run-time dispatch (warps/simd.h) where
  /// the build has Highway and SLEEF, else the per-point formulas above, in parallel. Within
  /// 1e-15 of the bounding box of the per-point results; the same bits for any thread count.
  /// \pre in.rows() == out.rows() (in and out may be the same buffer); jacobians has in.rows().
  void apply(ConstPointsView in, PointsView out) const;
  void apply(ConstPointsViewF in, PointsViewF out) const;
  void jacobian(ConstPointsView in, Mat3* jacobians) const;

 private:
  static double sinc(double t) {
    // Below 1e-4 the two-term series is exact to double precision (next term t⁴/120 < 1e-18).
    return std::fabs(t) < 1e-4 ? 1.0 - t * t / 6.0 : std::sin(t) / t;
  }
  Options options_;
  int iy_, iz_, ix_;
};

}  // namespace warpkit
