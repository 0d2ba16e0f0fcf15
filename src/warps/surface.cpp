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
      points, run, fingerprint_, [this](std::uint32_t i, const Vec3& p, std::vector<Influence>& out) {
        const std::optional<SurfacePoint> sp = tree_->closest_point(p, options_.radius);
        if (!sp) return;
        const double f = falloff(options_.falloff, sp->distance / options_.radius);
        if (!(f > 0)) return;
        Influence inf;
        inf.point = i;
        inf.span = static_cast<std::uint32_t>(sp->patch);
        inf.u = sp->local_u;
        inf.v = sp->local_v;
        inf.falloff = f;
        inf.closest = sp->point;
        inf.direction = patch_normal(tree_->surface().patches()[sp->patch], sp->local_u,
                                     sp->local_v, tree_->surface().scale());
        out.push_back(inf);
      });
}

void SurfaceDeformer::deform(const SurfaceBinding& binding, PointsView out,
                             Mat3* jacobians) const {
  local::check_binding(binding, out, fingerprint_);
  if (jacobians) local::jacobians_by_differences(*this, binding, jacobians);
  // One influence per point: the sum blend returns it unchanged.
  local::deform_points(binding, out, Blend::sum, 1.0, 0.0,
                       [this](const Vec3& p, const Influence& inf) {
                         const BezierPatch& patch = deformed_.patches()[inf.span];
                         const Vec3 wp = patch_point(patch, inf.u, inf.v);
                         const Vec3 nw = patch_normal(patch, inf.u, inf.v, deformed_.scale());
                         return local::displacement(p, inf.closest, wp, inf.direction, nw,
                                                    inf.falloff, options_.scale, options_.rotation);
                       });
}

}  // namespace warpkit
