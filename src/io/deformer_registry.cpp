#include "io/deformer_registry.h"

#include "warpkit/core/rig.h"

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

void add_controls(const Warp& warp, DeformerControls& controls) {
  if (const auto* rig = dynamic_cast<const Rig*>(&warp)) {
    for (const Stage& s : rig->stages())
      if (s.enabled) add_controls(*s.warp, controls);
    return;
  }
  const rig_detail::DeformerEntry* e = rig_detail::find_entry(warp.type());
  if (e && e->controls) e->controls(warp, controls);
}

}  // namespace warpkit
