// Rig parsing of the local deformers: "wires", "points", "surface" (docs/rig-format.md).
#include <cmath>
#include <string>

#include "io/rig_parsers.h"
#include "warpkit/warps/points.h"
#include "warpkit/warps/wires.h"

namespace warpkit::rig_detail {

namespace {

/// A library error (file "<curve>", "<wires>", …, location relative to the object it was
/// given) re-attributed to the rig file under the JSON path `base`.
[[noreturn]] void rethrow_at(const InputError& e, const std::string& file, const std::string& base) {
  std::string path = base;
  if (!e.location().empty()) path += (path.empty() ? "" : ".") + e.location();
  throw InputError::at_path(file, path, e.message());
}

std::string number_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

Falloff parse_falloff(json::Object& o) {
  const std::optional<json::Value> v = o.get("falloff");
  if (!v) return Falloff::smooth;
  const std::string name = v->string();
  if (name == "smooth") return Falloff::smooth;
  if (name == "smoothstep") return Falloff::smoothstep;
  if (name == "wyvill") return Falloff::wyvill;
  v->fail("unknown falloff \"" + name + "\" (expected smooth, smoothstep or wyvill)");
}

double parse_rotation(json::Object& o) {
  const std::optional<json::Value> v = o.get("rotation");
  if (!v) return 1.0;
  const double rho = v->number();
  if (!(rho >= 0 && rho <= 1)) v->fail("must be in [0, 1], got " + number_text(rho));
  return rho;
}

double parse_localization(json::Object& o) {
  const std::optional<json::Value> v = o.get("localization");
  if (!v) return 1.0;
  const double m = v->number();
  if (!(m > 0)) v->fail("must be > 0, got " + number_text(m) + " (m <= 0 makes the blend jump at influence boundaries)");
  return m;
}

/// CURVE = {"type": "polyline"|"bezier"|"bspline", "points": [...], "degree", "knots", "weights", "closed"}.
Curve parse_curve(const json::Value& value) {
  json::Object o = value.object();
  const json::Value type_value = o["type"];
  const std::string type = type_value.string();
  if (type != "polyline" && type != "bezier" && type != "bspline")
    type_value.fail("unknown curve type \"" + type + "\" (expected polyline, bezier or bspline)");
  const std::vector<Vec3> points = o["points"].points();
  try {
    if (type == "polyline") {
      const bool closed = o.boolean("closed", false);
      o.finish();
      return Curve::polyline(points, closed);
    }
    std::vector<double> weights;
    if (const std::optional<json::Value> w = o.get("weights")) weights = w->numbers();
    if (type == "bezier") {
      o.finish();
      return Curve::bezier(points, weights);
    }
    int degree = 3;
    if (const std::optional<json::Value> d = o.get("degree")) {
      const long long p = d->integer();
      if (p < 1 || p > max_spline_degree)
        d->fail("must be between 1 and " + std::to_string(max_spline_degree) + ", got " + std::to_string(p));
      degree = static_cast<int>(p);
    }
    std::vector<double> knots;
    if (const std::optional<json::Value> k = o.get("knots")) knots = k->numbers();
    const bool closed = o.boolean("closed", false);
    o.finish();
    return Curve::bspline(degree, points, knots, weights, closed);
  } catch (const InputError& e) {
    if (e.file() != "<curve>") throw;
    rethrow_at(e, value.file(), value.path());
  }
}

std::shared_ptr<const Warp> parse_wires(json::Object& deformer) {
  WiresOptions options;
  if (const std::optional<json::Value> b = deformer.get("blend")) {
    const std::string name = b->string();
    if (name == "biased") options.blend = Blend::biased;
    else if (name == "sum") options.blend = Blend::sum;
    else if (name == "max") options.blend = Blend::max;
    else b->fail("unknown blend \"" + name + "\" (expected biased, sum or max)");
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
    return std::make_shared<const WireDeformer>(std::move(wires), options);
  } catch (const InputError& e) {
    rethrow_at(e, deformer.file(), deformer.path());
  }
}

std::vector<double> number_or_numbers(const json::Value& v) {
  if (v.is_array()) return v.numbers();
  return {v.number()};
}

std::shared_ptr<const Warp> parse_points(json::Object& deformer) {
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
    if (name == "closest") o.mode = PointsMode::closest;
    else if (name == "blend") o.mode = PointsMode::blend;
    else m->fail("unknown mode \"" + name + "\" (expected closest or blend)");
  }
  if (const std::optional<json::Value> t = deformer.get("reference_tangents")) o.reference_tangents = t->points();
  if (const std::optional<json::Value> t = deformer.get("deformed_tangents")) o.deformed_tangents = t->points();
  deformer.finish();
  try {
    return std::make_shared<const PointDeformer>(std::move(reference), std::move(deformed), std::move(o));
  } catch (const InputError& e) {
    rethrow_at(e, deformer.file(), deformer.path());
  }
}

}  // namespace

std::shared_ptr<const Warp> parse_local_warp(json::Object& deformer, const std::string& type) {
  if (type == "wires") return parse_wires(deformer);
  if (type == "points") return parse_points(deformer);
  return nullptr;
}

}  // namespace warpkit::rig_detail
