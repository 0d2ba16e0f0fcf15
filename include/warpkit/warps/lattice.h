#pragma once
/// \file lattice.h
/// Free-form lattices: space moves with the points of a deformed l × m × n grid (issue 14 §1).
///  - bezier: Sederberg & Parry's trivariate Bernstein FFD \cite sederberg1986ffd; points
///    outside the lattice box do not move;
///  - bspline, cardinal, catmull_rom, linear: as Blender's Lattice modifier — the displacements
///    of the lattice points are interpolated with 4-tap uniform weights per axis in index space,
///    taps beyond the grid clamped to its boundary point, so an undeformed lattice is exactly
///    the identity and outside the box the boundary displacement carries on.
/// Exact Jacobians; the inverse is Newton's (newton_inverse in core/warp.h). Wrap one in
/// MapWarp<Lattice> for batches. See docs/lattice.md.

#include <array>
#include <optional>
#include <vector>

#include "warpkit/core/warp.h"

namespace warpkit {

/// How a lattice turns its points into a map (rig field `interpolation`).
enum class LatticeInterpolation {
  bezier,       ///< Sederberg–Parry: Bernstein polynomials of degree (l−1, m−1, n−1)
  bspline,      ///< uniform cubic B-spline weights (Blender's default)
  cardinal,     ///< cardinal spline with Blender's tension: tangents 0.71·(P₊₁ − P₋₁)
  catmull_rom,  ///< cardinal spline with tangents 0.5·(P₊₁ − P₋₁)
  linear,       ///< trilinear between the two nearest points per axis
};

/// "bezier", "bspline", … (the rig file's names).
const char* interpolation_name(LatticeInterpolation interpolation);

/// A lattice with origin o, axes a₀, a₁, a₂ and divisions [l, m, n]. Undeformed point (i, j, k):
///   P⁰ᵢⱼₖ = o + (i/(l−1))·a₀ + (j/(m−1))·a₁ + (k/(n−1))·a₂,
/// stored at index i + l·(j + m·k) (i fastest). Lattice coordinates (s, t, u) of p solve
/// p = o + s·a₀ + t·a₁ + u·a₂; index coordinates are x = ((l−1)s, (m−1)t, (n−1)u).
/// With displacements Dᵢⱼₖ = Pᵢⱼₖ − P⁰ᵢⱼₖ:
///  - bezier, for s, t, u ∈ [0, 1]:  p' = Σᵢⱼₖ Bᵢ^(l−1)(s) Bⱼ^(m−1)(t) Bₖ^(n−1)(u) Pᵢⱼₖ
///    (Sederberg & Parry 1986), evaluated as p + Σ B B B·Dᵢⱼₖ — the same map, since the
///    Bernstein polynomials reproduce the undeformed grid's linear function of (s, t, u) — so
///    an undeformed lattice is the identity bit for bit; outside the box p' = p. The map jumps
///    across the box's faces wherever the boundary points are displaced (check_domain).
///  - the 4-tap kinds: per axis c = ⌊x⌋, τ = x − c, weights w₀..w₃(τ) on taps c − 1 .. c + 2,
///    each tap index clamped to [0, l − 1] (Blender's lattice_deform):
///      p' = p + Σ w_a(τ₀) w_b(τ₁) w_c(τ₂) · D[clamp(c₀−1+a), clamp(c₁−1+b), clamp(c₂−1+c)].
///    More than one cell outside the grid on an axis every tap is the boundary point.
/// J = I + Σ Dᵢⱼₖ ⊗ ∇ₓ(weights)ᵀ · diag(l−1, m−1, n−1) · A⁻¹, A = [a₀ a₁ a₂]; det J ≤ 0 folds.
class Lattice {
 public:
  struct Options {
    Vec3 origin = Vec3::Zero();  ///< lattice point (0, 0, 0), model units
    std::array<Vec3, 3> axes = {
        Vec3::UnitX(), Vec3::UnitY(),
        Vec3::UnitZ()};                        ///< a₀, a₁, a₂:
                                               ///< the box's edge vectors, model units; independent
    std::array<int, 3> divisions = {2, 2, 2};  ///< l, m, n points per axis, each 2 … 64
    std::vector<Vec3> points;  ///< the l·m·n deformed points (i fastest); empty = undeformed
    LatticeInterpolation interpolation = LatticeInterpolation::bspline;
  };
  static constexpr const char* type_name = "lattice";
  /// Most points per axis (Blender's limit too); a 64³ lattice has 262144 points.
  static constexpr int max_divisions = 64;

  /// \throw InputError (file "<lattice>", path the field) on divisions outside [2, 64], a
  /// points count other than l·m·n, non-finite values, or axes that are not linearly
  /// independent (|det A| ≤ 1e-12·|a₀||a₁||a₂|).
  explicit Lattice(Options options);
  const Options& options() const { return options_; }

  /// The undeformed points P⁰, l·m·n of them, i fastest.
  const std::vector<Vec3>& reference() const { return reference_; }
  /// The deformed points P (the undeformed ones where options.points is empty).
  std::vector<Vec3> deformed() const;
  /// True when every deformed point equals its undeformed one (the map is the identity).
  bool undeformed() const { return undeformed_; }

  /// Index coordinates x of p (see above).
  Vec3 index_coordinates(const Vec3& p) const { return to_index_ * (p - options_.origin); }

  Vec3 apply(const Vec3& p) const;
  Mat3 jacobian(const Vec3& p) const;
  /// Newton from the seed p − (D(p) − p) (newton_inverse); none where it does not converge.
  std::optional<Vec3> inverse(const Vec3& p) const;
  /// folded (a warning): points where det J ≤ 0; for bezier also points outside the box,
  /// within one cell of it, next to a displaced part of its boundary (the map jumps there:
  /// the points inside move, these do not, and a surface crossing the face tears).
  DomainReport check_domain(ConstPointsView in) const;

 private:
  /// Value (and gradient in index coordinates) of the displacement interpolant at x.
  Vec3 displacement(const Vec3& x, Mat3* gradient) const;
  Vec3 bezier_displacement(const Vec3& lattice, Mat3* gradient) const;
  Vec3 tap_displacement(const Vec3& x, Mat3* gradient) const;
  const Vec3& shift(int i, int j, int k) const {
    return shift_[static_cast<std::size_t>(i + options_.divisions[0] *
                                                   (j + options_.divisions[1] * k))];
  }

  Options options_;
  std::vector<Vec3> reference_;
  std::vector<Vec3> shift_;  ///< Dᵢⱼₖ = Pᵢⱼₖ − P⁰ᵢⱼₖ
  /// shift_ as doubles, each row along a₀ padded with clamped copies: i = −2 … l + 2 at
  /// 3·((l + 5)·(j + m·k) + i + 2), so the 4 taps of apply are 12 contiguous doubles.
  std::vector<double> padded_;
  Mat3 to_index_;    ///< diag(l−1, m−1, n−1)·A⁻¹
  Mat3 to_lattice_;  ///< A⁻¹
  bool undeformed_ = true;
};

}  // namespace warpkit
