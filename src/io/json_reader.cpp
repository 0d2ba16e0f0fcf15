#include "io/json_reader.h"

#include "core/number_text.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace warpkit::json {

namespace {

std::size_t line_of(std::string_view text, std::size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<long>(byte), '\n'));
}

std::string key_path(const std::string& path, const char* key) {
  return path.empty() ? std::string(key) : path + "." + key;
}

}  // namespace

nlohmann::json parse(std::string_view text, const std::string& file) {
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos)
    throw InputError::in_file(file, "empty file, expected a JSON object");
  // The callback sees every nesting level as it opens: refuse deep input before recursing.
  int deepest = 0;
  auto limit_depth = [&deepest](int depth, nlohmann::json::parse_event_t event, nlohmann::json&) {
    if (event == nlohmann::json::parse_event_t::object_start ||
        event == nlohmann::json::parse_event_t::array_start) {
      if (depth >= max_depth) {
        deepest = depth;
        throw std::length_error("nesting");
      }
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text.begin(), text.end(), limit_depth);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    // nlohmann's message: "[json.exception.parse_error.101] parse error at line 1, column 5: ..."
    const std::size_t colon = what.find(": ", what.find("parse error"));
    std::string reason = colon == std::string::npos ? what : what.substr(colon + 2);
    return [&]() -> nlohmann::json {
      throw InputError::at_line(file, line_of(text, e.byte == 0 ? 0 : e.byte - 1), "invalid JSON: " + reason);
    }();
  } catch (const std::length_error&) {
    throw InputError::in_file(file, "JSON nested deeper than " + std::to_string(max_depth) + " levels");
  } catch (const nlohmann::json::exception& e) {
    // Drop nlohmann's "[json.exception.out_of_range.406] " prefix.
    std::string what = e.what();
    const std::size_t close = what.find("] ");
    if (what.rfind("[json.exception", 0) == 0 && close != std::string::npos) what = what.substr(close + 2);
    throw InputError::in_file(file, "invalid JSON: " + what);
  }
}

nlohmann::json parse_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError::in_file(path, "cannot open file for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError::in_file(path, "read error");
  return parse(buffer.str(), path);
}

std::string describe(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::boolean: return j.get<bool>() ? "true" : "false";
    case nlohmann::json::value_t::string: {
      std::string s = j.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 40) + "...";
      return "\"" + s + "\"";
    }
    case nlohmann::json::value_t::array: return "an array";
    case nlohmann::json::value_t::object: return "an object";
    case nlohmann::json::value_t::discarded: return "nothing";
    default: return j.dump();
  }
}

