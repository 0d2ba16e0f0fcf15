// Rig parsing of the global warps: twist, taper, bend, shear (docs/rig-format.md).
#include <cmath>

#include "io/rig_parsers.h"
#include "warpkit/warps/barr.h"
#include "warpkit/warps/shear.h"

namespace warpkit::rig_detail {

namespace {

Axis read_axis(const json::Value& v) {
  const std::string s = v.is_string() ? v.string() : std::string();
  if (s == "x") return Axis::x;
  if (s == "y") return Axis::y;
  if (s == "z") return Axis::z;
  v.expected("\"x\", \"y\" or \"z\"");
}

/// The fields every global warp has: axis, origin, rate, range.
template <class Options>
Options read_frame(json::Object& d) {
  Options o;
  o.axis = read_axis(d["axis"]);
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
  const Axis other = read_axis(v);
  if (other == axis) v.fail(std::string(key) + " must differ from axis \"" + axis_name(axis) + "\"");
  return other;
}

}  // namespace

std::shared_ptr<const Warp> parse_global_warp(json::Object& d, const std::string& type) {
  std::shared_ptr<const Warp> warp;
  if (type == "twist") {
    warp = std::make_shared<MapWarp<Twist>>(Twist(read_frame<Twist::Options>(d)));
  } else if (type == "taper") {
    warp = std::make_shared<MapWarp<Taper>>(Taper(read_frame<Taper::Options>(d)));
  } else if (type == "bend") {
    auto o = read_frame<Bend::Options>(d);
    o.toward = read_other_axis(d, "toward", o.axis);
    warp = std::make_shared<MapWarp<Bend>>(Bend(o));
  } else if (type == "shear") {
    auto o = read_frame<Shear::Options>(d);
    o.direction = read_other_axis(d, "direction", o.axis);
    warp = std::make_shared<MapWarp<Shear>>(Shear(o));
  } else {
    return nullptr;
  }
  d.finish();
  return warp;
}

}  // namespace warpkit::rig_detail
