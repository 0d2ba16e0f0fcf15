#pragma once
/// \file json_reader.h (internal)
/// Strict reading of warpkit's JSON files (rigs, surfaces, scenes): every value knows its JSON
/// path, so errors read `rig.json: deformers[1].rate: expected a number, got "fast"`; objects
/// reject unknown fields on finish(); numbers must be finite.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "warpkit/core/errors.h"
#include "warpkit/core/types.h"

namespace warpkit::json {

/// Deepest nesting accepted; deeper input is an error, not a stack overflow.
constexpr int max_depth = 64;

/// Parses JSON text; a syntax error throws InputError at the line where it happened.
nlohmann::json parse(std::string_view text, const std::string& file);

/// Reads a whole file and parses it. \throw InputError when it cannot be read or parsed.
nlohmann::json parse_file(const std::string& path);

class Object;

/// Reading tracks, values keyed over time (docs/animation.md): given to the reader of an
/// animated rig, number() and vec3() read a track `{"keys": [[time, value], ...], "interp": ...}`
/// where they find one and return its value at `time`. Without one, a track is an error.
struct TrackContext {
  double time = 0;  ///< seconds
  /// When not null, the JSON path of every track read is appended (in reading order).
  std::vector<std::string>* paths = nullptr;
  /// When not null, the time of every key of every track read is appended.
  std::vector<double>* key_times = nullptr;
};

/// A JSON value with its file and path.
class Value {
 public:
  Value(const nlohmann::json& j, const std::string& file, std::string path,
        const TrackContext* tracks = nullptr)
      : j_(&j), file_(&file), path_(std::move(path)), tracks_(tracks) {}

  const nlohmann::json& raw() const { return *j_; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }

  double number() const;                 ///< finite number (or a track's value at the time)
  /// A finite number that fixes the structure of what is read (a knot, a key position): a
  /// track here is an error "cannot be animated (`what`)".
  double fixed_number(const char* what) const;
  std::vector<double> fixed_numbers(const char* what) const;  ///< array of fixed_number
  double positive_number() const;        ///< > 0
  long long integer() const;             ///< whole number
  std::string string() const;
  bool boolean() const;
  Vec3 vec3() const;                     ///< [x, y, z] of finite numbers (or a track of points)
  std::vector<Value> array() const;      ///< any array
  std::vector<Value> array(std::size_t min_size) const;
  std::vector<double> numbers() const;   ///< array of finite numbers
  std::vector<Vec3> points() const;      ///< array of [x, y, z]
  Object object() const;
  bool is_array() const { return j_->is_array(); }
  bool is_object() const { return j_->is_object(); }
  bool is_number() const { return j_->is_number(); }
  bool is_string() const { return j_->is_string(); }

  /// Throws InputError at this value's path.
  [[noreturn]] void fail(const std::string& message) const;
  /// "expected X, got Y" for this value.
  [[noreturn]] void expected(const std::string& what) const;

  const TrackContext* tracks() const { return tracks_; }
  /// An object with a "keys" field where a number or a point is read: a track.
  bool is_track() const { return j_->is_object() && j_->contains("keys"); }

 private:
  /// The value at tracks_->time of the track here, `width` numbers per key (1 or 3).
  std::vector<double> track_value(std::size_t width) const;

  const nlohmann::json* j_;
  const std::string* file_;
  std::string path_;
  const TrackContext* tracks_ = nullptr;
};

/// A JSON object being read field by field; finish() rejects fields nobody read.
class Object {
 public:
  Object(const nlohmann::json& j, const std::string& file, std::string path,
         const TrackContext* tracks = nullptr);

  bool has(const char* key) const;
  Value operator[](const char* key);                ///< required field
  std::optional<Value> get(const char* key);        ///< optional field
  double number(const char* key, double fallback);  ///< optional number with default
  std::string string(const char* key, const std::string& fallback);
  bool boolean(const char* key, bool fallback);
  Vec3 vec3(const char* key, const Vec3& fallback);

  /// Path of a field: `deformers[0].rate`.
  std::string path(const char* key) const;
  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }
  [[noreturn]] void fail(const std::string& message) const;

  /// \throw InputError naming the first field that was never read.
  void finish() const;

 private:
  const nlohmann::json* j_;
  const std::string* file_;
  std::string path_;
  const TrackContext* tracks_ = nullptr;
  std::vector<std::string> read_;
};

/// Short description of a JSON value for "got …": `"fast"`, `an array`, `null`, `true`, `3`.
std::string describe(const nlohmann::json& j);

/// Index `i` appended to a path: `deformers[1]`.
std::string index_path(const std::string& path, std::size_t i);

}  // namespace warpkit::json
