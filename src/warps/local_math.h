#pragma once
/// \file local_math.h (internal)
/// The formulas shared by the local deformers (issue 3): the one-reference-set displacement
/// with its rotation rule, the blend of several displacements, and the parallel bind loop.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/memory_advice.h"
#include "core/padded.h"
#include "warpkit/core/binding.h"
#include "warpkit/core/errors.h"
#include "warpkit/core/run_options.h"
#include "warpkit/curves/frames.h"

namespace warpkit::local {

/// Tangents (or normals) closer to parallel than this (|t̂_R × t̂_W|) count as parallel.
constexpr double parallel_tolerance = 1e-12;

/// Rodrigues: v rotated about the unit axis a by the angle whose cosine and sine are c, s.
inline Vec3 rotate(const Vec3& a, double c, double s, const Vec3& v) {
  return c * v + s * a.cross(v) + (1 - c) * a.dot(v) * a;
}
/// Rodrigues: v rotated about the unit axis a by angle phi.
inline Vec3 rotate(const Vec3& a, double phi, const Vec3& v) {
  return rotate(a, std::cos(phi), std::sin(phi), v);
}

/// Rot(â, φ) as a matrix from c = cos φ, s = sin φ: Eigen's AngleAxis::toRotationMatrix term
/// for term (the same bits), for the Jacobians, which need c and s again (rotate,
/// left_jacobian) and so take one sine and cosine where they took three.
inline Mat3 rotation_matrix(const Vec3& axis, double c, double s) {
  const Vec3 sin_axis = s * axis;
  const Vec3 cos1_axis = (1 - c) * axis;
  Mat3 r;
  double t = cos1_axis.x() * axis.y();
  r(0, 1) = t - sin_axis.z();
  r(1, 0) = t + sin_axis.z();
  t = cos1_axis.x() * axis.z();
  r(0, 2) = t + sin_axis.y();
  r(2, 0) = t - sin_axis.y();
  t = cos1_axis.y() * axis.z();
  r(1, 2) = t - sin_axis.x();
  r(2, 1) = t + sin_axis.x();
  r.diagonal() = (cos1_axis.cwiseProduct(axis)).array() + c;
  return r;
}

/// The rotation turning unit r into unit w: axis unit(r × w), angle atan2(|r × w|, r·w).
/// Parallel: none (false). Anti-parallel: angle π about unit(r × e), e the coordinate axis of
/// the smallest |r| component (x before y before z on ties). r or w zero: none.
inline bool turn(const Vec3& r, const Vec3& w, Vec3& axis, double& angle) {
  if (r.squaredNorm() == 0 || w.squaredNorm() == 0) return false;
  const Vec3 c = r.cross(w);
  const double sine = c.norm(), cosine = r.dot(w);
  if (sine > parallel_tolerance) {
    axis = c / sine;
    angle = std::atan2(sine, cosine);
    return true;
  }
  if (cosine > 0) return false;
  int e = 0;
  const Vec3 m = r.cwiseAbs();
  if (m[1] < m[e]) e = 1;
  if (m[2] < m[e]) e = 2;
  axis = r.cross(Vec3::Unit(e)).normalized();
  angle = M_PI;
  return true;
}

/// The tangent turn that displacement() applied, for displacement_jacobian to reuse (the same
/// values, so the same bits, with one atan2 and one sine and cosine fewer): turn()'s θ and
/// cos φ, sin φ of φ = ρ·θ·F. `turned` is false where it did not turn.
struct Turned {
  bool turned = false;
  double angle = 0, c = 1, s = 0;
};

/// Δp of one reference set (issue 3, with issue 10's roll of wires):
/// p' = R_p + F·(W_p − R_p) + Rot(â, ρ·θ·F)·Rot(t̂_R, ρ·F·roll)·[(1 + (s − 1)·F)·(p − R_p)],
/// Δp = p' − p; roll = ψ + τ(t*) (radians, 0 for every deformer but keyed or framed wires).
inline Vec3 displacement(const Vec3& p, const Vec3& rp, const Vec3& wp, const Vec3& tr,
                         const Vec3& tw, double f, double scale, double rotation,
                         double roll = 0, Turned* turned = nullptr) {
  Vec3 arm = (1 + (scale - 1) * f) * (p - rp);
  if (roll != 0 && rotation > 0 && tr.squaredNorm() > 0)
    arm = rotate(tr, rotation * f * roll, arm);
  Vec3 axis;
  double angle = 0;
  if (rotation > 0 && turn(tr, tw, axis, angle)) {
    const double phi = rotation * angle * f;
    const double c = std::cos(phi), s = std::sin(phi);
    arm = rotate(axis, c, s, arm);
    if (turned) *turned = Turned{true, angle, c, s};
  }
  return rp + f * (wp - rp) + arm - p;
}

/// [a]×, the cross-product matrix: [a]×·b = a × b.
inline Mat3 cross_matrix(const Vec3& a) {
  Mat3 m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

/// ∂ unit(a) = (I − â·âᵀ)/|a| · ∂a for a Jacobian ∂a (3×3); 0 where a = 0.
inline Mat3 unit_derivative(const Vec3& a, const Mat3& da) {
  const double length = a.norm();
  if (!(length > 0)) return Mat3::Zero();
  const Vec3 n = a / length;
  return (da - n * (n.transpose() * da)) / length;
}

/// Denominators of the closest-parameter derivative at or below this fraction of the first
/// fundamental form (|R'|², or the larger of |S_u|², |S_v|²) count as zero: p at a centre of
/// curvature of R, where u*(p) is not differentiable (docs/jacobians.md).
constexpr double focal_tolerance = 1e-12;

/// du*/dp of the closest parameter u* of p on a curve, from the stationarity condition
/// (R(u) − p)·R'(u) = 0: du*/dp = R'ᵀ / (|R'|² − (p − R)·R'') (1/model units, in the
/// parameter that d's derivatives are taken in), with d = {R, R', R''} at u*. Zero where the
/// denominator is ≤ focal_tolerance·|R'|² (p at a centre of curvature: u* held).
inline Vec3 closest_parameter_gradient(const Vec3& p, const Vec3* d) {
  const double first = d[1].squaredNorm();
  const double den = first - (p - d[0]).dot(d[2]);
  if (!(den > focal_tolerance * first)) return Vec3::Zero();
  return d[1] / den;
}

/// The 2×3 derivative [∂u*/∂p; ∂v*/∂p] of the closest parameters of p on a surface, from the
/// stationarity conditions (S − p)·S_u = (S − p)·S_v = 0: H·∂(u*, v*)/∂p = [S_uᵀ; S_vᵀ] with
/// H = [[S_u·S_u + (S − p)·S_uu, S_u·S_v + (S − p)·S_uv], [·, S_v·S_v + (S − p)·S_vv]] (the
/// first fundamental form minus the second, weighted by the distance); d[k][l] = ∂^(k+l) S at
/// (u*, v*). A parameter in `held` (Influence::held_u, held_v) has derivative 0 and the other
/// follows the curve rule along it. Where H's smallest eigenvalue (or the one-parameter
/// denominator) is ≤ focal_tolerance × the larger of |S_u|², |S_v|², both are 0.
inline Eigen::Matrix<double, 2, 3> closest_parameters_gradient(const Vec3& p, const Vec3 d[3][3],
                                                               std::uint8_t held) {
  Eigen::Matrix<double, 2, 3> g = Eigen::Matrix<double, 2, 3>::Zero();
  const Vec3 r = d[0][0] - p;
  const double huu = d[1][0].squaredNorm() + r.dot(d[2][0]);
  const double huv = d[1][0].dot(d[0][1]) + r.dot(d[1][1]);
  const double hvv = d[0][1].squaredNorm() + r.dot(d[0][2]);
  const double first = std::max(d[1][0].squaredNorm(), d[0][1].squaredNorm());
  const double tiny = focal_tolerance * first;
  const bool free_u = !(held & Influence::held_u), free_v = !(held & Influence::held_v);
  if (free_u && free_v) {
    const double mean = 0.5 * (huu + hvv), gap = std::hypot(0.5 * (huu - hvv), huv);
    if (!(mean - gap > tiny)) return g;
    const double det = huu * hvv - huv * huv;
    g.row(0) = (hvv * d[1][0] - huv * d[0][1]).transpose() / det;
    g.row(1) = (huu * d[0][1] - huv * d[1][0]).transpose() / det;
  } else if (free_u) {
    if (huu > tiny) g.row(0) = d[1][0].transpose() / huu;
  } else if (free_v) {
    if (hvv > tiny) g.row(1) = d[0][1].transpose() / hvv;
  }
  return g;
}

/// ∂/∂p of what displacement() takes (the point p itself aside).
struct DisplacementDerivatives {
  Mat3 closest = Mat3::Zero();              ///< ∂R_p/∂p
  Mat3 deformed = Mat3::Zero();             ///< ∂W_p/∂p
  Vec3 falloff = Vec3::Zero();              ///< ∂F/∂p
  Mat3 reference_direction = Mat3::Zero();  ///< ∂t_R/∂p (∂n_R/∂p)
  Mat3 deformed_direction = Mat3::Zero();   ///< ∂t_W/∂p (∂n_W/∂p)
  /// Keyed or framed wires only (issue 10 §1): whether the roll and scale below take part,
  /// ∂roll/∂p = ∂(ψ + τ(t*))/∂p and ∂s/∂p = s'(t*)·∂t*/∂p (1/model units).
  bool keyed = false;
  Vec3 roll = Vec3::Zero();
  Vec3 scale = Vec3::Zero();
};

/// The coefficients (k₁, k₂) of the left Jacobian of the rotation vector φ·â,
/// J_l = I + k₁·[â]× + k₂·[â]×², k₁ = (1 − cos φ)/φ, k₂ = 1 − sin φ/φ (Rot(ω + δ) ≈
/// Rot(J_l·δ)·Rot(ω)); the series where |φ| is small (terms below 1e-20 relative dropped).
/// c = cos φ and s = sin φ are given (the caller has them; they enter only where |φ| ≥ 1e-4).
inline Mat3 left_jacobian(const Vec3& axis, double phi, double c, double s) {
  double k1, k2;
  if (std::abs(phi) < 1e-4) {
    const double phi2 = phi * phi;
    k1 = phi * (0.5 - phi2 / 24);
    k2 = phi2 * (1.0 / 6 - phi2 / 120);
  } else {
    k1 = (1 - c) / phi;
    k2 = 1 - s / phi;
  }
  const Mat3 ax = cross_matrix(axis);
  return Mat3::Identity() + k1 * ax + k2 * ax * ax;
}

/// ψ of issue 10 §1: the signed angle about t̂_W from M = Rot(â, θ)·N_R (R's normal carried by
/// the tangent rotation of turn(), anti-parallel rule included) to N_W, in (−π, π]:
/// ψ = atan2(−M·B_W, M·N_W), B_W = t̂_W × N_W. `m` receives M.
inline double frame_roll(const Vec3& tr, const Vec3& tw, const Vec3& nr, const Vec3& nw,
                         Vec3* m = nullptr) {
  Vec3 axis;
  double angle = 0;
  const Vec3 carried = turn(tr, tw, axis, angle) ? rotate(axis, angle, nr) : nr;
  if (m) *m = carried;
  return std::atan2(-carried.dot(tw.cross(nw)), carried.dot(nw));
}

/// ∂ψ/∂p of frame_roll() given the Jacobians of t̂_R, t̂_W, N_R, N_W. Away from anti-parallel
/// tangents M is Rodrigues' minimal rotation M = c·N + k × N + (k·N)/(1 + c)·k, k = t̂_R × t̂_W,
/// c = t̂_R·t̂_W (frames.h minimal_rotation), differentiated as it stands; anti-parallel, the
/// axis of turn() is fixed and M = Rot(â, π)·N_R moves with N_R only. Then with
/// cos ψ = M·N_W, sin ψ = −M·B_W: ∂ψ = cos ψ·∂sin ψ − sin ψ·∂cos ψ (divided by cos² + sin²).
inline Vec3 frame_roll_gradient(const Vec3& tr, const Vec3& tw, const Vec3& nr, const Vec3& nw,
                                const Mat3& dtr, const Mat3& dtw, const Mat3& dnr,
                                const Mat3& dnw) {
  const double c = tr.dot(tw);
  const Vec3 k = tr.cross(tw);
  Vec3 m;
  Mat3 dm;
  if (k.norm() > parallel_tolerance || c > 0) {
    m = minimal_rotation(tr, tw, nr, nr);
    const Eigen::RowVector3d dc = tw.transpose() * dtr + tr.transpose() * dtw;
    const Mat3 dk = -cross_matrix(tw) * dtr + cross_matrix(tr) * dtw;
    const double kn = k.dot(nr);
    const Eigen::RowVector3d dkn = nr.transpose() * dk + k.transpose() * dnr;
    dm = nr * dc + c * dnr - cross_matrix(nr) * dk + cross_matrix(k) * dnr +
         k * (dkn / (1 + c) - (kn / ((1 + c) * (1 + c))) * dc) + (kn / (1 + c)) * dk;
  } else {
    Vec3 axis;
    double angle = 0;
    turn(tr, tw, axis, angle);
    const Mat3 rot = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    m = rot * nr;
    dm = rot * dnr;
  }
  const Vec3 bw = tw.cross(nw);
  const Mat3 dbw = -cross_matrix(nw) * dtw + cross_matrix(tw) * dnw;
  const double cosine = m.dot(nw), sine = -m.dot(bw);
  const Eigen::RowVector3d dcos = nw.transpose() * dm + m.transpose() * dnw;
  const Eigen::RowVector3d dsin = -(bw.transpose() * dm + m.transpose() * dbw);
  return ((cosine * dsin - sine * dcos) / (cosine * cosine + sine * sine)).transpose();
}

/// ∂p'/∂p of displacement()'s p' = R_p + F·(W_p − R_p) + Rot(ω)·[(1 + (s − 1)·F)·(p − R_p)]
/// with ω = ρ·F·θ·â (docs/jacobians.md):
///   J = ∂R_p + (W_p − R_p)·∂Fᵀ + F·(∂W_p − ∂R_p) + Rot·∂arm − [Rot·arm]×·J_l(ω)·∂ω,
///   ∂arm = (s − 1)·(p − R_p)·∂Fᵀ + (1 + (s − 1)·F)·(I − ∂R_p),
///   ∂ω = ρ·θ·â·∂Fᵀ + ρ·F·∂(θ·â),
/// J_l(ω) = I + (1 − cos φ)/φ·[â]× + (1 − sin φ/φ)·[â]×² the left Jacobian of the rotation
/// vector (Rot(ω + δ) ≈ Rot(J_l·δ)·Rot(ω)), and θ·â a function of c = t_R × t_W and
/// d = t_R·t_W: ∂(θ·â) = [d/(s² + d²)·ââᵀ + θ/s·(I − ââᵀ)]·∂c − s/(s² + d²)·â·∂d, s = |c|.
/// Parallel tangents (no rotation): ∂(θ·â) = ∂c/d, the limit. Anti-parallel (angle π about
/// the fixed axis of turn()): ∂(θ·â) = 0. No direction on either side: no rotation term.
/// With dd.keyed (wires with keys or frames), arm₀ is first rolled: arm₀ ← Rot(t̂_R, ρ·F·roll)·
/// [(1 + (s − 1)·F)·(p − R_p)], ∂ by the left Jacobian of ω_t = ρ·F·roll·t̂_R, and ∂s enters ∂a.
inline Mat3 displacement_jacobian(const Vec3& p, const Vec3& rp, const Vec3& wp, const Vec3& tr,
                                  const Vec3& tw, double f, double scale, double rotation,
                                  const DisplacementDerivatives& dd, double roll = 0,
                                  const Turned* turned = nullptr) {
  // The turn's angle and its φ's cosine and sine: displacement()'s where it reports them.
  const bool reuse = turned && turned->turned;
  const Mat3 I = Mat3::Identity();
  const Vec3 v = p - rp;
  const double a = 1 + (scale - 1) * f;
  Vec3 arm0 = a * v;
  Mat3 darm0 = (scale - 1) * v * dd.falloff.transpose() + a * (I - dd.closest);
  if (dd.keyed) {
    // Scale keys: ∂a = (s − 1)·∂F + F·∂s. Roll: arm₀ ← Rot(ω_t)·arm₀ with ω_t = φ_t·t̂_R,
    // φ_t = ρ·F·roll, ∂ω_t = t̂_R·∂φ_tᵀ + φ_t·∂t̂_R (the rotation by its left Jacobian).
    darm0 += f * v * dd.scale.transpose();
    if (rotation > 0 && tr.squaredNorm() > 0) {
      const double phi = rotation * f * roll;
      const double cphi = std::cos(phi), sphi = std::sin(phi);
      const Mat3 rot = rotation_matrix(tr, cphi, sphi);
      const Vec3 turned = rot * arm0;
      const Mat3 domega =
          tr * (rotation * roll * dd.falloff + rotation * f * dd.roll).transpose() +
          phi * dd.reference_direction;
      darm0 = rot * darm0 - cross_matrix(turned) * left_jacobian(tr, phi, cphi, sphi) * domega;
      arm0 = roll != 0 ? rotate(tr, cphi, sphi, arm0) : arm0;
    }
  }
  Mat3 j = dd.closest + (wp - rp) * dd.falloff.transpose() + f * (dd.deformed - dd.closest);
  if (!(rotation > 0) || tr.squaredNorm() == 0 || tw.squaredNorm() == 0) return j + darm0;
  const Vec3 c = tr.cross(tw);
  const double sine = c.norm(), cosine = tr.dot(tw);
  const Mat3 dc =
      -cross_matrix(tw) * dd.reference_direction + cross_matrix(tr) * dd.deformed_direction;
  if (!(sine > parallel_tolerance)) {
    if (cosine > 0) {
      // No rotation (θ = 0); ω ≈ ρ·F·c/d to first order.
      const Mat3 domega = (rotation * f / cosine) * dc;
      return j + darm0 - cross_matrix(arm0) * domega;
    }
    // Anti-parallel: angle π about turn()'s fixed axis; only F moves φ.
    Vec3 axis;
    double angle = 0;
    turn(tr, tw, axis, angle);
    const double phi = rotation * angle * f;
    const double cphi = reuse ? turned->c : std::cos(phi), sphi = reuse ? turned->s : std::sin(phi);
    const Vec3 arm = rotate(axis, cphi, sphi, arm0);
    const Mat3 rot = rotation_matrix(axis, cphi, sphi);
    // ∂(Rot(φ·â)·arm0)/∂φ = â × (Rot·arm0) for a fixed axis.
    return j + rot * darm0 + axis.cross(arm) * (rotation * angle) * dd.falloff.transpose();
  }
  const Vec3 axis = c / sine;
  const double angle = reuse ? turned->angle : std::atan2(sine, cosine);
  const double phi = rotation * angle * f;
  const double cphi = reuse ? turned->c : std::cos(phi), sphi = reuse ? turned->s : std::sin(phi);
  const Mat3 rot = rotation_matrix(axis, cphi, sphi);
  const Vec3 arm = rot * arm0;
  const double q = sine * sine + cosine * cosine;
  const Mat3 aa = axis * axis.transpose();
  const Eigen::RowVector3d dcos =
      tw.transpose() * dd.reference_direction + tr.transpose() * dd.deformed_direction;
  const Mat3 dtheta_axis =
      (cosine / q * aa + angle / sine * (I - aa)) * dc - (sine / q) * axis * dcos;
  const Mat3 domega =
      (rotation * angle) * axis * dd.falloff.transpose() + rotation * f * dtheta_axis;
  return j + rot * darm0 - cross_matrix(arm) * left_jacobian(axis, phi, cphi, sphi) * domega;
}

/// Blends d[0..n): biased p' = p + Σ Δ_i |Δ_i|^m / Σ |Δ_i|^m skipping |Δ_i| < skip (all
/// skipped: 0); sum Σ Δ_i; max Σ Δ_i shortened to max_i |Δ_i|. Weights are taken relative to
/// the largest |Δ_i| so |Δ|^m neither overflows nor underflows.
inline Vec3 blend(const Vec3* d, std::size_t n, Blend mode, double m, double skip) {
  if (n == 1 && mode != Blend::biased) return d[0];
  if (n == 1) {
    // Biased, one displacement (most bound points): w = 1, so the loops below give
    // (0 + 1·Δ)/1, or 0 when skipped; the same operations, so the same bits (−0 included).
    const double length = d[0].norm();
    if (!(length >= skip) || length == 0) return Vec3::Zero();
    return (Vec3::Zero() + 1.0 * d[0]) / 1.0;
  }
  Vec3 sum = Vec3::Zero();
  double largest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sum += d[i];
    largest = std::max(largest, d[i].norm());
  }
  switch (mode) {
    case Blend::sum:
      return sum;
    case Blend::max: {
      const double length = sum.norm();
      return length > largest ? Vec3(sum * (largest / length)) : sum;
    }
    case Blend::biased:
      break;
  }
  if (!(largest >= skip) || largest == 0) return Vec3::Zero();
  Vec3 num = Vec3::Zero();
  double den = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double length = d[i].norm();
    if (length < skip) continue;
    const double w = length == largest ? 1.0 : std::pow(length / largest, m);  // pow(1, m) = 1
    num += w * d[i];
    den += w;
  }
  return num / den;
}

