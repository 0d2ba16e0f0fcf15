#include "warpkit/io/rig.h"

#include <stdexcept>

#include "io/deformer_registry.h"
#include "io/json_reader.h"
#include "io/json_writer.h"
#include "io/rig_json.h"

namespace warpkit {

namespace {

/// One entry of `deformers`: type, the optional name and enabled, then the type's own fields.
Stage parse_stage(json::Object& deformer) {
  const json::Value type_value = deformer["type"];
  const std::string type = type_value.string();
  const rig_detail::DeformerEntry* entry = rig_detail::find_entry(type);
  if (!entry)
    type_value.fail("unknown deformer type \"" + type + "\" (expected " + deformer_type_list() +
                    ")");
  Stage stage;
  if (const std::optional<json::Value> n = deformer.get("name")) {
    stage.name = n->string();
    if (stage.name.empty()) n->fail("must not be empty (leave the field out for no name)");
  }
  stage.enabled = deformer.boolean("enabled", true);
  stage.warp = entry->parse(deformer);
  return stage;
}

}  // namespace

Rig rig_detail::rig_from_json(const nlohmann::json& root, const std::string& file,
                              const json::TrackContext* tracks) {
  json::Object top(root, file, "", tracks);
  Rig rig;
  const json::Value list = top["deformers"];
  for (const json::Value& d : list.array()) {
    json::Object deformer = d.object();
    Stage stage = parse_stage(deformer);
    if (!stage.name.empty())
      if (const std::optional<std::size_t> other = rig.find(stage.name))
        throw InputError::at_path(file, d.path() + ".name",
                                  "\"" + stage.name + "\" is already the name of deformers[" +
                                      std::to_string(*other) + "]");
    rig.push_back(std::move(stage.warp), std::move(stage.name), stage.enabled);
  }
  top.finish();
  return rig;
}

namespace {

json::Ordered stage_json(const Stage& stage) {
  const std::string type = stage.warp->type();
  const rig_detail::DeformerEntry* entry = rig_detail::find_entry(type);
  if (!entry) throw Error("serialize_rig: \"" + type + "\" is not a registered deformer type");
  json::Ordered o;
  o["type"] = type;
  if (!stage.name.empty()) o["name"] = stage.name;
  if (!stage.enabled) o["enabled"] = false;
  entry->serialize(*stage.warp, o);
  return o;
}

json::Ordered rig_json(const Rig& rig) {
  json::Ordered list = json::Ordered::array();
  for (const Stage& s : rig.stages()) list.push_back(stage_json(s));
  json::Ordered root;
  root["deformers"] = std::move(list);
  return root;
}

/// Splits `wires[0].deformed.points[2]` into keys and indices.
struct PathStep {
  std::string key;  ///< empty for an index step
  std::size_t index = 0;
};

std::vector<PathStep> split_path(std::string_view path, const std::string& file,
                                 const std::string& base) {
  std::vector<PathStep> steps;
  std::size_t i = 0;
  auto bad = [&]() -> InputError {
    return InputError::at_path(file, base,
                               "malformed parameter path \"" + std::string(path) + "\"");
  };
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string_view::npos || close == i + 1) throw bad();
      PathStep s;
      for (std::size_t k = i + 1; k < close; ++k) {
        if (path[k] < '0' || path[k] > '9') throw bad();
        s.index = s.index * 10 + static_cast<std::size_t>(path[k] - '0');
      }
      steps.push_back(s);
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
    } else {
      std::size_t end = i;
      while (end < path.size() && path[end] != '.' && path[end] != '[') ++end;
      if (end == i) throw bad();
      steps.push_back({std::string(path.substr(i, end - i)), 0});
      i = end;
      if (i < path.size() && path[i] == '.') ++i;
    }
  }
  if (steps.empty()) throw bad();
  return steps;
}

}  // namespace

Rig parse_rig(std::string_view text, const std::string& source_name) {
  return rig_detail::rig_from_json(json::parse(text, source_name), source_name, nullptr);
}

Rig read_rig(const std::string& path) {
  return rig_detail::rig_from_json(json::parse_file(path), path, nullptr);
}

std::string serialize_rig(const Rig& rig) { return json::canonical_text(rig_json(rig)); }

std::string serialize_stage(const Rig& rig, std::size_t stage) {
  return json::canonical_text(stage_json(rig.stage(stage)));
}

void set_parameter(Rig& rig, std::size_t stage, std::string_view path, std::string_view value,
                   const std::string& source_name) {
  const Stage& current = rig.stage(stage);
  const std::string base = "deformers[" + std::to_string(stage) + "]";
  // The stage as plain JSON, the value put at the path, the whole object parsed again.
  nlohmann::json object = nlohmann::json::parse(json::canonical_text(stage_json(current)));
  const nlohmann::json parsed_value = json::parse(value, source_name);
  nlohmann::json* at = &object;
  std::string where = base;
  const std::vector<PathStep> steps = split_path(path, source_name, base);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const PathStep& s = steps[k];
    const bool last = k + 1 == steps.size();
    if (!s.key.empty()) {
      if (!at->is_object()) throw InputError::at_path(source_name, where, "is not an object");
      where += "." + s.key;
      // A missing field may be set (it takes the place of its default) only as the last step.
      if (!at->contains(s.key) && !last)
        throw InputError::at_path(source_name, where, "no such field");
      at = &(*at)[s.key];
    } else {
      where = json::index_path(where, s.index);
      if (!at->is_array() || s.index >= at->size())
        throw InputError::at_path(source_name, where, "no such element");
      at = &(*at)[s.index];
    }
  }
  *at = parsed_value;
  json::Object deformer(object, source_name, base);
  Stage changed = parse_stage(deformer);
  if (!changed.name.empty())
    if (const std::optional<std::size_t> other = rig.find(changed.name); other && *other != stage)
      throw InputError::at_path(source_name, base + ".name",
                                "\"" + changed.name + "\" is already the name of deformers[" +
                                    std::to_string(*other) + "]");
  rig.set_warp(stage, std::move(changed.warp));
  rig.set_name(stage, std::move(changed.name));
  rig.set_enabled(stage, changed.enabled);
}

}  // namespace warpkit
