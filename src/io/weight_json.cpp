#include "io/weight_json.h"

#include "core/number_text.h"
#include "io/curve_json.h"
#include "warpkit/warps/mask.h"

namespace warpkit::rig_detail {

namespace {

constexpr const char* kSources[] = {"vertex_property", "file", "mask"};

MaskProfile parse_profile(json::Object& o) {
  MaskProfile profile;
  profile.falloff = parse_falloff(o);
  profile.invert = o.boolean("invert", false);
  return profile;
}

Vec3 parse_mask_axis(const json::Value& v) {
  if (v.is_string()) {
    Vec3 a = Vec3::Zero();
    a[static_cast<int>(parse_axis(v))] = 1.0;
    return a;
  }
  if (!v.is_array()) v.expected("\"x\", \"y\", \"z\" or a unit vector [x, y, z]");
  return v.vec3();
}

std::shared_ptr<const Mask> parse_mask(json::Object& o) {
  const json::Value kind = o["mask"];
  const std::string name = kind.string();
  if (name == "sphere") {
    SphereMask::Options m;
    m.center = o["center"].vec3();
    m.radius = o["radius"].number();
    m.profile = parse_profile(o);
    o.finish();
    return std::make_shared<SphereMask>(m);
  }
  if (name == "box") {
    BoxMask::Options m;
    m.min = o["min"].vec3();
    m.max = o["max"].vec3();
    m.margin = o["margin"].number();
    m.profile = parse_profile(o);
    o.finish();
    return std::make_shared<BoxMask>(m);
  }
  if (name == "gradient") {
    GradientMask::Options m;
    m.axis = parse_mask_axis(o["axis"]);
    const json::Value range = o["range"];
    const std::vector<double> r = range.numbers();
    if (r.size() != 2) range.expected("[start, end] (two numbers)");
    m.range = {r[0], r[1]};
    m.profile = parse_profile(o);
    o.finish();
    return std::make_shared<GradientMask>(m);
  }
  if (name == "curve") {
    CurveMask::Options m{parse_curve(o["curve"]), 1.0, {}};
    m.radius = o["radius"].number();
    m.profile = parse_profile(o);
    o.finish();
    return std::make_shared<CurveMask>(std::move(m));
  }
  kind.fail("unknown mask \"" + name + "\" (expected sphere, box, gradient or curve)");
}

void write_profile(const MaskProfile& p, json::Ordered& out) {
  if (p.falloff != Falloff::smooth) out["falloff"] = falloff_name(p.falloff);
  if (p.invert) out["invert"] = true;
}

json::Ordered write_mask(const Mask& mask) {
  json::Ordered o;
  o["mask"] = mask.type();
  if (const auto* s = dynamic_cast<const SphereMask*>(&mask)) {
    o["center"] = json::vec3(s->options().center);
    o["radius"] = s->options().radius;
    write_profile(s->options().profile, o);
  } else if (const auto* b = dynamic_cast<const BoxMask*>(&mask)) {
    o["min"] = json::vec3(b->options().min);
    o["max"] = json::vec3(b->options().max);
    o["margin"] = b->options().margin;
    write_profile(b->options().profile, o);
  } else if (const auto* g = dynamic_cast<const GradientMask*>(&mask)) {
    const Vec3& a = g->options().axis;
    const char* axis_name = a == Vec3::UnitX()   ? "x"
                            : a == Vec3::UnitY() ? "y"
                            : a == Vec3::UnitZ() ? "z"
                                                 : nullptr;
    if (axis_name)
      o["axis"] = axis_name;
    else
      o["axis"] = json::vec3(a);
    o["range"] = json::numbers({g->options().range[0], g->options().range[1]});
    write_profile(g->options().profile, o);
  } else if (const auto* c = dynamic_cast<const CurveMask*>(&mask)) {
    o["curve"] = write_curve(c->options().curve);
    o["radius"] = c->options().radius;
    write_profile(c->options().profile, o);
  } else {
    throw Error("serialize_rig: mask \"" + mask.type() + "\" is not a rig mask");
  }
  return o;
}

}  // namespace

StageWeight parse_weight(const json::Value& value, const std::string& directory) {
  StageWeight w;
  if (value.is_number()) {
    w.value = value.number();
    if (!(w.value >= 0 && w.value <= 1))
      value.fail("must be in [0, 1], got " + number_text(w.value));
    return w;
  }
  if (!value.is_object())
    value.expected(
        "a number in [0, 1] or an object with \"vertex_property\", \"file\" or \"mask\"");
  json::Object o = value.object();
  const char* source = nullptr;
  for (const char* key : kSources) {
    if (!o.has(key)) continue;
    if (source)
      throw InputError::at_path(value.file(), o.path(key),
                                "a weight has one source: \"" + std::string(source) +
                                    "\" and \"" + key + "\" both given");
    source = key;
  }
  if (!source) value.fail("expected one of \"vertex_property\", \"file\" or \"mask\"");
  const std::string s = source;
  if (s == "mask") {
    w.source = WeightSource::mask;
    try {
      w.mask = parse_mask(o);
    } catch (const InputError& e) {
      if (e.file() != "<mask>") throw;
      rethrow_at(e, value.file(), value.path());
    }
    return w;
  }
  const json::Value name = o[source];
  w.name = name.string();
  if (w.name.empty()) name.fail("must not be empty");
  o.finish();
  if (s == "file") {
    w.source = WeightSource::file;
    w.directory = directory;
  } else {
    w.source = WeightSource::vertex_property;
  }
  return w;
}

std::optional<json::Ordered> write_weight(const StageWeight& weight) {
  switch (weight.source) {
    case WeightSource::constant:
      if (weight.value == 1.0) return std::nullopt;
      return json::Ordered(weight.value);
    case WeightSource::vertex_property: {
      json::Ordered o;
      o["vertex_property"] = weight.name;
      return o;
    }
    case WeightSource::file: {
      json::Ordered o;
      o["file"] = weight.name;
      return o;
    }
    case WeightSource::mask:
      return write_mask(*weight.mask);
  }
  return std::nullopt;
}

}  // namespace warpkit::rig_detail
