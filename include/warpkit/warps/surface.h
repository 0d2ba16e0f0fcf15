#pragma once
/// \file surface.h
/// Surface warps: a reference B-spline surface R and a deformed copy W (same structure); a
/// point p near R follows W. With (u*, v*) the parameters of the point of R closest to p
/// (surfaces/closest_point.h; ties: smallest u, then v), R_p = R(u*, v*), W_p = W(u*, v*):
///   F = f(|p − R_p| / r),  p' = R_p + F·(W_p − R_p) + Rot(â, ρ·θ·F)·[(1 + (s − 1)·F)·(p − R_p)]
/// the rotation turning R's unit normal at (u*, v*) into W's (parallel: none; anti-parallel: π
/// about the axis of wires.h's rule; a degenerate normal on either side: none).
/// Jacobian (docs/jacobians.md): from the stationarity conditions (S − p)·S_u = (S − p)·S_v = 0,
///   H·[∂u*; ∂v*] = [S_uᵀ; S_vᵀ],
///   H = [[S_u·S_u + (S − p)·S_uu, S_u·S_v + (S − p)·S_uv], [·, S_v·S_v + (S − p)·S_vv]],
/// ∂R_p = S_u·∂u*ᵀ + S_v·∂v*ᵀ (∂W_p likewise), ∂n̂ = (I − n̂n̂ᵀ)/|N|·∂N with N = S_u × S_v,
/// ∂F = f'(x)·v̂ᵀ/r. On the surface's boundary a parameter whose projection is not orthogonal is
/// held (∂ = 0; the other follows the curve rule along the edge); where H's smallest eigenvalue
/// is ≤ 1e-12·max(|S_u|², |S_v|²) both are held, as for curves.
/// \cite singh1998wires generalised to surfaces as in the founding article.

#include <memory>

#include "warpkit/core/binding.h"
#include "warpkit/core/falloff.h"
#include "warpkit/surfaces/closest_point.h"

namespace warpkit {

struct SurfaceOptions {
  double radius = 1.0;    ///< r > 0, model units (rig: required)
  double scale = 1.0;     ///< s (finite)
  double rotation = 1.0;  ///< ρ ∈ [0, 1]
  Falloff falloff = Falloff::smooth;
};

using SurfaceBinding = Binding;

class SurfaceDeformer final : public BoundDeformer {
 public:
  /// \throw InputError (file "<surface>", path = the field) on radius ≤ 0, rotation outside
  /// [0, 1], non-finite scale, or a deformed surface whose structure differs (path `deformed`).
  SurfaceDeformer(Surface reference, Surface deformed, SurfaceOptions options = {});

  const Surface& reference() const { return tree_->surface(); }
  const Surface& deformed() const { return deformed_; }
  const SurfaceOptions& options() const { return options_; }
  /// Replaces W; bindings stay valid. \throw InputError as check_same_structure.
  void set_deformed(Surface deformed);

  SurfaceBinding bind(ConstPointsView points, const RunOptions& run = {}) const override;
  void deform(const SurfaceBinding& binding, PointsView out,
              Mat3* jacobians = nullptr) const override;
  std::string type() const override { return "surface"; }

 private:
  std::shared_ptr<const SurfaceTree> tree_;
  Surface deformed_;
  SurfaceOptions options_;
};

}  // namespace warpkit
