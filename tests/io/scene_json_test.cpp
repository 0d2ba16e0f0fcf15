#include "warpkit/io/scene_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "implicit/test_warps.h"
#include "warpkit/implicit/polygonize.h"

namespace warpkit {
namespace {

using namespace implicit;

// The parsed tree and the tree built in code compute the same arithmetic: equal to rounding.
constexpr double same_tree_tolerance = 1e-14;

// Every node type with every field, as docs/implicit.md shows it.
const char* const every_node_scene = R"({
  "field": {
    "type": "union", "blend": 0.1, "children": [
      {"type": "sphere", "center": [0, 0, 0], "radius": 1},
      {"type": "ellipsoid", "center": [2, 0, 0], "radii": [1, 0.5, 0.25]},
      {"type": "box", "center": [0, 2, 0], "size": [1, 1, 2], "rounding": 0.1},
      {"type": "torus", "center": [0, 0, 2], "axis": [0, 1, 0], "major": 1, "minor": 0.2},
      {"type": "cylinder", "center": [-2, 0, 0], "axis": [1, 0, 0], "radius": 0.5, "height": 2},
      {"type": "capsule", "a": [0, -2, 0], "b": [1, -2, 0], "radius": 0.3},
      {"type": "blob", "centers": [[0, 0, -2], [0.5, 0, -2]], "radii": [1, 1], "iso": 0.4},
      {"type": "intersection", "children": [
        {"type": "sphere", "center": [3, 3, 3], "radius": 1},
        {"type": "plane", "normal": [0, 0, 1], "offset": 3}]},
      {"type": "difference", "blend": 0.05, "children": [
        {"type": "sphere", "center": [-3, -3, 0], "radius": 1},
        {"type": "sphere", "center": [-3, -3, 1], "radius": 0.5}]},
      {"type": "transform", "translate": [1, 1, 1], "rotate": {"axis": [0, 0, 1], "angle": 0.5},
       "scale": 2, "child": {"type": "torus", "center": [0, 0, 0], "major": 0.5, "minor": 0.1}}
    ]
  }
})";

FieldPtr every_node_in_code() {
  auto sphere = [](Vec3 c, double r) { return std::make_shared<Sphere>(c, r); };
  std::vector<FieldPtr> children = {
      sphere(Vec3(0, 0, 0), 1),
      std::make_shared<Ellipsoid>(Vec3(2, 0, 0), Vec3(1, 0.5, 0.25)),
      std::make_shared<Box>(Vec3(0, 2, 0), Vec3(1, 1, 2), 0.1),
      std::make_shared<Torus>(Vec3(0, 0, 2), Vec3(0, 1, 0), 1, 0.2),
      std::make_shared<Cylinder>(Vec3(-2, 0, 0), Vec3(1, 0, 0), 0.5, 2),
      std::make_shared<Capsule>(Vec3(0, -2, 0), Vec3(1, -2, 0), 0.3),
      std::make_shared<Blob>(std::vector<Vec3>{Vec3(0, 0, -2), Vec3(0.5, 0, -2)}, std::vector<double>{1, 1}, 0.4),
      std::make_shared<Csg>(CsgOperation::intersection,
                            std::vector<FieldPtr>{sphere(Vec3(3, 3, 3), 1), std::make_shared<Plane>(Vec3(0, 0, 1), 3)}),
      std::make_shared<Csg>(CsgOperation::difference,
                            std::vector<FieldPtr>{sphere(Vec3(-3, -3, 0), 1), sphere(Vec3(-3, -3, 1), 0.5)}, 0.05),
      std::make_shared<Transform>(std::make_shared<Torus>(Vec3::Zero(), Vec3::UnitZ(), 0.5, 0.1), Vec3(1, 1, 1),
                                  Vec3::UnitZ(), 0.5, 2.0)};
  return std::make_shared<Csg>(CsgOperation::union_, children, 0.1);
}

TEST(SceneJsonTest, every_node_parses_to_the_same_field_as_built_in_code) {
  const Scene scene = parse_scene(every_node_scene, "scene.json");
  ASSERT_NE(scene.field, nullptr);
  EXPECT_EQ(scene.field->type(), "union");
  const FieldPtr expected = every_node_in_code();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-4, 4);
  for (int i = 0; i < 500; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    EXPECT_NEAR(scene.field->value(p), expected->value(p), same_tree_tolerance) << "point " << i;
  }
}

