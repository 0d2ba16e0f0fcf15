#include "warpkit/io/scene_json.h"

#include <cmath>

#include "core/number_text.h"
#include "io/json_reader.h"

namespace warpkit {

namespace {

using namespace implicit;

// [x, y, z] with every entry > 0.
Vec3 positive_vec3(const json::Value& v) {
  const Vec3 x = v.vec3();
  const std::vector<json::Value> entries = v.array();
  for (std::size_t i = 0; i < 3; ++i) entries[i].positive_number();
  return x;
}

// A direction: [x, y, z], not the zero vector.
Vec3 direction(const json::Value& v) {
  const Vec3 x = v.vec3();
  if (x.squaredNorm() == 0) v.fail("must not be the zero vector");
  return x;
}

double non_negative(const json::Value& v) {
  const double x = v.number();
  if (x < 0) v.fail("must be >= 0, got " + json::describe(v.raw()));
  return x;
}

FieldPtr parse_node(const json::Value& value);

FieldPtr parse_primitive(const std::string& type, json::Object& o) {
  if (type == "sphere") {
    const Vec3 center = o["center"].vec3();
    const double radius = o["radius"].positive_number();
    o.finish();
    return std::make_shared<Sphere>(center, radius);
  }
  if (type == "ellipsoid") {
    const Vec3 center = o["center"].vec3();
    const Vec3 radii = positive_vec3(o["radii"]);
    o.finish();
    return std::make_shared<Ellipsoid>(center, radii);
  }
  if (type == "box") {
    const Vec3 center = o["center"].vec3();
    const Vec3 size = positive_vec3(o["size"]);
    double rounding = 0;
    if (std::optional<json::Value> r = o.get("rounding")) {
      rounding = non_negative(*r);
      const double most = 0.5 * size.minCoeff();
      if (rounding > most)
        r->fail("must be at most half the smallest size (" + number_text(most) + "), got " +
                json::describe(r->raw()));
    }
    o.finish();
    return std::make_shared<Box>(center, size, rounding);
  }
  if (type == "torus") {
    const Vec3 center = o["center"].vec3();
    std::optional<json::Value> a = o.get("axis");
    const Vec3 axis = a ? direction(*a) : Vec3::UnitZ();
    const double major = o["major"].positive_number();
    const double minor = o["minor"].positive_number();
    o.finish();
    return std::make_shared<Torus>(center, axis, major, minor);
  }
  if (type == "cylinder") {
    const Vec3 center = o["center"].vec3();
    std::optional<json::Value> a = o.get("axis");
    const Vec3 axis = a ? direction(*a) : Vec3::UnitZ();
    const double radius = o["radius"].positive_number();
    const double height = o["height"].positive_number();
    o.finish();
    return std::make_shared<Cylinder>(center, axis, radius, height);
  }
  if (type == "capsule") {
    const Vec3 a = o["a"].vec3();
    const Vec3 b = o["b"].vec3();
    const double radius = o["radius"].positive_number();
    o.finish();
    return std::make_shared<Capsule>(a, b, radius);
  }
  if (type == "plane") {
    const Vec3 normal = direction(o["normal"]);
    const double offset = o["offset"].number();
    o.finish();
    return std::make_shared<Plane>(normal, offset);
  }
  if (type == "blob") {
    const json::Value centers_value = o["centers"];
    std::vector<Vec3> centers;
    for (const json::Value& c : centers_value.array(1)) centers.push_back(c.vec3());
    const json::Value radii_value = o["radii"];
    std::vector<double> radii;
    for (const json::Value& r : radii_value.array()) radii.push_back(r.positive_number());
    if (radii.size() != centers.size())
      radii_value.fail("expected " + std::to_string(centers.size()) +
                       " radii (one per centre), got " + std::to_string(radii.size()));
    double iso = 0.5;
    if (std::optional<json::Value> v = o.get("iso")) iso = v->positive_number();
    o.finish();
    return std::make_shared<Blob>(std::move(centers), std::move(radii), iso);
  }
  return nullptr;
}

FieldPtr parse_csg(CsgOperation operation, json::Object& o) {
  std::vector<FieldPtr> children;
  for (const json::Value& c : o["children"].array(1)) children.push_back(parse_node(c));
  double blend = 0;
  if (std::optional<json::Value> b = o.get("blend")) blend = non_negative(*b);
  o.finish();
  return std::make_shared<Csg>(operation, std::move(children), blend);
}

FieldPtr parse_transform(json::Object& o) {
  const Vec3 translate = o.vec3("translate", Vec3::Zero());
  Vec3 axis = Vec3::UnitZ();
  double angle = 0;
  if (std::optional<json::Value> r = o.get("rotate")) {
    json::Object rotate = r->object();
    axis = direction(rotate["axis"]);
    angle = rotate["angle"].number();
    rotate.finish();
  }
  double scale = 1;
  if (std::optional<json::Value> s = o.get("scale")) scale = s->positive_number();
  FieldPtr child = parse_node(o["child"]);
  o.finish();
  return std::make_shared<Transform>(std::move(child), translate, axis, angle, scale);
}

FieldPtr parse_node(const json::Value& value) {
  json::Object o = value.object();
  const json::Value type_value = o["type"];
  const std::string type = type_value.string();
  if (FieldPtr primitive = parse_primitive(type, o)) return primitive;
  if (type == "union") return parse_csg(CsgOperation::union_, o);
  if (type == "intersection") return parse_csg(CsgOperation::intersection, o);
  if (type == "difference") return parse_csg(CsgOperation::difference, o);
  if (type == "transform") return parse_transform(o);
  type_value.fail(
      "unknown field type " + json::describe(type_value.raw()) +
      " (expected sphere, ellipsoid, box, torus, cylinder, capsule, plane, blob, union, "
      "intersection, difference or transform)");
}

Scene scene_from_json(const nlohmann::json& j, const std::string& file) {
  json::Object root(j, file, "");
  Scene scene;
  scene.field = parse_node(root["field"]);
  root.finish();
  return scene;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& source_name) {
  return scene_from_json(json::parse(text, source_name), source_name);
}

Scene read_scene(const std::string& path) { return scene_from_json(json::parse_file(path), path); }

}  // namespace warpkit
