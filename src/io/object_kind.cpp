#include "warpkit/io/object_kind.h"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

namespace warpkit {

namespace {

/// A SAX pass that stops at the first top-level key named "field".
class TopLevelFieldKey final : public nlohmann::json_sax<nlohmann::json> {
 public:
  bool found = false;
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return ++depth_ <= json_depth_limit; }
  bool key(string_t& name) override {
    if (depth_ == 1 && name == "field") found = true;
    return !found;  // stop as soon as it is known
  }
  bool end_object() override { return --depth_, true; }
  bool start_array(std::size_t) override { return ++depth_ <= json_depth_limit; }
  bool end_array() override { return --depth_, true; }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }

 private:
  /// Deeper documents are left to the readers, which refuse them with a message.
  static constexpr int json_depth_limit = 64;
  int depth_ = 0;
};

}  // namespace

bool is_json_path(const std::string& path) {
  if (path.size() < 5) return false;
  std::string ext = path.substr(path.size() - 5);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".json";
}

ObjectKind json_object_kind(std::string_view text) {
  TopLevelFieldKey sax;
  nlohmann::json::sax_parse(text, &sax);
  return sax.found ? ObjectKind::scene : ObjectKind::surfaces;
}

}  // namespace warpkit
