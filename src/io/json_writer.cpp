#include "io/json_writer.h"

#include <cmath>

#include "core/number_text.h"
#include "warpkit/core/errors.h"

namespace warpkit::json {

Ordered vec3(const Vec3& v) { return Ordered::array({v.x(), v.y(), v.z()}); }

Ordered points(const std::vector<Vec3>& points) {
  Ordered a = Ordered::array();
  for (const Vec3& p : points) a.push_back(vec3(p));
  return a;
}

Ordered numbers(const std::vector<double>& values) {
  Ordered a = Ordered::array();
  for (double v : values) a.push_back(v);
  return a;
}

namespace {

bool scalar(const Ordered& v) { return !v.is_array() && !v.is_object(); }

void write_scalar(const Ordered& v, std::string& out) {
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw Error("JSON cannot hold the non-finite number " + number_text(d));
    out += number_text(d);
  } else {
    out += v.dump();  // integers, strings (escaped), booleans, null
  }
}

void write(const Ordered& v, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  if (v.is_array()) {
    if (v.empty()) {
      out += "[]";
      return;
    }
    bool flat = true;
    for (const Ordered& e : v) flat = flat && scalar(e);
    out += '[';
    bool first = true;
    for (const Ordered& e : v) {
      if (flat) {
        out += first ? "" : ", ";
        write_scalar(e, out);
      } else {
        out += first ? "\n" : ",\n";
        out += pad;
        write(e, indent + 2, out);
      }
      first = false;
    }
    if (!flat) out += "\n" + std::string(static_cast<std::size_t>(indent), ' ');
    out += ']';
  } else if (v.is_object()) {
    if (v.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      out += first ? "" : ",\n";
      out += pad + Ordered(it.key()).dump() + ": ";
      write(it.value(), indent + 2, out);
      first = false;
    }
    out += "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "}";
  } else {
    write_scalar(v, out);
  }
}

}  // namespace

std::string canonical_text(const Ordered& value) {
  std::string out;
  write(value, 0, out);
  out += '\n';
  return out;
}

}  // namespace warpkit::json
