#include "warpkit/warps/surface.h"

#include <cmath>
#include <string>

#include "core/number_text.h"
#include "warps/fingerprint.h"
#include "warps/local_math.h"

namespace warpkit {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw InputError::at_path("<surface>", path, message);
}

/// Cosines |v̂·Ŝ_u| of a closest point on the patch's edge above this count as a boundary
/// minimum that is not an orthogonal projection: that parameter is held (Influence::held_u).
/// Orthogonal projections reach ≤ 1e-14 (surfaces/closest_point.h); between the two lie only
/// points within ~1e-10 of where the closest point leaves the boundary.
constexpr double held_cosine = 1e-10;

/// Influence::held of a closest point: a local parameter at 0 or 1 where p − S is not
/// orthogonal to that parameter's tangent (a boundary minimum; on an interior patch edge the
/// projection is orthogonal, else the neighbouring patch would be closer).
std::uint8_t held_parameters(const BezierPatch& patch, const SurfacePoint& sp, const Vec3& p) {
  if (!(sp.distance > 0)) return 0;
  const bool edge_u = sp.local_u == 0 || sp.local_u == 1,
             edge_v = sp.local_v == 0 || sp.local_v == 1;
  if (!edge_u && !edge_v) return 0;
  Vec3 d[3][3];
  patch_derivatives(patch, sp.local_u, sp.local_v, d);
  const Vec3 v = (p - sp.point) / sp.distance;
  std::uint8_t held = 0;
  auto oblique = [&](const Vec3& tangent) {
    const double length = tangent.norm();
    return !(length > 0) || std::abs(v.dot(tangent)) > held_cosine * length;
  };
  if (edge_u && oblique(d[1][0])) held |= Influence::held_u;
  if (edge_v && oblique(d[0][1])) held |= Influence::held_v;
  return held;
}

}  // namespace

SurfaceDeformer::SurfaceDeformer(Surface reference, Surface deformed, SurfaceOptions options)
    : deformed_(std::move(deformed)), options_(options) {
  if (!(options_.radius > 0) || !std::isfinite(options_.radius))
    fail("radius", "must be > 0, got " + number_text(options_.radius));
  if (!(options_.rotation >= 0 && options_.rotation <= 1))
    fail("rotation", "must be in [0, 1], got " + number_text(options_.rotation));
  if (!std::isfinite(options_.scale)) fail("scale", "must be finite");
  try {
    check_same_structure(reference, deformed_);
  } catch (const InputError& e) {
    fail("deformed", e.message());
  }
  tree_ = std::make_shared<const SurfaceTree>(std::move(reference));
  local::Fingerprint f(type());
  f.add(tree_->surface()).add(options_.radius).add(static_cast<int>(options_.falloff));
  fingerprint_ = f.value();
}

void SurfaceDeformer::set_deformed(Surface deformed) {
  check_same_structure(tree_->surface(), deformed);
  deformed_ = std::move(deformed);
}

SurfaceBinding SurfaceDeformer::bind(ConstPointsView points, const RunOptions& run) const {
  return local::bind_points(
      points, run, fingerprint_,
      [this](std::uint32_t i, const Vec3& p, std::vector<Influence>& out) {
        const std::optional<SurfacePoint> sp = tree_->closest_point(p, options_.radius);
        if (!sp) return;
        const double x = sp->distance / options_.radius;
        const double f = falloff(options_.falloff, x);
        if (!(f > 0)) return;
        const BezierPatch& patch = tree_->surface().patches()[sp->patch];
        Influence inf;
        inf.point = i;
        inf.span = static_cast<std::uint32_t>(sp->patch);
        inf.held = held_parameters(patch, *sp, p);
        inf.u = sp->local_u;
        inf.v = sp->local_v;
        inf.falloff = f;
        // ∂F/∂p = f'(x)·v̂/r: v ⊥ S_u, S_v at a free parameter, and a held one does not move.
        if (sp->distance > 0)
          inf.falloff_gradient =
              (falloff_derivative(options_.falloff, x) / (sp->distance * options_.radius)) *
              (p - sp->point);
        inf.closest = sp->point;
        inf.direction = patch_normal(patch, sp->local_u, sp->local_v, tree_->surface().scale());
        out.push_back(inf);
      });
}

void SurfaceDeformer::deform(const SurfaceBinding& binding, PointsView out, Mat3* jacobians) const {
  local::check_binding(binding, out, fingerprint_);
  // `turned` (for the Jacobian): the displacement's tangent turn, reused by displacement_jacobian.
  auto evaluate = [this](const Vec3& p, const Influence& inf, Vec3& wp, Vec3& nw,
                         local::Turned* turned) {
    const BezierPatch& patch = deformed_.patches()[inf.span];
    wp = patch_point(patch, inf.u, inf.v);
    nw = patch_normal(patch, inf.u, inf.v, deformed_.scale());
    return local::displacement(p, inf.closest, wp, inf.direction, nw, inf.falloff, options_.scale,
                               options_.rotation, 0, turned);
  };
  auto delta = [&evaluate](const Vec3& p, const Influence& inf) {
    Vec3 wp, nw;
    return evaluate(p, inf, wp, nw, nullptr);
  };
  // docs/jacobians.md: (u*, v*) move by closest_parameters_gradient, R_p and W_p by
  // S_u·∂u*ᵀ + S_v·∂v*ᵀ, the unit normals by ∂ unit(S_u × S_v).
  auto delta_jacobian = [this, &evaluate](const Vec3& p, const Influence& inf, Mat3& j) {
    Vec3 wp, nw;
    local::Turned turned;
    const Vec3 result = evaluate(p, inf, wp, nw, &turned);
    Vec3 rd[3][3], wd[3][3];
    patch_derivatives(tree_->surface().patches()[inf.span], inf.u, inf.v, rd);
    patch_derivatives(deformed_.patches()[inf.span], inf.u, inf.v, wd);
    rd[0][0] = inf.closest;
    const Eigen::Matrix<double, 2, 3> g = local::closest_parameters_gradient(p, rd, inf.held);
    const Eigen::RowVector3d gu = g.row(0), gv = g.row(1);
    local::DisplacementDerivatives dd;
    dd.falloff = inf.falloff_gradient;
    dd.closest = rd[1][0] * gu + rd[0][1] * gv;
    dd.deformed = wd[1][0] * gu + wd[0][1] * gv;
    auto normal_derivative = [&](const Vec3 s[3][3]) {
      const Vec3 n = s[1][0].cross(s[0][1]);
      const Mat3 dn = (s[2][0].cross(s[0][1]) + s[1][0].cross(s[1][1])) * gu +
                      (s[1][1].cross(s[0][1]) + s[1][0].cross(s[0][2])) * gv;
      return local::unit_derivative(n, dn);
    };
    if (inf.direction.squaredNorm() > 0) dd.reference_direction = normal_derivative(rd);
    if (nw.squaredNorm() > 0) dd.deformed_direction = normal_derivative(wd);
    j = local::displacement_jacobian(p, inf.closest, wp, inf.direction, nw, inf.falloff,
                                     options_.scale, options_.rotation, dd, 0, &turned);
    return result;
  };
  // One influence per point: the sum blend returns it unchanged.
  local::deform_points(binding, out, jacobians, Blend::sum, 1.0, 0.0, delta, delta_jacobian);
}

}  // namespace warpkit
