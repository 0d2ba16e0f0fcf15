#include "warpkit/io/rig.h"

#include <filesystem>
#include <stdexcept>

#include "io/deformer_registry.h"
#include "io/weight_json.h"
#include "io/json_reader.h"
#include "io/json_writer.h"
#include "io/rig_json.h"

namespace warpkit {

namespace {

/// One entry of `deformers`: type, the optional name, enabled and weight, then the type's own
/// fields. `directory`: where the rig's weight files are (the rig file's directory).
Stage parse_stage(json::Object& deformer, const std::string& directory) {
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
  if (const std::optional<json::Value> w = deformer.get("weight")) {
    StageWeight weight = rig_detail::parse_weight(*w, directory);
    // `"weight": 1` is the default: the stage has none (as its canonical form, which omits it).
    if (weight.source != WeightSource::constant || weight.value != 1.0)
      stage.weight = std::move(weight);
  }
  stage.warp = entry->parse(deformer);
  return stage;
}

/// The directory a rig's relative weight files are resolved in: the rig file's, or none for
/// text that did not come from a file ("<rig>").
std::string rig_directory(const std::string& file) {
  if (file.empty() || file.front() == '<') return {};
  return std::filesystem::path(file).parent_path().string();
}

}  // namespace

Rig rig_detail::rig_from_json(const nlohmann::json& root, const std::string& file,
                              const json::TrackContext* tracks) {
  json::Object top(root, file, "", tracks);
  const std::string directory = rig_directory(file);
  Rig rig;
  const json::Value list = top["deformers"];
  for (const json::Value& d : list.array()) {
    json::Object deformer = d.object();
    Stage stage = parse_stage(deformer, directory);
    if (!stage.name.empty())
      if (const std::optional<std::size_t> other = rig.find(stage.name))
        throw InputError::at_path(file, d.path() + ".name",
                                  "\"" + stage.name + "\" is already the name of deformers[" +
                                      std::to_string(*other) + "]");
    rig.push_back(std::move(stage.warp), std::move(stage.name), stage.enabled);
    if (stage.weight) rig.set_weight(rig.size() - 1, std::move(stage.weight));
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
  if (stage.weight)
    if (std::optional<json::Ordered> w = rig_detail::write_weight(*stage.weight))
      o["weight"] = std::move(*w);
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
  // A weight file keeps resolving where it did (the rig file's directory).
  Stage changed =
      parse_stage(deformer, current.weight ? current.weight->directory : std::string());
  if (!changed.name.empty())
    if (const std::optional<std::size_t> other = rig.find(changed.name); other && *other != stage)
      throw InputError::at_path(source_name, base + ".name",
                                "\"" + changed.name + "\" is already the name of deformers[" +
                                    std::to_string(*other) + "]");
  rig.set_warp(stage, std::move(changed.warp));
  rig.set_name(stage, std::move(changed.name));
  rig.set_enabled(stage, changed.enabled);
  rig.set_weight(stage, std::move(changed.weight));
}

}  // namespace warpkit
