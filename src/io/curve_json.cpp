// CURVE and SURFACE objects of rig and surface files, read and written (io/curve_json.h).
#include "io/curve_json.h"

#include <array>
#include <cmath>
#include <string>

#include "core/number_text.h"

namespace warpkit::rig_detail {

void rethrow_at(const InputError& e, const std::string& file, const std::string& base) {
  std::string path = base;
  if (!e.location().empty()) path += (path.empty() ? "" : ".") + e.location();
  throw InputError::at_path(file, path, e.message());
}

Axis parse_axis(const json::Value& v) {
  const std::string s = v.is_string() ? v.string() : std::string();
  if (s == "x") return Axis::x;
  if (s == "y") return Axis::y;
  if (s == "z") return Axis::z;
  v.expected("\"x\", \"y\" or \"z\"");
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
    if (const std::optional<json::Value> k = o.get("knots")) knots = k->fixed_numbers("knots");
    const bool closed = o.boolean("closed", false);
    o.finish();
    return Curve::bspline(degree, points, knots, weights, closed);
  } catch (const InputError& e) {
    if (e.file() != "<curve>") throw;
    rethrow_at(e, value.file(), value.path());
  }
}

json::Ordered write_curve(const Curve& c) {
  json::Ordered o;
  o["type"] = curve_type_name(c.type());
  o["points"] = json::points(c.points());
  if (c.type() == CurveType::bspline && c.degree() != 3) o["degree"] = c.degree();
  if (!c.given_knots().empty()) o["knots"] = json::numbers(c.given_knots());
  if (!c.given_weights().empty()) o["weights"] = json::numbers(c.given_weights());
  if (c.closed()) o["closed"] = true;
  return o;
}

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
    if (const std::optional<json::Value> k = o.get("knots_u")) knots_u = k->fixed_numbers("knots");
    if (const std::optional<json::Value> k = o.get("knots_v")) knots_v = k->fixed_numbers("knots");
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

json::Ordered write_surface(const Surface& s) {
  json::Ordered o;
  const bool bezier = s.type() == SurfaceType::bezier_surface;
  o["type"] = bezier ? "bezier_surface" : "bspline_surface";
  o["size"] = json::Ordered::array({s.count_u(), s.count_v()});
  if (!bezier && (s.degree_u() != 3 || s.degree_v() != 3))
    o["degree"] = json::Ordered::array({s.degree_u(), s.degree_v()});
  o["points"] = json::points(s.points());
  if (!bezier) {
    // Knots are written where they differ from the defaults the same sizes would get.
    const Surface d = Surface::bspline(s.degree_u(), s.degree_v(), s.count_u(), s.count_v(),
                                       s.points(), {}, {}, s.weights());
    if (d.knots_u() != s.knots_u()) o["knots_u"] = json::numbers(s.knots_u());
    if (d.knots_v() != s.knots_v()) o["knots_v"] = json::numbers(s.knots_v());
  }
  if (!s.weights().empty()) o["weights"] = json::numbers(s.weights());
  return o;
}

}  // namespace warpkit::rig_detail