/// ∂/∂p of blend(d[0..n)) given dd[i] = ∂Δ_i/∂p (the same skip rule):
///  sum: Σ ∂Δ_i;
///  biased: Σ_i (w_i/Σw)·[I + m·(Δ_i − B)·Δ_iᵀ/|Δ_i|²]·∂Δ_i, w_i = |Δ_i|^m, B the blend
///    (all skipped: 0);
///  max: where |S| > L = max |Δ_i| (S = Σ Δ_i, k the largest): (L/|S|)(I − ŜŜᵀ)·∂S +
///    Ŝ·Δ̂_kᵀ·∂Δ_k, else ∂S.
inline Mat3 blend_jacobian(const Vec3* d, const Mat3* dd, std::size_t n, Blend mode, double m,
                           double skip) {
  if (n == 1 && mode != Blend::biased) return dd[0];
  Vec3 sum = Vec3::Zero();
  Mat3 dsum = Mat3::Zero();
  double largest = 0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sum += d[i];
    dsum += dd[i];
    const double length = d[i].norm();
    if (length > largest) {
      largest = length;
      k = i;
    }
  }
  switch (mode) {
    case Blend::sum:
      return dsum;
    case Blend::max: {
      const double length = sum.norm();
      if (!(length > largest)) return dsum;
      const Vec3 s = sum / length;
      return (largest / length) * (dsum - s * (s.transpose() * dsum)) +
             s * ((d[k] / largest).transpose() * dd[k]);
    }
    case Blend::biased:
      break;
  }
  if (!(largest >= skip) || largest == 0) return Mat3::Zero();
  Vec3 num = Vec3::Zero();
  double den = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double length = d[i].norm();
    if (length < skip) continue;
    const double w = length == largest ? 1.0 : std::pow(length / largest, m);  // pow(1, m) = 1
    num += w * d[i];
    den += w;
  }
  const Vec3 b = num / den;
  Mat3 j = Mat3::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double length = d[i].norm();
    if (length < skip) continue;
    const double w = length == largest ? 1.0 : std::pow(length / largest, m);  // pow(1, m) = 1
    j += (w / den) * (dd[i] + (m / (length * length)) * (d[i] - b) * (d[i].transpose() * dd[i]));
  }
  return j;
}

