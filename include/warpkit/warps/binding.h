#pragma once
/// \file binding.h
/// Bind once, deform many: what the local deformers (wires, points, surface) find about each
/// object point at bind time — its closest point on the never-moving reference R and the
/// falloff there — and the base class whose deform() re-evaluates only the deformed copy W.
/// \cite singh1998wires (bind/deform stages; patent US 6,204,860).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "warpkit/core/warp.h"

namespace warpkit {

/// How the displacements Δp_i of several reference sets acting on one point combine
/// (rig field `blend`, issue 3).
enum class Blend {
  biased,  ///< p' = p + Σ Δp_i |Δp_i|^m / Σ |Δp_i|^m (Singh & Fiume), m = localization > 0
  sum,     ///< p' = p + Σ Δp_i
  max,     ///< Σ Δp_i shortened to max_i |Δp_i| if longer (Houdini's max displace)
};

/// One (point, reference set) pair found at bind time, with F > 0.
struct Influence {
  std::uint32_t point = 0;   ///< index of the bound point
  std::uint32_t source = 0;  ///< wire index (wires), reference point index (points), 0 (surface)
  std::uint32_t span = 0;  ///< Bézier span (curves) or patch (surfaces) holding the closest point
  double u = 0;            ///< local parameter of the closest point in the span/patch, [0, 1]
  double v = 0;            ///< second local parameter (surfaces), else 0
  double falloff = 0;      ///< F = f(x) ∈ (0, 1]
  double corner = -1;  ///< corner interpolation t ∈ [0, 1] (issue 3's corner rule), −1 elsewhere
  Vec3 closest = Vec3::Zero();  ///< R_p, the closest point on the reference, model units
  Vec3 direction =
      Vec3::Zero();  ///< unit t_R (curves, points) or unit normal n_R (surfaces); 0 = none
};

/// The bound state of a set of points: their rest positions and, per point, the influences
/// (sorted by point: point i owns influences[offsets[i] .. offsets[i+1])).
struct Binding {
  PointMatrix rest;                  ///< N×3 positions the binding was made for
  std::vector<std::size_t> offsets;  ///< N + 1 entries
  std::vector<Influence> influences;

  std::size_t point_count() const { return static_cast<std::size_t>(rest.rows()); }
};

/// A deformer with a bind stage (closest points on R, cached) and a deform stage (evaluates
/// the deformed copy W at the cached parameters). As a Warp, apply = deform(bind(in)).
class BoundDeformer : public Warp {
 public:
  /// Finds every influence on `points` (N×3). Parallel over points (OpenMP).
  virtual Binding bind(ConstPointsView points) const = 0;
  /// Writes the deformed positions of the bound points into out.
  /// \pre out.rows() == binding.point_count(). \throw Error when the sizes differ or the
  /// binding refers to reference sets this deformer does not have.
  virtual void deform(const Binding& binding, PointsView out) const = 0;

  void apply(ConstPointsView in, PointsView out) const override;
  /// Identity (exactly) at points no reference set influences; elsewhere central differences
  /// of apply (jacobian_by_differences, relative step 1e-6: ~1e-9
  /// relative accuracy): the bound deformers have no closed-form Jacobian, since u* and the
  /// corner interpolation depend on p.
  void jacobian(ConstPointsView in, Mat3* jacobians) const override;
};

}  // namespace warpkit
