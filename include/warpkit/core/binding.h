#pragma once
/// \file binding.h
/// Bind once, deform many: what the local deformers (wires, points, surface) find about each
/// object point at bind time — its closest point on the never-moving reference R and the
/// falloff there — and the base class whose deform() re-evaluates only the deformed copy W.
/// \cite singh1998wires (bind/deform stages; patent US 6,204,860).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "warpkit/core/run_options.h"
#include "warpkit/core/warp.h"

namespace warpkit {

/// How the displacements Δp_i of several reference sets acting on one point combine
/// (rig field `blend`, issue 3).
enum class Blend {
  biased,  ///< p' = p + Σ Δp_i |Δp_i|^m / Σ |Δp_i|^m (Singh & Fiume), m = localization > 0
  sum,     ///< p' = p + Σ Δp_i
  max,     ///< Σ Δp_i shortened to max_i |Δp_i| if longer (Houdini's max displace)
};

/// One (point, reference set) pair found at bind time, with F > 0. Besides what deform()
/// needs for p', it keeps what the exact Jacobian needs that only bind knows (docs/jacobians.md):
/// which closest-point parameters stay put under a small move of p, and ∂F/∂p.
struct Influence {
  std::uint32_t point = 0;   ///< index of the bound point
  std::uint32_t source = 0;  ///< wire index (wires), reference point index (points), 0 (surface)
  std::uint32_t span = 0;  ///< Bézier span (curves) or patch (surfaces) holding the closest point
  /// Closest-point parameters held where they are under a small move of p (their ∂/∂p is 0):
  /// held_u (curves: the closest point is an end of an open curve or a corner, C⁰ knots
  /// included; surfaces: u on the surface's boundary, the projection not orthogonal in u),
  /// held_v (surfaces: likewise in v). Points deformers: always both.
  std::uint8_t held = 0;
  static constexpr std::uint8_t held_u = 1, held_v = 2;
  double u = 0;        ///< local parameter of the closest point in the span/patch, [0, 1]
  double v = 0;        ///< second local parameter (surfaces), else 0
  double falloff = 0;  ///< F = f(x) ∈ (0, 1]
  double corner = -1;  ///< corner interpolation t ∈ [0, 1] (issue 3's corner rule), −1 elsewhere
  Vec3 closest = Vec3::Zero();  ///< R_p, the closest point on the reference, model units
  Vec3 direction =
      Vec3::Zero();  ///< unit t_R (curves, points) or unit normal n_R (surfaces); 0 = none
  /// ∂F/∂p = f'(x)·∂x/∂p at the bound point, 1/model units (holders included: the term of
  /// the max that is larger).
  Vec3 falloff_gradient = Vec3::Zero();
  /// Wires (issue 10 §1): t*, the arc-length fraction of R at the closest point, and R's frame
  /// normal N_R there (frame rmf only; in a corner's wedge turned with the blended tangent).
  /// 0 for the other deformers.
  double arc = 0;
  Vec3 normal = Vec3::Zero();
};

/// The bound state of a set of points: their rest positions and, per point, the influences
/// (sorted by point: point i owns influences[offsets[i] .. offsets[i+1])).
struct Binding {
  PointMatrix rest;                  ///< N×3 positions the binding was made for
  std::vector<std::size_t> offsets;  ///< N + 1 entries
  std::vector<Influence> influences;
  /// BoundDeformer::bind_fingerprint() of the deformer that made it: deform() refuses a binding
  /// whose fingerprint differs (another deformer, or this one after a bind-time change).
  std::uint64_t fingerprint = 0;

  std::size_t point_count() const { return static_cast<std::size_t>(rest.rows()); }
};

/// A deformer with a bind stage (closest points on R, cached) and a deform stage (evaluates
/// the deformed copy W at the cached parameters). As a Warp, apply = deform(bind(in)) and
/// jacobian = the Jacobians of deform(bind(in)), one bind each; a Rig binds once for many
/// calls (core/rig.h: bind, deform, RigBinding).
class BoundDeformer : public Warp {
 public:
  /// Finds every influence on `points` (N×3). Parallel over points (OpenMP); reports progress
  /// ("binding") and stops with Cancelled between blocks of points.
  /// \throw Error on a non-finite point.
  virtual Binding bind(ConstPointsView points, const RunOptions& run = {}) const = 0;
  /// Writes the deformed positions of the bound points into out and, when `jacobians` is not
  /// null, ∂p'/∂p at each bound point into jacobians[0 .. N).
  /// \pre out.rows() == binding.point_count(); out may be any buffer, binding.rest included.
  /// \throw Error when the sizes differ or the binding was made by a deformer with another
  /// bind_fingerprint() (a foreign or stale binding: bind again).
  virtual void deform(const Binding& binding, PointsView out, Mat3* jacobians = nullptr) const = 0;

  /// A hash of everything bind() depends on (the reference set, radii, falloff, holder, mode,
  /// reference tangents; wires: radius keys, frame and up) and of nothing else (not W, scale,
  /// rotation or blend; wires: not twist keys, scale keys or deformed_up): a binding made
  /// by one deformer is valid for another with the same fingerprint.
  std::uint64_t bind_fingerprint() const { return fingerprint_; }

  using Warp::apply;  // and the float32 overload
  void apply(ConstPointsView in, PointsView out) const override;
  void jacobian(ConstPointsView in, Mat3* jacobians) const override;

 protected:
  std::uint64_t fingerprint_ = 0;  ///< set by each deformer whenever its bind-time state changes
};

}  // namespace warpkit