/// Consecutive points whose box bind_points shows a deformer's `group` hook.
constexpr std::size_t kBindGroup = 32;

/// Whether F has the hook group(lo, hi) (bind_points).
template <class F, class = void>
struct HasGroupHook : std::false_type {};
template <class F>
struct HasGroupHook<F, std::void_t<decltype(std::declval<F&>().group(Vec3(), Vec3()))>>
    : std::true_type {};

/// Runs influences_of(i, p, out) for every point (appending its influences to out) in
/// parallel chunks and assembles the binding, influences sorted by point. When influences_of
/// has a member group(lo, hi), it is called before each run of kBindGroup consecutive points
/// with their bounding box, on a copy of influences_of per chunk (its state for the group: the
/// sources that cannot reach any point of the box, skipped for all of them). Between blocks of
/// chunks it reports progress ("binding") and checks for cancellation (run_options.h).
/// Memory: each chunk gathers into a buffer reused from block to block (no growth, no fresh
/// pages after the first blocks) that is appended to the binding after its block; the
/// binding's capacity is twice the extrapolation from the influences per point so far, so
/// influences spread not too unevenly are copied once and written to fresh memory once.
template <class F>
Binding bind_points(ConstPointsView points, const RunOptions& run, std::uint64_t fingerprint,
                    F influences_of) {
  Binding b;
  b.fingerprint = fingerprint;
  const std::size_t n = static_cast<std::size_t>(points.rows());
  if (n > 0xffffffffu) throw Error("cannot bind more than 2^32 − 1 points");
  // Checked before the parallel loop, which must not throw: the first non-finite point.
  std::size_t bad = n;
#pragma omp parallel for reduction(min : bad) if (n > 65536)
  for (std::size_t i = 0; i < n; ++i)
    if (!points.row(static_cast<Eigen::Index>(i)).allFinite()) bad = std::min(bad, i);
  if (bad < n) throw Error("bind: point " + std::to_string(bad) + " is not finite");
  b.rest.resize(points.rows(), 3);
  memory::advise_huge_pages(b.rest.data(), 3 * n * sizeof(double));
  b.offsets.reserve(n + 1);
  memory::advise_huge_pages(b.offsets.data(), (n + 1) * sizeof(std::size_t));
  b.offsets.resize(n + 1);
  b.offsets[0] = 0;
  // A block (the step of progress and cancellation): an eighth of the chunks of 1024 points, at
  // least 32 and at most 128 (tens of ms), so that a bind reports progress several times. On a
  // million points blocks of 32 waited at four times as many barriers, and grew the influence
  // list more often (bind on 2 threads 144–147 → 128–132 ms with 128, on 1 248–250 → 225–232;
  // 512 chunks a block: 1 thread 318).
  const std::size_t chunk = 1024;
  const std::size_t chunks = (n + chunk - 1) / chunk;
  const std::size_t block = std::clamp<std::size_t>(chunks / 8, 32, 128);
  std::vector<Padded<std::vector<Influence>>> parts(std::min(chunks, block));
  for (std::size_t c0 = 0; c0 < chunks; c0 += block) {
    run.check_cancel();
    if (chunks > block)
      run.report(static_cast<double>(c0) / static_cast<double>(chunks), "binding");
    const std::size_t c1 = std::min(chunks, c0 + block);
#pragma omp parallel for schedule(dynamic, 1) if (c1 - c0 > 1)
    for (std::size_t c = c0; c < c1; ++c) {
      std::vector<Influence>& part = parts[c - c0].value;
      part.clear();
      const std::size_t end = std::min(n, (c + 1) * chunk);
      const Eigen::Index first = static_cast<Eigen::Index>(c * chunk);
      b.rest.middleRows(first, static_cast<Eigen::Index>(end) - first) =
          points.middleRows(first, static_cast<Eigen::Index>(end) - first);
      F of = influences_of;  // this chunk's copy: the group hook's state
      for (std::size_t g0 = c * chunk; g0 < end; g0 += kBindGroup) {
        const std::size_t g1 = std::min(end, g0 + kBindGroup);
        if constexpr (HasGroupHook<F>::value) {
          Vec3 lo = points.row(static_cast<Eigen::Index>(g0)).transpose(), hi = lo;
          for (std::size_t i = g0 + 1; i < g1; ++i) {
            lo = lo.cwiseMin(points.row(static_cast<Eigen::Index>(i)).transpose());
            hi = hi.cwiseMax(points.row(static_cast<Eigen::Index>(i)).transpose());
          }
          of.group(lo, hi);
        }
        for (std::size_t i = g0; i < g1; ++i) {
          const std::size_t before = part.size();
          of(static_cast<std::uint32_t>(i),
             Vec3(points.row(static_cast<Eigen::Index>(i)).transpose()), part);
          b.offsets[i + 1] = part.size() - before;  // the count, summed below
        }
      }
    }
    std::size_t needed = b.influences.size();
    for (std::size_t c = c0; c < c1; ++c) needed += parts[c - c0].value.size();
    if (needed > b.influences.capacity()) {
      const double done = static_cast<double>(std::min(n, c1 * chunk));
      // Twice the projection: the capacity past the size is never touched, so it costs address
      // space only, while a projection short of the end copies the whole list on one thread
      // (1.125× fell short on the benchmark's sphere, denser at the equator: 42 MB copied at
      // three quarters of the bind). The influences so far are copied into storage advised
      // before the copy touches it (reserve_huge): a plain reserve() then advice was 48 of the
      // bind's 60 serial ms.
      const double projected = 2.0 * static_cast<double>(needed) * static_cast<double>(n) / done;
      memory::reserve_huge(b.influences,
                           std::max(needed, std::min(static_cast<std::size_t>(projected), 8 * needed)));
    }
    for (std::size_t c = c0; c < c1; ++c)
      b.influences.insert(b.influences.end(), parts[c - c0].value.begin(),
                          parts[c - c0].value.end());
  }
  run.check_cancel();
  for (std::size_t i = 0; i < n; ++i) b.offsets[i + 1] += b.offsets[i];
  if (chunks > block) run.report(1.0, "binding");
  return b;
}

