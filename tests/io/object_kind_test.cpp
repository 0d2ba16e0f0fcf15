#include "warpkit/io/object_kind.h"

#include <gtest/gtest.h>

#include <string>

namespace warpkit {
namespace {

TEST(ObjectKindTest, json_paths_by_extension_in_any_case) {
  EXPECT_TRUE(is_json_path("surf.json"));
  EXPECT_TRUE(is_json_path("dir.x/SCENE.JSON"));
  EXPECT_TRUE(is_json_path(".json"));
  EXPECT_FALSE(is_json_path("json"));
  EXPECT_FALSE(is_json_path("mesh.obj"));
  EXPECT_FALSE(is_json_path("mesh.json.obj"));
  EXPECT_FALSE(is_json_path("x.jsonl"));
}

TEST(ObjectKindTest, scenes_are_told_apart_by_their_top_level_field_key) {
  EXPECT_EQ(json_object_kind(R"({"field": {"type": "sphere", "radius": 1}})"), ObjectKind::scene);
  EXPECT_EQ(json_object_kind(R"({"comment": [1, {"field": 2}], "field": {}})"), ObjectKind::scene);
  // "field" below the top level is not a scene's key.
  EXPECT_EQ(json_object_kind(R"({"surfaces": [{"field": 1}]})"), ObjectKind::surfaces);
  EXPECT_EQ(json_object_kind(R"({"type": "bezier_surface", "size": [2, 2]})"),
            ObjectKind::surfaces);
  // Malformed or hostile text is left to the surface reader, which reports it with its line.
  EXPECT_EQ(json_object_kind("{\"surfaces\": ["), ObjectKind::surfaces);
  EXPECT_EQ(json_object_kind(""), ObjectKind::surfaces);
  EXPECT_EQ(json_object_kind(std::string(100, '[') + std::string(100, ']')), ObjectKind::surfaces);
  // A malformed document after the key is still a scene: the key decides, the reader reports.
  EXPECT_EQ(json_object_kind(R"({"field": {)"), ObjectKind::scene);
}

}  // namespace
}  // namespace warpkit
