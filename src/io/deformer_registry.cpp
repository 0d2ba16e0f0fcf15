#include "io/deformer_registry.h"

#include "warpkit/core/rig.h"
#include "warpkit/warps/mask.h"

namespace warpkit {

namespace rig_detail {

const std::vector<DeformerEntry>& registry() {
  // The registration list: one line per deformer type, in the order `rig check` lists them.
  static const std::vector<DeformerEntry> entries = {
      twist_entry(), taper_entry(),  bend_entry(),    shear_entry(),   lattice_entry(),
      wires_entry(), points_entry(), surface_entry(), path_entry(),
  };
  return entries;
}

const DeformerEntry* find_entry(std::string_view type) {
  for (const DeformerEntry& e : registry())
    if (e.info.name == type) return &e;
  return nullptr;
}

}  // namespace rig_detail

const std::vector<DeformerTypeInfo>& deformer_types() {
  static const std::vector<DeformerTypeInfo> types = [] {
    std::vector<DeformerTypeInfo> t;
    for (const rig_detail::DeformerEntry& e : rig_detail::registry()) t.push_back(e.info);
    return t;
  }();
  return types;
}

const DeformerTypeInfo* find_deformer_type(std::string_view name) {
  const rig_detail::DeformerEntry* e = rig_detail::find_entry(name);
  return e ? &e->info : nullptr;
}

std::string deformer_type_list() {
  const std::vector<DeformerTypeInfo>& types = deformer_types();
  std::string list;
  for (std::size_t i = 0; i < types.size(); ++i) {
    if (i > 0) list += i + 1 == types.size() ? " or " : ", ";
    list += types[i].name;
  }
  return list;
}

namespace {

/// A stage's mask as handles: a sphere as its centre with the radius, a curve with its radius,
/// a box as a 2 × 2 × 2 cage (reference and deformed alike); a gradient has none.
void add_mask_controls(const Mask& mask, DeformerControls& controls) {
  if (const auto* s = dynamic_cast<const SphereMask*>(&mask)) {
    const Vec3 c = s->options().center;
    controls.points.push_back({{c}, {c}, {s->options().radius}});
  } else if (const auto* c = dynamic_cast<const CurveMask*>(&mask)) {
    controls.curves.push_back({c->options().curve, c->options().curve, c->options().radius});
  } else if (const auto* b = dynamic_cast<const BoxMask*>(&mask)) {
    const Vec3 lo = b->options().min, hi = b->options().max;
    std::vector<Vec3> corners;
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i)
          corners.emplace_back(i ? hi.x() : lo.x(), j ? hi.y() : lo.y(), k ? hi.z() : lo.z());
    controls.lattices.push_back({{2, 2, 2}, corners, corners});
  }
}

}  // namespace

void add_controls(const Warp& warp, DeformerControls& controls) {
  if (const auto* rig = dynamic_cast<const Rig*>(&warp)) {
    for (const Stage& s : rig->stages()) {
      if (!s.enabled) continue;
      add_controls(*s.warp, controls);
      if (s.weight && s.weight->source == WeightSource::mask)
        add_mask_controls(*s.weight->mask, controls);
    }
    return;
  }
  const rig_detail::DeformerEntry* e = rig_detail::find_entry(warp.type());
  if (e && e->controls) e->controls(warp, controls);
}

}  // namespace warpkit
