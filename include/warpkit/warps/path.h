#pragma once
/// \file path.h
/// The path deformer (issue 10 §2): lays an object along a curve. With the object axes
/// (a, b, c) = (x, y, z), (y, z, x) or (z, x, y) for axis x, y, z, d = p − origin,
/// α = d_a, β = d_b, γ = d_c:
///   σ  = offset + stretch·α                         (mode keep_length)
///   σ  = offset + stretch·L·(α − lo)/(hi − lo)      (mode fit)
///   p' = C(σ) + k(σ/L)·Rot(T(σ), τ(σ/L))·(β·N(σ) + γ·B(σ))
/// C(σ) the curve at arc length σ, (T, N, B) its frame (rotation-minimising, Frenet or `up`),
/// τ the twist keys (radians), k the scale keys; with volume keep the cross-section is further
/// scaled by 1/√λ, λ = dσ/dα. Beyond the ends of an open curve it continues along the end
/// tangent with the end frame; a closed curve wraps σ modulo L.
///
/// C, T and N come from a table on a uniform arc-length grid (per smooth piece between corners)
/// built with error control: u(σ) by cubic Hermite interpolation (du/dσ = 1/|C'|), accurate to
/// 1e-11·L along the curve; N by one double-reflection step from the grid node before σ,
/// accurate to 1e-10 rad. Deforming costs one curve evaluation per point, no search.
/// \cite wang2008rmf (frames), \cite barr1984global (the bend it generalises)

#include <cstdint>
#include <memory>
#include <optional>

#include "warpkit/core/keys.h"
#include "warpkit/core/warp.h"
#include "warpkit/curves/curve.h"
#include "warpkit/warps/axis_frame.h"

namespace warpkit {

/// Where along the curve the object's axis coordinate lands (rig field `mode`).
enum class PathMode {
  keep_length,  ///< σ = offset + stretch·α
  fit,          ///< σ = offset + stretch·L·(α − lo)/(hi − lo): [lo, hi] spans the curve
};

/// The frame carried along the curve (rig field `frame`).
enum class PathFrame {
  rmf,     ///< rotation-minimising (N₀ from `up`): never flips
  frenet,  ///< N along the curvature (undefined where it vanishes: an error)
  up,      ///< N = unit(up − (up·T)T) at every point (Blender's rule; flips where T ∥ up)
};

/// Whether the cross-section compensates the axial stretch (rig field `volume`).
enum class PathVolume {
  none,  ///< no compensation
  keep,  ///< cross-section scaled by 1/√λ: on a straight path det J = k²
};

class Path {
 public:
  struct Options {
    Axis axis = Axis::x;         ///< a: the object axis laid along the curve
    Vec3 origin = Vec3::Zero();  ///< model units
    PathMode mode = PathMode::keep_length;
    double offset = 0;  ///< arc length where α = 0 (keep_length) or α = lo (fit) lands, model units
    double stretch = 1;  ///< > 0: arc length per unit of α (keep_length), or a factor (fit)
    std::optional<AxisRange> range;  ///< [lo, hi], hi > lo, model units: required with fit only
    std::optional<Vec3> up;          ///< rmf: N₀ from it; up: N everywhere. Default e_b
    PathFrame frame = PathFrame::rmf;
    /// rmf on a closed curve: add the roll −φ·t so the frame is periodic. Default: true on
    /// closed curves; only closed curves with frame rmf may set it.
    std::optional<bool> close_frame;
    std::optional<KeyTrack> twist_keys;  ///< τ(t), radians; none: 0
    std::optional<KeyTrack> scale_keys;  ///< k(t) ≥ 0, a factor; none: 1
    PathVolume volume = PathVolume::none;
  };
  static constexpr const char* type_name = "path";

  /// Builds the arc-length and frame table of `curve`.
  /// \throw InputError (file "<path>", path the field) for a zero-length curve ("curve"),
  /// stretch ≤ 0, a missing range in fit mode or one with hi ≤ lo, a range outside fit mode,
  /// a zero `up`, `up` nearly parallel to T₀ (|û·T₀| > 0.999, rmf), `up` with frame frenet,
  /// close_frame outside rmf on a closed curve, negative scale keys.
  Path(Curve curve, Options options);

  const Curve& curve() const;
  const Options& options() const { return options_; }
  /// L, model units.
  double length() const;

  Vec3 apply(const Vec3& p) const;
  /// Exact: ∂p'/∂β = m·N_τ, ∂p'/∂γ = m·B_τ, ∂p'/∂α = λ·∂p'/∂σ with the frame's derivatives
  /// (rmf N' = −(N·T')T; Frenet and up by differentiating their definitions).
  Mat3 jacobian(const Vec3& p) const;
  /// Newton on apply/jacobian seeded with the closest point of the curve to p (its arc length
  /// and the offsets along N and B there). A closed curve's preimage has σ ∈ [0, L). None where
  /// Newton does not converge.
  std::optional<Vec3> inverse(const Vec3& p) const;
  /// invalid: frame frenet and the curvature vanishes on the part of the curve the points reach.
  /// folded: det J ≤ 0 (the object is farther from the curve than its radius of curvature), or
  /// frame up where |up·T| > 0.999 (the frame flips there).
  DomainReport check_domain(ConstPointsView in) const;

  struct Data;  ///< the table (shared between copies; immutable)

 private:
  Options options_;
  std::shared_ptr<const Data> data_;
};

/// "keep_length"/"fit", "rmf"/"frenet"/"up", "none"/"keep".
const char* path_mode_name(PathMode mode);
const char* path_frame_name(PathFrame frame);
const char* path_volume_name(PathVolume volume);

}  // namespace warpkit
