// The global warps' rig entries: twist, taper, bend (warps/barr.h) and shear (warps/shear.h),
// parsed and written with the fields of docs/rig-format.md in that order.
#include <cmath>

#include "io/curve_json.h"
#include "io/deformer_registry.h"
#include "io/json_writer.h"
#include "warpkit/warps/barr.h"
#include "warpkit/warps/shear.h"

namespace warpkit::rig_detail {

namespace {

/// The fields every global warp has: axis, origin, rate, range.
template <class Options>
Options read_frame(json::Object& d) {
  Options o;
  o.axis = parse_axis(d["axis"]);
  o.origin = d.vec3("origin", Vec3::Zero());
  o.rate = d["rate"].number();
  if (std::optional<json::Value> r = d.get("range")) {
    const std::vector<json::Value> ends = r->array();
    if (ends.size() != 2) r->expected("[lo, hi]");
    o.range.lo = ends[0].number();
    o.range.hi = ends[1].number();
    if (o.range.lo > o.range.hi) r->fail("range needs lo <= hi");
  }
  return o;
}

Axis read_other_axis(json::Object& d, const char* key, Axis axis) {
  const json::Value v = d[key];
  const Axis other = parse_axis(v);
  if (other == axis)
    v.fail(std::string(key) + " must differ from axis \"" + axis_name(axis) + "\"");
  return other;
}

/// axis[, other], origin (unless 0), rate, range (unless unbounded).
template <class Options>
void write_frame(const Options& o, const char* other_key, const Axis* other, json::Ordered& out) {
  out["axis"] = axis_name(o.axis);
  if (other) out[other_key] = axis_name(*other);
  if (o.origin != Vec3::Zero()) out["origin"] = json::vec3(o.origin);
  out["rate"] = o.rate;
  const bool unbounded = o.range.lo == -INFINITY && o.range.hi == INFINITY;
  if (!unbounded) {
    if (!std::isfinite(o.range.lo) || !std::isfinite(o.range.hi))
      throw Error("a rig file cannot hold a half-bounded range");
    out["range"] = json::Ordered::array({o.range.lo, o.range.hi});
  }
}

template <class Map>
const Map& map_of(const Warp& w) {
  return dynamic_cast<const MapWarp<Map>&>(w).map();
}

}  // namespace

DeformerEntry twist_entry() {
  return {{"twist", false, true, "rotates about its axis"},
          [](json::Object& d) -> std::shared_ptr<Warp> {
            auto w = std::make_shared<MapWarp<Twist>>(Twist(read_frame<Twist::Options>(d)));
            d.finish();
            return w;
          },
          [](const Warp& w, json::Ordered& out) {
            write_frame(map_of<Twist>(w).options(), "", nullptr, out);
          },
          {}};
}

DeformerEntry taper_entry() {
  return {{"taper", false, true, "scales across its axis"},
          [](json::Object& d) -> std::shared_ptr<Warp> {
            auto w = std::make_shared<MapWarp<Taper>>(Taper(read_frame<Taper::Options>(d)));
            d.finish();
            return w;
          },
          [](const Warp& w, json::Ordered& out) {
            write_frame(map_of<Taper>(w).options(), "", nullptr, out);
          },
          {}};
}

DeformerEntry bend_entry() {
  return {{"bend", false, true, "bends its axis toward another"},
          [](json::Object& d) -> std::shared_ptr<Warp> {
            auto o = read_frame<Bend::Options>(d);
            o.toward = read_other_axis(d, "toward", o.axis);
            auto w = std::make_shared<MapWarp<Bend>>(Bend(o));
            d.finish();
            return w;
          },
          [](const Warp& w, json::Ordered& out) {
            const Bend::Options& o = map_of<Bend>(w).options();
            write_frame(o, "toward", &o.toward, out);
          },
          {}};
}

DeformerEntry shear_entry() {
  return {{"shear", false, true, "slides one coordinate along its axis"},
          [](json::Object& d) -> std::shared_ptr<Warp> {
            auto o = read_frame<Shear::Options>(d);
            o.direction = read_other_axis(d, "direction", o.axis);
            auto w = std::make_shared<MapWarp<Shear>>(Shear(o));
            d.finish();
            return w;
          },
          [](const Warp& w, json::Ordered& out) {
            const Shear::Options& o = map_of<Shear>(w).options();
            write_frame(o, "direction", &o.direction, out);
          },
          {}};
}

}  // namespace warpkit::rig_detail
