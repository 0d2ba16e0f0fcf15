// KEYS of rig files, read and written (io/keys_json.h).
#include "io/keys_json.h"

#include <limits>

namespace warpkit::rig_detail {

namespace {

KeyInterp parse_interp(json::Object& object) {
  const std::optional<json::Value> i = object.get("interp");
  if (!i) return KeyInterp::linear;
  const std::string name = i->string();
  if (name == "linear") return KeyInterp::linear;
  if (name == "smooth") return KeyInterp::smooth;
  if (name == "step") return KeyInterp::step;
  i->fail("unknown interp \"" + name + "\" (expected linear, smooth or step)");
}

}  // namespace

KeyTrack parse_keys(const json::Value& value) {
  KeyInterp interp = KeyInterp::linear;
  std::optional<json::Value> list;
  std::optional<json::Object> object;
  if (value.is_object()) {
    object.emplace(value.object());
    list = (*object)["keys"];
    interp = parse_interp(*object);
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
    keys.push_back({pair[0].fixed_number("a key position"), pair[1].number()});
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

namespace warpkit::json {

// A track (docs/animation.md "Tracks"): {"keys": [[time, value], ...], "interp": ...}, each value
// a number (width 1) or [x, y, z] (width 3, one KeyTrack per coordinate).
std::vector<double> Value::track_value(std::size_t width) const {
  Object object(*j_, *file_, path_);  // no TrackContext: a track inside a track is an error
  const Value list = object["keys"];
  const KeyInterp interp = rig_detail::parse_interp(object);
  object.finish();
  std::vector<std::vector<Key>> keys(width);
  for (const Value& k : list.array(1)) {
    const std::vector<Value> pair = k.array();
    if (pair.size() != 2) k.expected(width == 1 ? "[time, value]" : "[time, [x, y, z]]");
    const double time = pair[0].number();
    if (width == 1) {
      if (pair[1].is_array()) pair[1].fail("expected a number (a track of points where one number is read)");
      keys[0].push_back({time, pair[1].number()});
    } else {
      if (pair[1].is_number()) pair[1].fail("expected [x, y, z] (a track of numbers where a point is read)");
      const Vec3 p = pair[1].vec3();
      for (std::size_t c = 0; c < width; ++c) keys[c].push_back({time, p[static_cast<Eigen::Index>(c)]});
    }
  }
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<double> out(width);
  for (std::size_t c = 0; c < width; ++c) {
    try {
      out[c] = KeyTrack(std::move(keys[c]), interp, -inf, inf).value(tracks_->time);
    } catch (const InputError& e) {
      throw InputError::at_path(list.file(), list.path() + e.location(), e.message());
    }
  }
  if (tracks_->paths) tracks_->paths->push_back(path_);
  if (tracks_->key_times)
    for (const Value& k : list.array()) tracks_->key_times->push_back(k.array()[0].number());
  return out;
}

}  // namespace warpkit::json