TEST(SceneJsonTest, optional_fields_take_their_defaults) {
  const Scene s = parse_scene(R"({"field": {"type": "transform", "child":
      {"type": "torus", "center": [0, 0, 0], "major": 1, "minor": 0.25}}})", "s.json");
  const Torus t(Vec3::Zero(), Vec3::UnitZ(), 1, 0.25);
  for (const Vec3& p : {Vec3(1, 0, 0.1), Vec3(0.3, 0.2, 0.5), Vec3(2, 2, 2)})
    EXPECT_EQ(s.field->value(p), t.value(p));
  const Scene blob = parse_scene(R"({"field": {"type": "blob", "centers": [[0, 0, 0]], "radii": [2]}})", "b.json");
  EXPECT_NEAR(blob.field->value(Vec3(0, 0, 1)), 0.0, 1e-15) << "iso 0.5: the surface at half the radius";
}

struct BadScene {
  const char* text;
  const char* message;
};

// The catalogue of malformed scenes and the exact message each must produce.
const BadScene bad_scenes[] = {
    {R"([1, 2])", "bad.json: expected an object, got an array"},
    {R"({})", "bad.json: field: missing required field"},
    {R"({"field": {"type": "sphere", "center": [0, 0, 0], "radius": 1}, "extra": 1})", "bad.json: extra: unknown field"},
    {R"({"field": {"center": [0, 0, 0]}})", "bad.json: field.type: missing required field"},
    {R"({"field": {"type": "cube"}})",
     "bad.json: field.type: unknown field type \"cube\" (expected sphere, ellipsoid, box, torus, cylinder, capsule, "
     "plane, blob, union, intersection, difference or transform)"},
    {R"({"field": {"type": 3}})", "bad.json: field.type: expected a string, got 3"},
    {R"({"field": {"type": "sphere", "center": [0, 0], "radius": 1}})", "bad.json: field.center: expected [x, y, z], got an array"},
    {R"({"field": {"type": "sphere", "center": [0, 0, 0], "radius": -1}})", "bad.json: field.radius: must be > 0, got -1"},
    {R"({"field": {"type": "sphere", "center": [0, 0, 0], "radius": 1, "color": 2}})", "bad.json: field.color: unknown field"},
    {R"({"field": {"type": "ellipsoid", "center": [0, 0, 0], "radii": [1, 0, 1]}})", "bad.json: field.radii[1]: must be > 0, got 0"},
    {R"({"field": {"type": "box", "center": [0, 0, 0], "size": [1, 2, 3], "rounding": 0.6}})",
     "bad.json: field.rounding: must be at most half the smallest size (0.5), got 0.6"},
    {R"({"field": {"type": "box", "center": [0, 0, 0], "size": [1, 2, 3], "rounding": -0.1}})",
     "bad.json: field.rounding: must be >= 0, got -0.1"},
    {R"({"field": {"type": "torus", "center": [0, 0, 0], "axis": [0, 0, 0], "major": 1, "minor": 0.2}})",
     "bad.json: field.axis: must not be the zero vector"},
    {R"({"field": {"type": "torus", "center": [0, 0, 0], "major": 1}})", "bad.json: field.minor: missing required field"},
    {R"({"field": {"type": "cylinder", "center": [0, 0, 0], "radius": 1, "height": "tall"}})",
     "bad.json: field.height: expected a number, got \"tall\""},
    {R"({"field": {"type": "capsule", "a": [0, 0, 0], "radius": 1}})", "bad.json: field.b: missing required field"},
    {R"({"field": {"type": "plane", "normal": [0, 0, 0], "offset": 1}})", "bad.json: field.normal: must not be the zero vector"},
    {R"({"field": {"type": "plane", "normal": [0, 0, 1]}})", "bad.json: field.offset: missing required field"},
    {R"({"field": {"type": "blob", "centers": [], "radii": []}})", "bad.json: field.centers: expected at least 1 entries, got 0"},
    {R"({"field": {"type": "blob", "centers": [[0, 0, 0], [1, 0, 0]], "radii": [1]}})",
     "bad.json: field.radii: expected 2 radii (one per centre), got 1"},
    {R"({"field": {"type": "blob", "centers": [[0, 0, 0]], "radii": [1], "iso": 0}})", "bad.json: field.iso: must be > 0, got 0"},
    {R"({"field": {"type": "union", "children": []}})", "bad.json: field.children: expected at least 1 entries, got 0"},
    {R"({"field": {"type": "union", "children": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}], "blend": -1}})",
     "bad.json: field.blend: must be >= 0, got -1"},
    {R"({"field": {"type": "difference", "children": [{"type": "sphere", "center": [0, 0, 0], "radius": 1},
        {"type": "sphere", "center": [0, 0, 0]}]}})",
     "bad.json: field.children[1].radius: missing required field"},
    {R"({"field": {"type": "transform", "rotate": {"axis": [0, 0, 1]}, "child": {"type": "sphere", "center": [0, 0, 0], "radius": 1}}})",
     "bad.json: field.rotate.angle: missing required field"},
    {R"({"field": {"type": "transform", "rotate": {"axis": [0, 0, 1], "angle": 1, "degrees": true},
        "child": {"type": "sphere", "center": [0, 0, 0], "radius": 1}}})",
     "bad.json: field.rotate.degrees: unknown field"},
    {R"({"field": {"type": "transform", "scale": 0, "child": {"type": "sphere", "center": [0, 0, 0], "radius": 1}}})",
     "bad.json: field.scale: must be > 0, got 0"},
    {"{\"field\": {\"type\": \"sphere\",\n}}", "bad.json:2: invalid JSON: syntax error while parsing object key - unexpected '}'; expected string literal"},
    {R"({"field": {"type": "transform"}})", "bad.json: field.child: missing required field"},
};

