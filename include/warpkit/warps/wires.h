#pragma once
/// \file wires.h
/// Wires (Singh & Fiume 1998): curves R drawn on a model, each with a deformed copy W; a point
/// p near R follows W. With u* the parameter of the point of R closest to p (exact global
/// minimum, curves/closest_point.h), R_p = R(u*), W_p = W(u*), t_R = R'(u*), t_W = W'(u*):
///   F  = f(|p − R_p| / r)
///   p' = R_p + F·(W_p − R_p) + Rot(â, ρ·θ·F)·[(1 + (s − 1)·F)·(p − R_p)]
/// θ = atan2(|t̂_R × t̂_W|, t̂_R·t̂_W), â = unit(t_R × t_W); parallel: no rotation;
/// anti-parallel: π about unit(t̂_R × e), e the axis of the smallest |t̂_R| component.
/// At a corner of R (interior polyline vertex, C⁰ knot, seam of a closed polyline) hit by the
/// closest point, t_R = unit((1 − t)·d₁ + t·d₂), t = (v·d₁)/(v·d₁ − v·d₂) (½ if the
/// denominator is 0), v = p − R_p, and t_W likewise from W's directions d₁', d₂'.
/// Several wires blend by Blend (binding.h).
///
/// Keys and frames along a wire (issue 10 §1; docs/frames.md): with t* the arc-length fraction
/// of R at u*, k_r the radius keys, s(t) the scale keys (replacing s), τ the twist keys and ψ
/// the roll of W's frame against R's (0 with frame tangent; see WireFrame::rmf):
///   F  = f(|p − R_p| / (r·k_r(t*)))
///   p' = R_p + F·(W_p − R_p) + Rot(â, ρ·F·θ)·Rot(t̂_R, ρ·F·(ψ + τ(t*)))·[(1 + (s(t*) − 1)·F)·(p − R_p)]
/// Points within r·max(k_r) of R are candidates. Bind time: radius keys, frame and up (the
/// binding caches t*, F and R's frame); deform time: twist keys, scale keys, deformed_up.
///
/// Jacobian (deform with `jacobians`; docs/jacobians.md): with v = p − R_p and
///   g = ∂u*/∂p = R'ᵀ / (|R'|² − v·R'')   (the stationarity condition (R(u*) − p)·R'(u*) = 0)
/// ∂R_p = R'·gᵀ, ∂W_p = W'·gᵀ, ∂t̂_R = (I − t̂_R t̂_Rᵀ)·R''/|R'|·gᵀ (t̂_W likewise), ∂F = f'(x)·v̂ᵀ/r
/// (holder term: f'(x)·∂(v·h/h·h), both closest points moving), and the displacement's chain
/// rule (rotation by its left Jacobian). g = 0 at ends of open curves and at corners, where the
/// closest point stays put; at a corner t̂_R, t̂_W follow the corner rule's
/// ∂t = (a·d₂ − b·d₁)ᵀ/(a − b)², a = v·d₁, b = v·d₂.
/// Where the denominator is ≤ 1e-12·|R'|² (p at a centre of curvature: u* not differentiable)
/// g = 0 too: J is that of the map with u* held (exactly I for W = R, s = 1).
/// \cite singh1998wires

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "warpkit/core/binding.h"
#include "warpkit/core/falloff.h"
#include "warpkit/core/keys.h"
#include "warpkit/curves/closest_point.h"
#include "warpkit/curves/frames.h"

