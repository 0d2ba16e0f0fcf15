// The `lattice` rig entry (warps/lattice.h; docs/rig-format.md "lattice"): origin, axes,
// divisions, points (omitted when undeformed), interpolation (omitted when bspline).
#include "warpkit/warps/lattice.h"

#include <string>

#include "io/curve_json.h"
#include "io/deformer_registry.h"
#include "io/json_writer.h"

namespace warpkit::rig_detail {

namespace {

constexpr LatticeInterpolation kInterpolations[] = {
    LatticeInterpolation::bspline, LatticeInterpolation::bezier, LatticeInterpolation::cardinal,
    LatticeInterpolation::catmull_rom, LatticeInterpolation::linear};

LatticeInterpolation read_interpolation(const json::Value& v) {
  const std::string name = v.string();
  for (LatticeInterpolation k : kInterpolations)
    if (name == interpolation_name(k)) return k;
  v.fail("unknown interpolation \"" + name +
         "\" (expected bspline, bezier, cardinal, catmull_rom or linear)");
}

std::shared_ptr<Warp> parse_lattice(json::Object& d) {
  Lattice::Options o;
  o.origin = d["origin"].vec3();
  const json::Value axes = d["axes"];
  const std::vector<Vec3> a = axes.points();
  if (a.size() != 3) axes.expected("three axes [[x, y, z], [x, y, z], [x, y, z]]");
  for (std::size_t i = 0; i < 3; ++i) o.axes[i] = a[i];
  const json::Value divisions = d["divisions"];
  const std::vector<json::Value> n = divisions.array();
  if (n.size() != 3) divisions.expected("[l, m, n] (three whole numbers)");
  for (std::size_t i = 0; i < 3; ++i) {
    const long long v = n[i].integer();
    // Out of int's range: still the constructor's message, without overflowing the cast.
    o.divisions[i] = v < 0                        ? -1
                     : v > Lattice::max_divisions ? Lattice::max_divisions + 1
                                                  : static_cast<int>(v);
    if (o.divisions[i] != v)
      n[i].fail("must be between 2 and " + std::to_string(Lattice::max_divisions) + ", got " +
                std::to_string(v));
  }
  if (const std::optional<json::Value> p = d.get("points")) o.points = p->points();
  if (const std::optional<json::Value> k = d.get("interpolation"))
    o.interpolation = read_interpolation(*k);
  d.finish();
  try {
    return std::make_shared<MapWarp<Lattice>>(Lattice(std::move(o)));
  } catch (const InputError& e) {
    rethrow_at(e, d.file(), d.path());
  }
}

const Lattice& lattice_of(const Warp& w) { return dynamic_cast<const MapWarp<Lattice>&>(w).map(); }

void write_lattice(const Warp& warp, json::Ordered& out) {
  const Lattice& l = lattice_of(warp);
  const Lattice::Options& o = l.options();
  out["origin"] = json::vec3(o.origin);
  out["axes"] = json::points({o.axes.begin(), o.axes.end()});
  out["divisions"] = json::Ordered::array({o.divisions[0], o.divisions[1], o.divisions[2]});
  if (!l.undeformed()) out["points"] = json::points(o.points);
  if (o.interpolation != LatticeInterpolation::bspline)
    out["interpolation"] = interpolation_name(o.interpolation);
}

void lattice_controls(const Warp& warp, DeformerControls& controls) {
  const Lattice& l = lattice_of(warp);
  controls.lattices.push_back({l.options().divisions, l.reference(), l.deformed()});
}

}  // namespace

DeformerEntry lattice_entry() {
  return {{"lattice", false, false, "moves space with its lattice points"},
          parse_lattice,
          write_lattice,
          lattice_controls};
}

}  // namespace warpkit::rig_detail
