#include "warpkit/warps/wires.h"

#include "core/number_text.h"
#include "io/curve_json.h"
#include "io/deformer_registry.h"
#include "io/keys_json.h"

// The `wires` rig entry (warps/wires.h; docs/rig-format.md "wires").
namespace warpkit::rig_detail {

namespace {

/// radius_keys: KEYS whose values are all > 0, refused at the offending value's JSON path (the
/// object form's list is under `.keys`) with the library's message.
KeyTrack parse_radius_keys(const json::Value& value) {
  KeyTrack track = parse_keys(value);
  const std::string list = value.path() + (value.is_object() ? ".keys" : "");
  for (std::size_t i = 0; i < track.keys().size(); ++i)
    if (!(track.keys()[i].value > 0))
      throw InputError::at_path(value.file(), list + "[" + std::to_string(i) + "][1]",
                                "must be > 0, got " + number_text(track.keys()[i].value));
  return track;
}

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
    // Issue 10 §1: keys and frames along the wire (warps/wires.h).
    if (const std::optional<json::Value> k = w.get("twist_keys")) o.twist_keys = parse_keys(*k);
    if (const std::optional<json::Value> f = w.get("frame")) {
      const std::string name = f->string();
      if (name == "tangent")
        o.frame = WireFrame::tangent;
      else if (name == "rmf")
        o.frame = WireFrame::rmf;
      else
        f->fail("unknown frame \"" + name + "\" (expected tangent or rmf)");
    }
    if (const std::optional<json::Value> u = w.get("up")) o.up = u->vec3();
    if (const std::optional<json::Value> u = w.get("deformed_up")) o.deformed_up = u->vec3();
    if (const std::optional<json::Value> k = w.get("radius_keys")) o.radius_keys = parse_radius_keys(*k);
    if (const std::optional<json::Value> k = w.get("scale_keys")) {
      if (w.has("scale")) k->fail("cannot be given with scale (scale_keys replaces it)");
      o.scale_keys = parse_keys(*k);
    }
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
    if (w.options.twist_keys) o["twist_keys"] = write_keys(*w.options.twist_keys);
    if (w.options.frame != WireFrame::tangent) o["frame"] = "rmf";
    if (w.options.up) o["up"] = json::vec3(*w.options.up);
    if (w.options.deformed_up) o["deformed_up"] = json::vec3(*w.options.deformed_up);
    if (w.options.radius_keys) o["radius_keys"] = write_keys(*w.options.radius_keys);
    if (w.options.scale_keys) o["scale_keys"] = write_keys(*w.options.scale_keys);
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
    // R's frame and its image on W (WireDeformer::frames), eight ticks per span.
    DeformerControls::FrameTicks reference, deformed;
    deformed.deformed = true;
    for (const auto& [r, wf] : d.frames(i, 8)) {
      reference.points.push_back(r.point);
      reference.normals.push_back(r.normal);
      reference.binormals.push_back(r.binormal);
      deformed.points.push_back(wf.point);
      deformed.normals.push_back(wf.normal);
      deformed.binormals.push_back(wf.binormal);
    }
    controls.frames.push_back(std::move(reference));
    controls.frames.push_back(std::move(deformed));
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