TEST(SceneJsonTest, malformed_scenes_give_exact_messages) {
  for (std::size_t i = 0; i < std::size(bad_scenes); ++i) {
    try {
      parse_scene(bad_scenes[i].text, "bad.json");
      ADD_FAILURE() << "case " << i << " parsed: " << bad_scenes[i].text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), bad_scenes[i].message) << "case " << i;
    }
  }
}

TEST(SceneJsonTest, deep_nesting_is_refused) {
  std::string text = R"({"field": )";
  const int depth = 100;
  for (int i = 0; i < depth; ++i) text += R"({"type": "transform", "child": )";
  text += R"({"type": "sphere", "center": [0, 0, 0], "radius": 1})";
  for (int i = 0; i < depth; ++i) text += "}";
  text += "}";
  try {
    parse_scene(text, "deep.json");
    FAIL() << "parsed";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "deep.json: JSON nested deeper than 64 levels");
  }
}

TEST(SceneJsonTest, missing_file_names_the_file) {
  try {
    read_scene("/nonexistent/scene.json");
    FAIL() << "read";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/scene.json: cannot open file for reading");
  }
}

TEST(SceneJsonTest, docs_example_parses_and_polygonizes_closed) {
  // The example in docs/implicit.md, read from the doc itself so it cannot drift.
  const std::string here = __FILE__;  // absolute in the CMake build: <root>/tests/io/scene_json_test.cpp
  std::ifstream in(here.substr(0, here.rfind("tests/io/")) + "docs/implicit.md");
  ASSERT_TRUE(in) << "docs/implicit.md not found";
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string doc = buffer.str();
  const std::string marker = "<!-- scene-example -->\n```json\n";
  const std::size_t begin = doc.find(marker);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = doc.find("\n```", begin + marker.size());
  const Scene scene = parse_scene(doc.substr(begin + marker.size(), end - begin - marker.size()), "implicit.md");
  PolygonizeOptions o;
  o.resolution = 32;
  const PolygonizeResult r = polygonize(scene.field, test::make_warp(test::TwistZ{0.8}), o);
  EXPECT_GT(r.mesh.triangles.size(), 0u);
  EXPECT_EQ(r.stats.boundary_edges, 0u);
  EXPECT_LE(r.stats.max_deviation, 1e-6 * r.stats.cell);
}

}  // namespace
}  // namespace warpkit
