#include "warpkit/io/rig.h"

#include <gtest/gtest.h>

#include "warpkit/core/errors.h"
#include "warpkit/warps/barr.h"
#include "warpkit/warps/shear.h"

namespace warpkit {
namespace {

TEST(RigFileTest, parses_every_global_warp_with_defaults) {
  const Rig rig = parse_rig(R"({"deformers": [
      {"type": "twist", "axis": "z", "origin": [0,0,0], "rate": 0.8, "range": [-1, 1]},
      {"type": "taper", "axis": "x", "rate": 0.1},
      {"type": "bend", "axis": "y", "toward": "z", "rate": 0.5, "range": [-2, 2]},
      {"type": "shear", "axis": "z", "direction": "x", "rate": 0.25, "origin": [1, 2, 3]}]})",
                            "rig.json");
  ASSERT_EQ(rig.size(), 4u);
  const auto& twist = dynamic_cast<const MapWarp<Twist>&>(rig.warp(0)).map().options();
  EXPECT_EQ(twist.axis, Axis::z);
  EXPECT_EQ(twist.rate, 0.8);
  EXPECT_EQ(twist.range.lo, -1.0);
  EXPECT_EQ(twist.range.hi, 1.0);
  const auto& taper = dynamic_cast<const MapWarp<Taper>&>(rig.warp(1)).map().options();
  EXPECT_EQ(taper.origin, Vec3::Zero());
  EXPECT_TRUE(std::isinf(taper.range.lo) && taper.range.lo < 0);
  const auto& bend = dynamic_cast<const MapWarp<Bend>&>(rig.warp(2)).map().options();
  EXPECT_EQ(bend.toward, Axis::z);
  const auto& shear = dynamic_cast<const MapWarp<Shear>&>(rig.warp(3)).map().options();
  EXPECT_EQ(shear.direction, Axis::x);
  EXPECT_EQ(shear.origin, Vec3(1, 2, 3));
}

TEST(RigFileTest, empty_deformer_list_is_identity) {
  const Rig rig = parse_rig(R"({"deformers": []})", "rig.json");
  EXPECT_TRUE(rig.empty());
}

TEST(RigFileTest, stack_applies_in_order) {
  const Rig rig = parse_rig(R"({"deformers": [
      {"type": "shear", "axis": "z", "direction": "x", "rate": 1},
      {"type": "taper", "axis": "x", "rate": 1}]})",
                            "rig.json");
  // shear: (0, 1, 1) → (1, 1, 1); taper s = 1 + x = 2 → (1, 2, 2). The reverse order gives (1, 1,
  // 1).
  EXPECT_EQ(rig.apply_point(Vec3(0, 1, 1)), Vec3(1, 2, 2));
}

struct BadRig {
  const char* text;
  const char* error;
};

class RigFileErrorTest : public ::testing::TestWithParam<BadRig> {};

TEST_P(RigFileErrorTest, exact_message) {
  try {
    parse_rig(GetParam().text, "rig.json");
    FAIL() << "no error for " << GetParam().text;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), GetParam().error);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, RigFileErrorTest,
    ::testing::Values(
        BadRig{"", "rig.json: empty file, expected a JSON object"},
        BadRig{"{\"deformers\": [\n{\"type\": \"twist\",,}]}",
               "rig.json:2: invalid JSON: syntax error while parsing object key - unexpected ','; "
               "expected string literal"},
        BadRig{"[]", "rig.json: expected an object, got an array"},
        BadRig{"{}", "rig.json: deformers: missing required field"},
        BadRig{R"({"deformers": {}})", "rig.json: deformers: expected an array, got an object"},
        BadRig{R"({"deformers": [], "extra": 1})", "rig.json: extra: unknown field"},
        BadRig{R"({"deformers": [{"axis": "z"}]})",
               "rig.json: deformers[0].type: missing required field"},
        BadRig{R"({"deformers": [{"type": "spin", "axis": "z", "rate": 1}]})",
               "rig.json: deformers[0].type: unknown deformer type \"spin\" (expected twist, taper, bend, shear, lattice, wires, points, surface or path)"},
        BadRig{R"({"deformers": [{"type": "twist", "axis": "z", "rate": 1}, {"type": "twist", "axis": "z", "rate": "fast"}]})",
               "rig.json: deformers[1].rate: expected a number, got \"fast\""},
        BadRig{R"({"deformers": [{"type": "twist", "axis": "w", "rate": 1}]})",
               "rig.json: deformers[0].axis: expected \"x\", \"y\" or \"z\", got \"w\""},
        BadRig{R"({"deformers": [{"type": "twist", "axis": "z"}]})",
               "rig.json: deformers[0].rate: missing required field"},
        BadRig{R"({"deformers": [{"type": "twist", "axis": "z", "rate": 1, "raet": 2}]})",
               "rig.json: deformers[0].raet: unknown field"},
        BadRig{R"({"deformers": [{"type": "twist", "axis": "z", "rate": 1, "range": [1, -1]}]})",
               "rig.json: deformers[0].range: range needs lo <= hi"},
        BadRig{R"({"deformers": [{"type": "twist", "axis": "z", "rate": 1, "range": [1]}]})",
               "rig.json: deformers[0].range: expected [lo, hi], got an array"},
        BadRig{R"({"deformers": [{"type": "twist", "axis": "z", "rate": 1, "origin": [0, 0]}]})",
               "rig.json: deformers[0].origin: expected [x, y, z], got an array"},
        BadRig{R"({"deformers": [{"type": "taper", "axis": "z", "rate": 1e999}]})",
               "rig.json: invalid JSON: number overflow parsing '1e999'"},
        BadRig{R"({"deformers": [{"type": "bend", "axis": "z", "toward": "z", "rate": 1}]})",
               "rig.json: deformers[0].toward: toward must differ from axis \"z\""},
        BadRig{R"({"deformers": [{"type": "bend", "axis": "z", "rate": 1}]})",
               "rig.json: deformers[0].toward: missing required field"},
        BadRig{R"({"deformers": [{"type": "shear", "axis": "y", "direction": "y", "rate": 1}]})",
               "rig.json: deformers[0].direction: direction must differ from axis \"y\""},
        BadRig{
            R"({"deformers": [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]})",
            "rig.json: JSON nested deeper than 64 levels"}));

TEST(RigFileTest, unreadable_file_is_an_input_error) {
  try {
    read_rig("/nonexistent/rig.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/rig.json: cannot open file for reading");
  }
}

}  // namespace
}  // namespace warpkit
