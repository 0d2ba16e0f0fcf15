#include "warpkit/warps/surface.h"

#include "io/curve_json.h"
#include "io/deformer_registry.h"

// The `surface` rig entry (warps/surface.h; docs/rig-format.md "surface").
namespace warpkit::rig_detail {

namespace {

std::shared_ptr<Warp> parse_surface_warp(json::Object& deformer) {
  Surface reference = parse_surface(deformer["reference"]);
  const json::Value deformed_value = deformer["deformed"];
  Surface deformed = parse_surface(deformed_value);
  try {
    check_same_structure(reference, deformed);
  } catch (const InputError& e) {
    rethrow_at(e, deformed_value.file(), deformed_value.path());
  }
  SurfaceOptions o;
  o.radius = deformer["radius"].positive_number();
  o.scale = deformer.number("scale", 1.0);
  o.rotation = parse_rotation(deformer);
  o.falloff = parse_falloff(deformer);
  deformer.finish();
  try {
    return std::make_shared<SurfaceDeformer>(std::move(reference), std::move(deformed), o);
  } catch (const InputError& e) {
    rethrow_at(e, deformer.file(), deformer.path());
  }
}

void write_surface_warp(const Warp& warp, json::Ordered& out) {
  const auto& d = dynamic_cast<const SurfaceDeformer&>(warp);
  const SurfaceOptions& o = d.options();
  out["reference"] = write_surface(d.reference());
  out["deformed"] = write_surface(d.deformed());
  out["radius"] = o.radius;
  if (o.scale != 1) out["scale"] = o.scale;
  if (o.rotation != 1) out["rotation"] = o.rotation;
  if (o.falloff != Falloff::smooth) out["falloff"] = falloff_name(o.falloff);
}

void surface_controls(const Warp& warp, DeformerControls& controls) {
  const auto& d = dynamic_cast<const SurfaceDeformer&>(warp);
  controls.surfaces.push_back({d.reference(), d.deformed(), d.options().radius});
}

}  // namespace

DeformerEntry surface_entry() {
  return {{"surface", true, false, "points near its reference surface"},
          parse_surface_warp,
          write_surface_warp,
          surface_controls};
}

}  // namespace warpkit::rig_detail
