#include "warpkit/io/rig.h"

#include "io/json_reader.h"
#include "io/rig_parsers.h"

namespace warpkit {

namespace {

Rig rig_from_json(const nlohmann::json& root, const std::string& file) {
  json::Object top(root, file, "");
  Rig rig;
  const std::vector<json::Value> deformers = top["deformers"].array();
  for (const json::Value& d : deformers) {
    json::Object deformer = d.object();
    const json::Value type_value = deformer["type"];
    const std::string type = type_value.string();
    std::shared_ptr<const Warp> warp = rig_detail::parse_global_warp(deformer, type);
    if (!warp) warp = rig_detail::parse_local_warp(deformer, type);
    if (!warp)
      type_value.fail("unknown deformer type \"" + type +
                      "\" (expected twist, taper, bend, shear, wires, points or surface)");
    rig.push_back(std::move(warp));
  }
  top.finish();
  return rig;
}

}  // namespace

Rig parse_rig(std::string_view text, const std::string& source_name) {
  return rig_from_json(json::parse(text, source_name), source_name);
}

Rig read_rig(const std::string& path) { return rig_from_json(json::parse_file(path), path); }

}  // namespace warpkit