std::string index_path(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// ---------------------------------------------------------------------------------------------

void Value::fail(const std::string& message) const { throw InputError::at_path(*file_, path_, message); }

void Value::expected(const std::string& what) const {
  // A track where no number or point is read: say so rather than "got an object".
  if (tracks_ && is_track()) fail("cannot be animated (expected " + what + " here; tracks are for numbers and points)");
  fail("expected " + what + ", got " + describe(*j_));
}

double Value::number() const {
  if (is_track()) {
    if (!tracks_) fail("is a track (a value keyed over time): only an animated rig reads tracks (warpkit animate)");
    return track_value(1)[0];
  }
  if (!j_->is_number()) expected("a number");
  const double v = j_->get<double>();
  if (!std::isfinite(v)) fail("number is not finite");
  return v;
}

double Value::positive_number() const {
  const double v = number();
  // A track's value is quoted as the number it gave at this time.
  if (!(v > 0)) fail("must be > 0, got " + (is_track() ? number_text(v) : describe(*j_)));
  return v;
}

double Value::fixed_number(const char* what) const {
  if (tracks_ && is_track()) fail(std::string("cannot be animated (") + what + ")");
  return Value(*j_, *file_, path_).number();
}

std::vector<double> Value::fixed_numbers(const char* what) const {
  if (tracks_ && is_track()) fail(std::string("cannot be animated (") + what + ")");
  std::vector<double> out;
  for (const Value& v : array()) out.push_back(v.fixed_number(what));
  return out;
}

long long Value::integer() const {
  if (tracks_ && is_track()) fail("cannot be animated (a whole number)");
  if (j_->is_number_integer()) return j_->get<long long>();
  const double v = j_->is_number() ? j_->get<double>() : NAN;
  if (!j_->is_number() || !std::isfinite(v) || v != std::floor(v) || std::fabs(v) > 9e15)
    expected("a whole number");
  return static_cast<long long>(v);
}

std::string Value::string() const {
  if (!j_->is_string()) expected("a string");
  return j_->get<std::string>();
}

bool Value::boolean() const {
  if (!j_->is_boolean()) expected("true or false");
  return j_->get<bool>();
}

Vec3 Value::vec3() const {
  if (tracks_ && is_track()) {
    const std::vector<double> p = track_value(3);
    return Vec3(p[0], p[1], p[2]);
  }
  if (!j_->is_array() || j_->size() != 3) expected("[x, y, z]");
  Vec3 v;
  for (std::size_t i = 0; i < 3; ++i) v[static_cast<Eigen::Index>(i)] = Value((*j_)[i], *file_, index_path(path_, i), tracks_).number();
  return v;
}

std::vector<Value> Value::array() const {
  if (!j_->is_array()) expected("an array");
  std::vector<Value> out;
  out.reserve(j_->size());
  for (std::size_t i = 0; i < j_->size(); ++i) out.emplace_back((*j_)[i], *file_, index_path(path_, i), tracks_);
  return out;
}

std::vector<Value> Value::array(std::size_t min_size) const {
  std::vector<Value> out = array();
  if (out.size() < min_size)
    fail("expected at least " + std::to_string(min_size) + " entries, got " + std::to_string(out.size()));
  return out;
}

std::vector<double> Value::numbers() const {
  std::vector<double> out;
  for (const Value& v : array()) out.push_back(v.number());
  return out;
}

std::vector<Vec3> Value::points() const {
  std::vector<Vec3> out;
  for (const Value& v : array()) out.push_back(v.vec3());
  return out;
}

Object Value::object() const { return Object(*j_, *file_, path_, tracks_); }

// ---------------------------------------------------------------------------------------------

Object::Object(const nlohmann::json& j, const std::string& file, std::string path,
               const TrackContext* tracks)
    : j_(&j), file_(&file), path_(std::move(path)), tracks_(tracks) {
  if (!j.is_object()) Value(j, file, path_).expected("an object");
}

bool Object::has(const char* key) const { return j_->contains(key); }

std::string Object::path(const char* key) const { return key_path(path_, key); }

void Object::fail(const std::string& message) const { throw InputError::at_path(*file_, path_, message); }

Value Object::operator[](const char* key) {
  std::optional<Value> v = get(key);
  if (!v) throw InputError::at_path(*file_, path(key), "missing required field");
  return *v;
}

std::optional<Value> Object::get(const char* key) {
  read_.emplace_back(key);
  auto it = j_->find(key);
  if (it == j_->end()) return std::nullopt;
  return Value(*it, *file_, path(key), tracks_);
}

double Object::number(const char* key, double fallback) {
  std::optional<Value> v = get(key);
  return v ? v->number() : fallback;
}

std::string Object::string(const char* key, const std::string& fallback) {
  std::optional<Value> v = get(key);
  return v ? v->string() : fallback;
}

bool Object::boolean(const char* key, bool fallback) {
  std::optional<Value> v = get(key);
  return v ? v->boolean() : fallback;
}

Vec3 Object::vec3(const char* key, const Vec3& fallback) {
  std::optional<Value> v = get(key);
  return v ? v->vec3() : fallback;
}

void Object::finish() const {
  for (auto it = j_->begin(); it != j_->end(); ++it) {
    if (std::find(read_.begin(), read_.end(), it.key()) == read_.end())
      throw InputError::at_path(*file_, key_path(path_, it.key().c_str()), "unknown field");
  }
}

}  // namespace warpkit::json