namespace warpkit {

/// The frames a wire compares to roll W about itself (rig field `frame`, issue 10 §1).
enum class WireFrame {
  tangent,  ///< ψ = 0: W rolls only by its twist keys (today's wires without them)
  /// R and W each carry a rotation-minimising frame (frames.h; closed curves with the closing
  /// roll); ψ(t) is the signed angle about t̂_W from Rot(â, θ)·N_R to N_W, lifted continuously
  /// along the wire from its value in (−π, π] at t = 0.
  rmf,
};

/// The parameters of one wire.
struct WireOptions {
  double radius = 1.0;    ///< r > 0, radius of influence, model units (rig: required)
  double scale = 1.0;     ///< s, scale of the offset p − R_p at F = 1 (finite)
  double rotation = 1.0;  ///< ρ ∈ [0, 1]: 0 translates only, 1 turns t_R fully onto t_W
  Falloff falloff = Falloff::smooth;
  /// Optional holder curve H: with h = H(R_p) − R_p (H's point closest to R_p) and v = p − R_p,
  /// x = max(|v| / r, v·h / h·h), so the influence reaches zero on the plane through H(R_p)
  /// normal to h, on the holder's side only (v·h ≤ 0 leaves x = |v| / r); where R touches H
  /// (h = 0) points do not move.
  std::optional<Curve> holder;
  /// τ(t), radians (unbounded): the extra roll of W about its tangent at arc-length fraction t
  /// of R. None: 0.
  std::optional<KeyTrack> twist_keys;
  WireFrame frame = WireFrame::tangent;
  /// frame rmf only: R's N₀ = unit(up − (up·T₀)T₀); none: the world axis least aligned with T₀.
  std::optional<Vec3> up;
  /// frame rmf only: W's N₀ likewise; none: Rot(â₀, θ₀)·N_R(0), so an untwisted W has ψ(0) = 0.
  std::optional<Vec3> deformed_up;
  /// k_r(t) > 0, a factor multiplying the radius at arc-length fraction t of R. None: 1.
  std::optional<KeyTrack> radius_keys;
  /// s(t), replacing `scale` (which must then stay 1). None: `scale` everywhere.
  std::optional<KeyTrack> scale_keys;
};

/// One wire: reference R (fixed at bind time), deformed W (same structure), options.
struct Wire {
  Curve reference;
  Curve deformed;
  WireOptions options;
};

/// Options shared by all wires of a deformer.
struct WiresOptions {
  Blend blend = Blend::biased;
  double localization = 1.0;  ///< m > 0 of the biased blend
};

/// The binding of points to wires (binding.h).
using WiresBinding = Binding;

class WireDeformer final : public BoundDeformer {
 public:
  /// \throw InputError (file "<wires>", path `wires[i].field`) on an empty wire list,
  /// radius ≤ 0, rotation outside [0, 1], non-finite scale, localization ≤ 0, a deformed curve
  /// whose structure differs from its reference (check_same_structure), a reference
  /// polyline with a zero-length segment, a radius key ≤ 0 (`radius_keys[k][1]`), scale ≠ 1
  /// with scale keys (`scale_keys`), up or deformed_up without frame rmf, or a zero up or
  /// deformed_up or one nearly parallel to its curve's start tangent (|û·T₀| > 0.999).
  explicit WireDeformer(std::vector<Wire> wires, WiresOptions options = {});

  std::size_t wire_count() const { return wires_.size(); }
  const Wire& wire(std::size_t i) const { return wires_[i].wire; }
  const WiresOptions& options() const { return options_; }

  /// Replaces wire i's deformed curve; existing bindings stay valid (R does not move).
  /// \throw InputError as check_same_structure or a deformed_up nearly parallel to the new
  /// curve's start tangent; std::out_of_range for a bad index.
  void set_deformed(std::size_t wire, Curve deformed);

  /// Frames along wire i for drawing (`warpkit render --frames`): at `per_span` ≥ 2 parameters
  /// per span of R (ends included), R's frame (its RMF: from `up` with frame rmf, else from the
  /// default up) and its image under the wire at F = 1 on W: the point W(u), the tangent
  /// Rot(â, ρ·θ)·t̂_R and the normal and binormal turned by Rot(â, ρ·θ)·Rot(t̂_R, ρ·(ψ + τ(t))).
  /// Empty where R has zero length. \throw std::out_of_range for a bad index.
  std::vector<std::pair<Frame, Frame>> frames(std::size_t wire, int per_span) const;

  /// Closest points of every point on every wire's reference within its radius.
  WiresBinding bind(ConstPointsView points, const RunOptions& run = {}) const override;
  /// Evaluates W at the bound parameters and blends (and, with `jacobians`, ∂p'/∂p).
  /// \throw Error on a foreign or stale binding.
  void deform(const WiresBinding& binding, PointsView out,
              Mat3* jacobians = nullptr) const override;

  std::string type() const override { return "wires"; }

 private:
  struct WireData {
    Wire wire;
    std::shared_ptr<const CurveTree> tree;    ///< over wire.reference
    std::shared_ptr<const CurveTree> holder;  ///< over the holder, if any
    /// R's arc length (t*, cached by every binding).
    std::shared_ptr<const ArcLength> length;
    /// frame rmf: R's and W's frames, and ψ lifted along the wire: per span, its values at
    /// local t = j/n, j = 0..n (the branch a point's ψ is taken nearest to).
    std::shared_ptr<const RotationMinimizingFrame> reference_frame, deformed_frame;
    std::vector<std::vector<double>> roll_table;
  };
  /// W's frame and the lifted ψ table of wire d (frame rmf), from d.wire.deformed.
  static void build_deformed_frame(WireData& d, std::size_t index);
  /// ψ at a bound influence and its frames (frame rmf): the principal value on the lifted branch.
  double roll_of(const WireData& d, const Influence& inf, const Vec3& tw, const Vec3& nw) const;
  std::vector<WireData> wires_;
  WiresOptions options_;
  double skip_ = 0;  ///< 1e-12 × scale of all reference control points
};

}  // namespace warpkit
