#include "warpkit/warps/wires.h"

#include "io/curve_json.h"
#include "io/deformer_registry.h"

// The `wires` rig entry (warps/wires.h; docs/rig-format.md "wires").
namespace warpkit::rig_detail {

namespace {

std::shared_ptr<Warp> parse_wires(json::Object& deformer) {
  WiresOptions options;
  if (const std::optional<json::Value> b = deformer.get("blend")) {
    const std::string name = b->string();
    if (name == "biased")
      options.blend = Blend::biased;
    else if (name == "sum")
      options.blend = Blend::sum;
    else if (name == "max")
      options.blend = Blend::max;
    else
      b->fail("unknown blend \"" + name + "\" (expected biased, sum or max)");
  }
  options.localization = parse_localization(deformer);
  const json::Value list = deformer["wires"];
  const std::vector<json::Value> entries = list.array();
  if (entries.empty()) list.fail("needs at least one wire");
  std::vector<Wire> wires;
  for (const json::Value& entry : entries) {
    json::Object w = entry.object();
    Curve reference = parse_curve(w["reference"]);
    const json::Value deformed_value = w["deformed"];
    Curve deformed = parse_curve(deformed_value);
    try {
      check_same_structure(reference, deformed);
    } catch (const InputError& e) {
      rethrow_at(e, deformed_value.file(), deformed_value.path());
    }
    WireOptions o;
    o.radius = w["radius"].positive_number();
    o.scale = w.number("scale", 1.0);
    o.rotation = parse_rotation(w);
    o.falloff = parse_falloff(w);
    if (const std::optional<json::Value> h = w.get("holder")) o.holder = parse_curve(*h);
    w.finish();
    wires.push_back(Wire{std::move(reference), std::move(deformed), std::move(o)});
  }
  deformer.finish();
  try {
    return std::make_shared<WireDeformer>(std::move(wires), options);
  } catch (const InputError& e) {
    rethrow_at(e, deformer.file(), deformer.path());
  }
}

const char* blend_name(Blend b) {
  switch (b) {
    case Blend::biased:
      return "biased";
    case Blend::sum:
      return "sum";
    case Blend::max:
      return "max";
  }
  return "biased";
}

void write_wires(const Warp& warp, json::Ordered& out) {
  const auto& d = dynamic_cast<const WireDeformer&>(warp);
  json::Ordered wires = json::Ordered::array();
  for (std::size_t i = 0; i < d.wire_count(); ++i) {
    const Wire& w = d.wire(i);
    json::Ordered o;
    o["reference"] = write_curve(w.reference);
    o["deformed"] = write_curve(w.deformed);
    o["radius"] = w.options.radius;
    if (w.options.scale != 1) o["scale"] = w.options.scale;
    if (w.options.rotation != 1) o["rotation"] = w.options.rotation;
    if (w.options.falloff != Falloff::smooth) o["falloff"] = falloff_name(w.options.falloff);
    if (w.options.holder) o["holder"] = write_curve(*w.options.holder);
    wires.push_back(std::move(o));
  }
  out["wires"] = std::move(wires);
  if (d.options().blend != Blend::biased) out["blend"] = blend_name(d.options().blend);
  if (d.options().localization != 1) out["localization"] = d.options().localization;
}

void wires_controls(const Warp& warp, DeformerControls& controls) {
  const auto& d = dynamic_cast<const WireDeformer&>(warp);
  for (std::size_t i = 0; i < d.wire_count(); ++i) {
    const Wire& w = d.wire(i);
    controls.curves.push_back({w.reference, w.deformed, w.options.radius});
  }
}

}  // namespace

DeformerEntry wires_entry() {
  return {{"wires", true, false, "points near its reference curves"},
          parse_wires,
          write_wires,
          wires_controls};
}

}  // namespace warpkit::rig_detail
