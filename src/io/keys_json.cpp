// KEYS of rig files, read and written (io/keys_json.h).
#include "io/keys_json.h"

namespace warpkit::rig_detail {

KeyTrack parse_keys(const json::Value& value) {
  KeyInterp interp = KeyInterp::linear;
  std::optional<json::Value> list;
  std::optional<json::Object> object;
  if (value.is_object()) {
    object.emplace(value.object());
    list = (*object)["keys"];
    if (const std::optional<json::Value> i = object->get("interp")) {
      const std::string name = i->string();
      if (name == "linear")
        interp = KeyInterp::linear;
      else if (name == "smooth")
        interp = KeyInterp::smooth;
      else if (name == "step")
        interp = KeyInterp::step;
      else
        i->fail("unknown interp \"" + name + "\" (expected linear, smooth or step)");
    }
    object->finish();
  } else if (value.is_array()) {
    list = value;
  } else {
    value.expected("[[t, value], ...] or {\"keys\": ..., \"interp\": ...}");
  }
  std::vector<Key> keys;
  for (const json::Value& k : list->array()) {
    const std::vector<json::Value> pair = k.array();
    if (pair.size() != 2) k.expected("[t, value]");
    keys.push_back({pair[0].number(), pair[1].number()});
  }
  try {
    return KeyTrack(std::move(keys), interp);
  } catch (const InputError& e) {
    // KeyTrack's locations are indices ("[2][0]"): appended to the list's path as they are.
    throw InputError::at_path(list->file(), list->path() + e.location(), e.message());
  }
}

json::Ordered write_keys(const KeyTrack& track) {
  json::Ordered list = json::Ordered::array();
  for (const Key& k : track.keys()) list.push_back(json::Ordered::array({k.t, k.value}));
  if (track.interp() == KeyInterp::linear) return list;
  json::Ordered o;
  o["keys"] = std::move(list);
  o["interp"] = key_interp_name(track.interp());
  return o;
}

}  // namespace warpkit::rig_detail
