#pragma once
/// \file warp_bounds.h
/// What is known of a warp's inverse D⁻¹ over a box of deformed space: a Lipschitz constant
/// and a box holding the image. With a field's Lipschitz constant L_f (Field::lipschitz) it
/// bounds the warped field g = f∘D⁻¹ on the box, |g(P) − g(P')| ≤ L_f·L·|P − P'|, which is what
/// the sparse polygoniser needs to skip a block of the grid (docs/implicit.md).

#include <optional>

#include "warpkit/core/warp.h"
#include "warpkit/implicit/field.h"

namespace warpkit::implicit {

/// D⁻¹ on a box B of deformed space.
struct InverseBound {
  double lipschitz = 1.0;  ///< |D⁻¹(P) − D⁻¹(P')| ≤ lipschitz·|P − P'| for P, P' ∈ B
  Bounds image;            ///< a box containing D⁻¹(B) (rest space)
};

/// A conservative bound on D⁻¹ over `box`, which also certifies that D⁻¹(P) exists for every
/// P in the box. Known for twist, taper (where its scale stays > 0 over the box) and shear
/// wrapped in MapWarp, and for a Rig whose enabled stages are all of these without weights
/// (the chain rule over the stages in reverse order, each on the image box of the one after
/// it). nullopt for any other warp (bend, lattice, wires, points, surfaces, paths, …): the
/// polygoniser then evaluates every sample.
/// - twist (rate k, ρ the largest distance from the axis over the box):
///   D⁻¹ = rotation ∘ (I + v e_aᵀ) with |v| ≤ |k|ρ, whose largest singular value is
///   t + √(1 + t²), t = |k|ρ/2;
/// - taper (scale s = 1 + k·â, s_min its smallest value over the box, ρ' as ρ):
///   ‖J⁻¹‖ ≤ max(1, 1/s_min) + |k|ρ'/s_min²;
/// - shear (rate k): I − k e_d e_aᵀ, t + √(1 + t²) with t = |k|/2.
/// A stage's k counts only where the box meets the warp's range (θ, s or the offset are
/// constant outside it). \pre box is finite.
std::optional<InverseBound> inverse_bound(const Warp& warp, const Bounds& box);

/// Whether inverse_bound knows the warp's kind (it may still return nullopt on a box, e.g. a
/// taper whose scale reaches 0 there): the polygoniser runs sparse for these warps only.
bool inverse_bound_known(const Warp& warp);

}  // namespace warpkit::implicit
