#include "warpkit/implicit/warp_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "warpkit/core/rig.h"
#include "warpkit/warps/barr.h"
#include "warpkit/warps/shear.h"

namespace warpkit::implicit {

namespace {

// Whether the axis interval [lo, hi] (local coordinates) meets the warp's range, ends included:
// outside it the warp's parameter is constant and its derivative along the axis is 0.
bool meets(const AxisRange& range, double lo, double hi) { return hi >= range.lo && lo <= range.hi; }

// Largest singular value of a shear I + v e_aᵀ with v ⊥ e_a and |v| = 2t.
double shear_norm(double t) { return t + std::sqrt(1.0 + t * t); }

// Largest |(q_b, q_c)| over the rectangle [b_lo, b_hi] × [c_lo, c_hi]: at a corner.
double farthest_radius(double b_lo, double b_hi, double c_lo, double c_hi) {
  const double b = std::max(std::abs(b_lo), std::abs(b_hi)), c = std::max(std::abs(c_lo), std::abs(c_hi));
  return std::hypot(b, c);
}

InverseBound twist_bound(const Twist& twist, const Bounds& box) {
  const Twist::Options& o = twist.options();
  const AxisIndices ix(o.axis);
  const Vec3 lo = box.min - o.origin, hi = box.max - o.origin;
  const double rho = farthest_radius(lo[ix.b], hi[ix.b], lo[ix.c], hi[ix.c]);
  const double k = meets(o.range, lo[ix.a], hi[ix.a]) ? std::abs(o.rate) : 0.0;
  InverseBound r;
  r.lipschitz = shear_norm(0.5 * k * rho);
  // A turn about the axis keeps the distance from it and the axial coordinate.
  r.image = box;
  r.image.min[ix.b] = o.origin[ix.b] - rho;
  r.image.max[ix.b] = o.origin[ix.b] + rho;
  r.image.min[ix.c] = o.origin[ix.c] - rho;
  r.image.max[ix.c] = o.origin[ix.c] + rho;
  return r;
}

std::optional<InverseBound> taper_bound(const Taper& taper, const Bounds& box) {
  const Taper::Options& o = taper.options();
  const AxisIndices ix(o.axis);
  const Vec3 lo = box.min - o.origin, hi = box.max - o.origin;
  // s is monotone in the clamped axial coordinate: its extremes are at the box's ends.
  const double s0 = taper.scale_at(lo[ix.a]), s1 = taper.scale_at(hi[ix.a]);
  const double s_min = std::min(s0, s1), s_max = std::max(s0, s1);
  if (!(s_min > 0.0)) return std::nullopt;  // no preimage where s ≤ 0
  const double rho = farthest_radius(lo[ix.b], hi[ix.b], lo[ix.c], hi[ix.c]);
  const double k = meets(o.range, lo[ix.a], hi[ix.a]) ? std::abs(o.rate) : 0.0;
  InverseBound r;
  // J⁻¹ = diag(1, 1/s, 1/s) + (−q'·s'/s²) e_aᵀ.
  r.lipschitz = std::max(1.0, 1.0 / s_min) + k * rho / (s_min * s_min);
  r.image = box;
  for (const int c : {ix.b, ix.c}) {
    // q = q'/s, monotone in q' and in s: its extremes are at the corners.
    double q_lo = std::numeric_limits<double>::infinity(), q_hi = -q_lo;
    for (const double qp : {lo[c], hi[c]})
      for (const double s : {s_min, s_max}) {
        q_lo = std::min(q_lo, qp / s);
        q_hi = std::max(q_hi, qp / s);
      }
    r.image.min[c] = o.origin[c] + q_lo;
    r.image.max[c] = o.origin[c] + q_hi;
  }
  return r;
}

InverseBound shear_bound(const Shear& shear, const Bounds& box) {
  const Shear::Options& o = shear.options();
  const int a = static_cast<int>(o.axis), d = static_cast<int>(o.direction);
  const double lo = box.min[a] - o.origin[a], hi = box.max[a] - o.origin[a];
  const double k = meets(o.range, lo, hi) ? std::abs(o.rate) : 0.0;
  InverseBound r;
  r.lipschitz = shear_norm(0.5 * k);
  // The offset k·clamp(a) is monotone in a: its extremes are at the box's ends.
  const double o0 = o.rate * o.range.clamp(lo), o1 = o.rate * o.range.clamp(hi);
  r.image = box;
  r.image.min[d] = box.min[d] - std::max(o0, o1);
  r.image.max[d] = box.max[d] - std::min(o0, o1);
  return r;
}

std::optional<InverseBound> rig_bound(const Rig& rig, const Bounds& box) {
  InverseBound total;
  total.image = box;
  // D⁻¹ = D₁⁻¹ ∘ … ∘ D_n⁻¹: the last stage is inverted first, each on the image of the next.
  for (std::size_t s = rig.size(); s-- > 0;) {
    const Stage& stage = rig.stage(s);
    if (!stage.enabled) continue;
    if (stage.weight) return std::nullopt;  // inverted by Newton: no bound known
    const std::optional<InverseBound> b = inverse_bound(*stage.warp, total.image);
    if (!b) return std::nullopt;
    total.lipschitz *= b->lipschitz;
    total.image = b->image;
  }
  return total;
}

}  // namespace

std::optional<InverseBound> inverse_bound(const Warp& warp, const Bounds& box) {
  if (!box.finite()) return std::nullopt;
  if (const auto* rig = dynamic_cast<const Rig*>(&warp)) return rig_bound(*rig, box);
  if (const auto* w = dynamic_cast<const MapWarp<Twist>*>(&warp)) return twist_bound(w->map(), box);
  if (const auto* w = dynamic_cast<const MapWarp<Taper>*>(&warp)) return taper_bound(w->map(), box);
  if (const auto* w = dynamic_cast<const MapWarp<Shear>*>(&warp)) return shear_bound(w->map(), box);
  return std::nullopt;
}

bool inverse_bound_known(const Warp& warp) {
  if (const auto* rig = dynamic_cast<const Rig*>(&warp)) {
    for (const Stage& stage : rig->stages())
      if (stage.enabled && (stage.weight || !inverse_bound_known(*stage.warp))) return false;
    return true;
  }
  return dynamic_cast<const MapWarp<Twist>*>(&warp) || dynamic_cast<const MapWarp<Taper>*>(&warp) ||
         dynamic_cast<const MapWarp<Shear>*>(&warp);
}

}  // namespace warpkit::implicit
