#include "warpkit/warps/points.h"

#include "io/curve_json.h"
#include "io/deformer_registry.h"

// The `points` rig entry (warps/points.h; docs/rig-format.md "points").
namespace warpkit::rig_detail {

namespace {

std::vector<double> number_or_numbers(const json::Value& v) {
  if (v.is_array()) return v.numbers();
  return {v.number()};
}

std::shared_ptr<Warp> parse_points(json::Object& deformer) {
  std::vector<Vec3> reference = deformer["reference"].points();
  std::vector<Vec3> deformed = deformer["deformed"].points();
  PointsOptions o;
  o.radius = number_or_numbers(deformer["radius"]);
  if (const std::optional<json::Value> s = deformer.get("scale")) o.scale = number_or_numbers(*s);
  o.rotation = parse_rotation(deformer);
  o.falloff = parse_falloff(deformer);
  o.localization = parse_localization(deformer);
  if (const std::optional<json::Value> m = deformer.get("mode")) {
    const std::string name = m->string();
    if (name == "closest")
      o.mode = PointsMode::closest;
    else if (name == "blend")
      o.mode = PointsMode::blend;
    else
      m->fail("unknown mode \"" + name + "\" (expected closest or blend)");
  }
  if (const std::optional<json::Value> t = deformer.get("reference_tangents"))
    o.reference_tangents = t->points();
  if (const std::optional<json::Value> t = deformer.get("deformed_tangents"))
    o.deformed_tangents = t->points();
  deformer.finish();
  try {
    return std::make_shared<PointDeformer>(std::move(reference), std::move(deformed), std::move(o));
  } catch (const InputError& e) {
    rethrow_at(e, deformer.file(), deformer.path());
  }
}

json::Ordered number_or_array(const std::vector<double>& v) {
  return v.size() == 1 ? json::Ordered(v[0]) : json::numbers(v);
}

void write_points(const Warp& warp, json::Ordered& out) {
  const auto& d = dynamic_cast<const PointDeformer&>(warp);
  const PointsOptions& o = d.options();
  out["reference"] = json::points(d.reference());
  out["deformed"] = json::points(d.deformed());
  out["radius"] = number_or_array(o.radius);
  if (o.scale != std::vector<double>{1.0}) out["scale"] = number_or_array(o.scale);
  if (o.rotation != 1) out["rotation"] = o.rotation;
  if (o.falloff != Falloff::smooth) out["falloff"] = falloff_name(o.falloff);
  if (o.mode != PointsMode::closest) out["mode"] = "blend";
  if (o.localization != 1) out["localization"] = o.localization;
  if (!o.reference_tangents.empty()) {
    out["reference_tangents"] = json::points(o.reference_tangents);
    out["deformed_tangents"] = json::points(o.deformed_tangents);
  }
}

void points_controls(const Warp& warp, DeformerControls& controls) {
  const auto& d = dynamic_cast<const PointDeformer&>(warp);
  controls.points.push_back({d.reference(), d.deformed(), d.options().radius});
}

}  // namespace

DeformerEntry points_entry() {
  return {{"points", true, false, "points near its reference points"},
          parse_points,
          write_points,
          points_controls};
}

}  // namespace warpkit::rig_detail