/// Deforms every bound point: out_i = p_i + blend(Δ_1 … Δ_k) over its influences, with
/// Δ = delta(p_i, influence); unbound points are copied. With `jacobians`, also
/// jacobians[i] = I + blend_jacobian(…) with Δ = delta_jacobian(p_i, influence, J_k) and
/// J_k = ∂(p_i + Δ)/∂p_i (I at unbound points); delta_jacobian must return what delta does,
/// bit for bit. Parallel over points.
template <class Delta, class DeltaJacobian>
void deform_points(const Binding& b, PointsView out, Mat3* jacobians, Blend mode, double m,
                   double skip, Delta delta, DeltaJacobian delta_jacobian) {
  const Eigen::Index n = static_cast<Eigen::Index>(b.point_count());
  if (!jacobians) {
#pragma omp parallel if (n > 1024)
    {
      std::vector<Vec3> deltas;
#pragma omp for schedule(dynamic, 1024)
      for (Eigen::Index i = 0; i < n; ++i) {
        const Vec3 p = b.rest.row(i).transpose();
        const std::size_t k0 = b.offsets[static_cast<std::size_t>(i)],
                          k1 = b.offsets[static_cast<std::size_t>(i) + 1];
        if (k0 == k1) {
          out.row(i) = p.transpose();
          continue;
        }
        deltas.clear();
        for (std::size_t k = k0; k < k1; ++k) deltas.push_back(delta(p, b.influences[k]));
        out.row(i) = (p + blend(deltas.data(), deltas.size(), mode, m, skip)).transpose();
      }
    }
    return;
  }
#pragma omp parallel if (n > 1024)
  {
    std::vector<Vec3> deltas;
    std::vector<Mat3> dd;
#pragma omp for schedule(dynamic, 1024)
    for (Eigen::Index i = 0; i < n; ++i) {
      const Vec3 p = b.rest.row(i).transpose();
      const std::size_t k0 = b.offsets[static_cast<std::size_t>(i)],
                        k1 = b.offsets[static_cast<std::size_t>(i) + 1];
      if (k0 == k1) {
        out.row(i) = p.transpose();
        jacobians[i] = Mat3::Identity();
        continue;
      }
      deltas.clear();
      dd.clear();
      for (std::size_t k = k0; k < k1; ++k) {
        Mat3 j;
        deltas.push_back(delta_jacobian(p, b.influences[k], j));
        dd.push_back(j - Mat3::Identity());
      }
      out.row(i) = (p + blend(deltas.data(), deltas.size(), mode, m, skip)).transpose();
      jacobians[i] =
          Mat3::Identity() + blend_jacobian(deltas.data(), dd.data(), deltas.size(), mode, m, skip);
    }
  }
}

/// Checks that a binding can be deformed into out by the deformer with `fingerprint`
/// (BoundDeformer::bind_fingerprint): any other binding is refused before a single read.
inline void check_binding(const Binding& b, const PointsView& out, std::uint64_t fingerprint) {
  if (b.fingerprint != fingerprint)
    throw Error(
        "deform: the binding was made by another deformer, or before a change of this one's "
        "reference set, radius, falloff or mode: bind again");
  if (static_cast<std::size_t>(out.rows()) != b.point_count())
    throw Error("deform: output has " + std::to_string(out.rows()) +
                " points but the binding has " + std::to_string(b.point_count()));
  if (b.offsets.size() != b.point_count() + 1) throw Error("deform: malformed binding (offsets)");
}

}  // namespace warpkit::local
