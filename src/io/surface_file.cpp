// Surface files (io/surface_file.h, docs/representations.md "Surface files").
#include "warpkit/io/surface_file.h"

#include "core/number_text.h"
#include "io/curve_json.h"
#include "io/json_reader.h"
#include "warpkit/io/atomic_file.h"

namespace warpkit {

namespace {

std::vector<Surface> surfaces_from_json(const nlohmann::json& root, const std::string& file) {
  const json::Value top_value(root, file, "");
  json::Object top = top_value.object();
  // A bare SURFACE: an object with "type" and no "surfaces".
  if (!top.has("surfaces") && top.has("type")) return {rig_detail::parse_surface(top_value)};
  const json::Value list = top["surfaces"];
  const std::vector<json::Value> entries = list.array();
  if (entries.empty()) list.fail("needs at least one surface");
  std::vector<Surface> surfaces;
  for (const json::Value& entry : entries) surfaces.push_back(rig_detail::parse_surface(entry));
  top.finish();
  return surfaces;
}

void append_numbers(std::string& out, const std::vector<double>& values) {
  out += '[';
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += ", ";
    append_number(out, values[i]);
  }
  out += ']';
}

void append_surface(std::string& out, const Surface& s) {
  const bool bezier = s.type() == SurfaceType::bezier_surface;
  out += "    {\"type\": \"";
  out += bezier ? "bezier_surface" : "bspline_surface";
  out += "\", \"size\": [" + std::to_string(s.count_u()) + ", " + std::to_string(s.count_v()) + "]";
  if (!bezier) {
    out += ", \"degree\": [" + std::to_string(s.degree_u()) + ", " + std::to_string(s.degree_v()) +
           "],\n";
    out += "     \"knots_u\": ";
    append_numbers(out, s.knots_u());
    out += ",\n     \"knots_v\": ";
    append_numbers(out, s.knots_v());
  }
  out += ",\n     \"points\": [";
  for (std::size_t i = 0; i < s.points().size(); ++i) {
    out += i ? ",\n       [" : "\n       [";
    for (int c = 0; c < 3; ++c) {
      if (c) out += ", ";
      append_number(out, s.points()[i][c]);
    }
    out += ']';
  }
  out += ']';
  if (!s.weights().empty()) {
    out += ",\n     \"weights\": ";
    append_numbers(out, s.weights());
  }
  out += '}';
}

}  // namespace

std::vector<Surface> parse_surfaces(std::string_view text, const std::string& source_name) {
  return surfaces_from_json(json::parse(text, source_name), source_name);
}

std::vector<Surface> read_surfaces(const std::string& path) {
  return surfaces_from_json(json::parse_file(path), path);
}

std::string serialize_surfaces(const std::vector<Surface>& surfaces) {
  std::string out = "{\"surfaces\": [\n";
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    if (i) out += ",\n";
    append_surface(out, surfaces[i]);
  }
  out += "\n]}\n";
  return out;
}

void write_surfaces(const std::vector<Surface>& surfaces, const std::string& path) {
  write_file_atomically(path, serialize_surfaces(surfaces));
}

}  // namespace warpkit
