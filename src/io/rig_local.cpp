// Rig parsing of the local deformers: "wires", "points", "surface" (docs/rig-format.md).
#include <array>
#include <cmath>
#include <string>

#include "core/number_text.h"
#include "io/rig_parsers.h"
#include "io/surface_json.h"
#include "warpkit/warps/points.h"
#include "warpkit/warps/surface.h"
#include "warpkit/warps/wires.h"

namespace warpkit::rig_detail {

namespace {

/// A library error (file "<curve>", "<wires>", …, location relative to the object it was
/// given) re-attributed to the rig file under the JSON path `base`.
[[noreturn]] void rethrow_at(const InputError& e, const std::string& file,
                             const std::string& base) {
  std::string path = base;
  if (!e.location().empty()) path += (path.empty() ? "" : ".") + e.location();
  throw InputError::at_path(file, path, e.message());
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
  if (!(m > 0))
    v->fail("must be > 0, got " + number_text(m) +
            " (m <= 0 makes the blend jump at influence boundaries)");
  return m;
}

/// CURVE = {"type": "polyline"|"bezier"|"bspline", "points": [...], "degree", "knots", "weights",
/// "closed"}.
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
        d->fail("must be between 1 and " + std::to_string(max_spline_degree) + ", got " +
                std::to_string(p));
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
    return std::make_shared<const PointDeformer>(std::move(reference), std::move(deformed),
                                                 std::move(o));
  } catch (const InputError& e) {
    rethrow_at(e, deformer.file(), deformer.path());
  }
}

std::shared_ptr<const Warp> parse_surface_warp(json::Object& deformer) {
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
    return std::make_shared<const SurfaceDeformer>(std::move(reference), std::move(deformed), o);
  } catch (const InputError& e) {
    rethrow_at(e, deformer.file(), deformer.path());
  }
}

}  // namespace

// SURFACE (io/surface_json.h).
Surface parse_surface(const json::Value& value) {
  json::Object o = value.object();
  const json::Value type_value = o["type"];
  const std::string type = type_value.string();
  if (type != "bspline_surface" && type != "bezier_surface")
    type_value.fail("unknown surface type \"" + type +
                    "\" (expected bspline_surface or bezier_surface)");
  auto pair = [](const json::Value& v, long long lo, long long hi) {
    const std::vector<json::Value> items = v.array();
    if (items.size() != 2) v.expected("[u, v] (two whole numbers)");
    std::array<long long, 2> r{};
    for (std::size_t i = 0; i < 2; ++i) {
      r[i] = items[i].integer();
      if (r[i] < lo || r[i] > hi)
        items[i].fail("must be between " + std::to_string(lo) + " and " + std::to_string(hi) +
                      ", got " + std::to_string(r[i]));
    }
    return r;
  };
  const std::array<long long, 2> size = pair(o["size"], 1, 1000000);
  std::vector<Vec3> points = o["points"].points();
  std::vector<double> weights;
  if (const std::optional<json::Value> w = o.get("weights")) weights = w->numbers();
  try {
    if (type == "bezier_surface") {
      o.finish();
      return Surface::bezier(static_cast<std::size_t>(size[0]), static_cast<std::size_t>(size[1]),
                             std::move(points), std::move(weights));
    }
    std::array<long long, 2> degree = {3, 3};
    if (const std::optional<json::Value> d = o.get("degree"))
      degree = pair(*d, 1, max_spline_degree);
    std::vector<double> knots_u, knots_v;
    if (const std::optional<json::Value> k = o.get("knots_u")) knots_u = k->numbers();
    if (const std::optional<json::Value> k = o.get("knots_v")) knots_v = k->numbers();
    o.finish();
    return Surface::bspline(static_cast<int>(degree[0]), static_cast<int>(degree[1]),
                            static_cast<std::size_t>(size[0]), static_cast<std::size_t>(size[1]),
                            std::move(points), std::move(knots_u), std::move(knots_v),
                            std::move(weights));
  } catch (const InputError& e) {
    if (e.file() != "<surface>") throw;
    rethrow_at(e, value.file(), value.path());
  }
}

std::shared_ptr<const Warp> parse_local_warp(json::Object& deformer, const std::string& type) {
  if (type == "wires") return parse_wires(deformer);
  if (type == "points") return parse_points(deformer);
  if (type == "surface") return parse_surface_warp(deformer);
  return nullptr;
}

}  // namespace warpkit::rig_detail
