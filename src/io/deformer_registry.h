#pragma once
/// \file deformer_registry.h (internal)
/// One entry per deformer type: its parser, its canonical writer and its controls. Each type's
/// entry is made in its own file under src/io/deformers/ and listed once in
/// src/io/deformer_registry.cpp.

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>

#include "io/json_reader.h"
#include "warpkit/io/deformer_registry.h"

namespace warpkit::rig_detail {

struct DeformerEntry {
  DeformerTypeInfo info;
  /// Reads the deformer's own fields (`type`, `name` and `enabled` are read by the rig
  /// parser), calls finish() and returns the warp. Errors name the JSON path.
  std::function<std::shared_ptr<Warp>(json::Object& deformer)> parse;
  /// Writes the warp's own fields into `out` in canonical order, fields at their defaults
  /// omitted (docs/rig-format.md, "Canonical form").
  std::function<void(const Warp& warp, nlohmann::ordered_json& out)> serialize;
  /// Appends what the deformer draws; empty: nothing.
  std::function<void(const Warp& warp, DeformerControls& controls)> controls;
};

/// Every registered entry, in registration order.
const std::vector<DeformerEntry>& registry();
/// The entry of `type`, or nullptr.
const DeformerEntry* find_entry(std::string_view type);

// One per file in src/io/deformers/.
DeformerEntry twist_entry();
DeformerEntry taper_entry();
DeformerEntry bend_entry();
DeformerEntry shear_entry();
DeformerEntry lattice_entry();
DeformerEntry wires_entry();
DeformerEntry points_entry();
DeformerEntry surface_entry();
DeformerEntry path_entry();

}  // namespace warpkit::rig_detail
