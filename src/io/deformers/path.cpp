#include "warpkit/warps/path.h"

#include "io/curve_json.h"
#include "io/deformer_registry.h"
#include "io/keys_json.h"

// The `path` rig entry (warps/path.h; docs/rig-format.md "path").
namespace warpkit::rig_detail {

namespace {

template <class Enum, std::size_t n>
Enum parse_choice(json::Object& d, const char* key, Enum fallback,
                  const std::pair<const char*, Enum> (&choices)[n], const char* expected) {
  const std::optional<json::Value> v = d.get(key);
  if (!v) return fallback;
  const std::string name = v->string();
  for (const auto& [text, value] : choices)
    if (name == text) return value;
  v->fail("unknown " + std::string(key) + " \"" + name + "\" (expected " + expected + ")");
}

std::shared_ptr<Warp> parse_path(json::Object& d) {
  Curve curve = parse_curve(d["curve"]);
  Path::Options o;
  o.axis = parse_axis(d["axis"]);
  o.origin = d.vec3("origin", Vec3::Zero());
  o.mode = parse_choice(d, "mode", PathMode::keep_length,
                        {{"keep_length", PathMode::keep_length}, {"fit", PathMode::fit}},
                        "keep_length or fit");
  if (const std::optional<json::Value> r = d.get("range")) {
    const std::vector<json::Value> ends = r->array();
    if (ends.size() != 2) r->expected("[lo, hi]");
    o.range = AxisRange{ends[0].number(), ends[1].number()};
  }
  o.offset = d.number("offset", 0.0);
  o.stretch = d.number("stretch", 1.0);
  if (const std::optional<json::Value> u = d.get("up")) o.up = u->vec3();
  o.frame =
      parse_choice(d, "frame", PathFrame::rmf,
                   {{"rmf", PathFrame::rmf}, {"frenet", PathFrame::frenet}, {"up", PathFrame::up}},
                   "rmf, frenet or up");
  if (const std::optional<json::Value> c = d.get("close_frame")) o.close_frame = c->boolean();
  if (const std::optional<json::Value> k = d.get("twist_keys")) o.twist_keys = parse_keys(*k);
  if (const std::optional<json::Value> k = d.get("scale_keys")) o.scale_keys = parse_keys(*k);
  o.volume = parse_choice(d, "volume", PathVolume::none,
                          {{"none", PathVolume::none}, {"keep", PathVolume::keep}}, "none or keep");
  d.finish();
  try {
    return std::make_shared<MapWarp<Path>>(Path(std::move(curve), std::move(o)));
  } catch (const InputError& e) {
    rethrow_at(e, d.file(), d.path());
  }
}

void write_path(const Warp& warp, json::Ordered& out) {
  const Path& p = dynamic_cast<const MapWarp<Path>&>(warp).map();
  const Path::Options& o = p.options();
  out["curve"] = write_curve(p.curve());
  out["axis"] = axis_name(o.axis);
  if (o.origin != Vec3::Zero()) out["origin"] = json::vec3(o.origin);
  if (o.mode != PathMode::keep_length) out["mode"] = path_mode_name(o.mode);
  if (o.range) out["range"] = json::Ordered::array({o.range->lo, o.range->hi});
  if (o.offset != 0) out["offset"] = o.offset;
  if (o.stretch != 1) out["stretch"] = o.stretch;
  if (o.up) out["up"] = json::vec3(*o.up);
  if (o.frame != PathFrame::rmf) out["frame"] = path_frame_name(o.frame);
  if (o.close_frame) out["close_frame"] = *o.close_frame;
  if (o.twist_keys) out["twist_keys"] = write_keys(*o.twist_keys);
  if (o.scale_keys) out["scale_keys"] = write_keys(*o.scale_keys);
  if (o.volume != PathVolume::none) out["volume"] = path_volume_name(o.volume);
}

void path_controls(const Warp& warp, DeformerControls& controls) {
  const Path& p = dynamic_cast<const MapWarp<Path>&>(warp).map();
  // The curve the object is laid along; it does not move, and there is no radius.
  controls.curves.push_back({p.curve(), p.curve(), 0.0});
  // The frame the object follows, twist and scale keys included: at arc lengths σ = L·i/24 the
  // images of the axis point q (α where σ lands) and of q + e_b, q + e_c (p' is affine in β, γ,
  // so the differences are exactly k·Rot(T, τ)·N and k·Rot(T, τ)·B), normalised.
  const Path::Options& o = p.options();
  const int a = static_cast<int>(o.axis), b = (a + 1) % 3, c = (a + 2) % 3;
  DeformerControls::FrameTicks ticks;
  ticks.deformed = true;
  constexpr int kTicks = 24;
  for (int i = 0; i <= kTicks; ++i) {
    const double sigma = p.length() * i / kTicks;
    double alpha = (sigma - o.offset) / o.stretch;
    if (o.mode == PathMode::fit && o.range)
      alpha = o.range->lo +
              (sigma - o.offset) * (o.range->hi - o.range->lo) / (o.stretch * p.length());
    const Vec3 q = o.origin + alpha * Vec3::Unit(a);
    const Vec3 at = p.apply(q);
    const Vec3 n = p.apply(q + Vec3::Unit(b)) - at, bn = p.apply(q + Vec3::Unit(c)) - at;
    if (!(n.norm() > 0) || !(bn.norm() > 0)) continue;  // scale keys at 0: no frame to draw
    ticks.points.push_back(at);
    ticks.normals.push_back(n.normalized());
    ticks.binormals.push_back(bn.normalized());
  }
  controls.frames.push_back(std::move(ticks));
}

}  // namespace

DeformerEntry path_entry() {
  return {
      {"path", false, false, "lays its axis along a curve"}, parse_path, write_path, path_controls};
}

}  // namespace warpkit::rig_detail
