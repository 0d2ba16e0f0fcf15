// Issue 10 §1 in rig files: the wire fields twist_keys, frame, up, deformed_up, radius_keys and
// scale_keys parsed, written canonically, and the catalogue of malformed fields with the exact
// message each must produce.
#include <gtest/gtest.h>

#include "error_of.h"
#include "support/rig_checks.h"
#include "warpkit/io/rig.h"
#include "warpkit/warps/wires.h"

namespace warpkit {
namespace {

using test::error_of;

const std::string kWire =
    R"("reference": {"type": "polyline", "points": [[0,0,0],[2,0,0]]},
       "deformed": {"type": "polyline", "points": [[0,0,0],[2,0.5,0]]}, "radius": 0.5)";

Rig rig_of(const std::string& fields) {
  return parse_rig(R"({"deformers": [{"type": "wires", "wires": [{)" + kWire + fields + "}]}]}",
                   "rig.json");
}

std::string error(const std::string& fields) {
  return error_of([&] { rig_of(fields); });
}

TEST(RigWireKeysTest, parses_every_field_and_round_trips) {
  const Rig rig = rig_of(R"(, "twist_keys": [[0,0],[1,6.283185307179586]], "frame": "rmf",
      "up": [0,0,1], "deformed_up": [0,1,1],
      "radius_keys": {"keys": [[0,1],[1,2]], "interp": "smooth"},
      "scale_keys": {"keys": [[0.5,2]], "interp": "step"})");
  const WireOptions& o = dynamic_cast<const WireDeformer&>(rig.warp(0)).wire(0).options;
  EXPECT_EQ(o.frame, WireFrame::rmf);
  EXPECT_EQ(o.twist_keys->keys()[1].value, 6.283185307179586);
  EXPECT_EQ(o.up, Vec3(0, 0, 1));
  EXPECT_EQ(o.deformed_up, Vec3(0, 1, 1));
  EXPECT_EQ(o.radius_keys->interp(), KeyInterp::smooth);
  EXPECT_EQ(o.scale_keys->interp(), KeyInterp::step);
  const std::string text = test::expect_round_trip(rig, "keyed wire");
  // Canonical order after holder: twist_keys, frame, up, deformed_up, radius_keys, scale_keys.
  const std::size_t at[] = {text.find("\"twist_keys\""), text.find("\"frame\""),
                            text.find("\"up\""),         text.find("\"deformed_up\""),
                            text.find("\"radius_keys\""), text.find("\"scale_keys\"")};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NE(at[i], std::string::npos) << i << "\n" << text;
    if (i) EXPECT_LT(at[i - 1], at[i]) << i << "\n" << text;
  }
  // frame tangent (the default) is omitted.
  const std::string plain =
      test::expect_round_trip(rig_of(R"(, "frame": "tangent", "twist_keys": [[0.5, 1]])"), "tangent");
  EXPECT_EQ(plain.find("\"frame\""), std::string::npos) << plain;
}

TEST(RigWireKeysTest, error_catalogue) {
  const std::string w = "rig.json: deformers[0].wires[0].";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"(, "frame": "frenet")",
       w + "frame: unknown frame \"frenet\" (expected tangent or rmf)"},
      {R"(, "twist_keys": [[0.5, 1], [0.2, 2]])",
       w + "twist_keys[1][0]: t must increase from key to key, got 0.2 after 0.5"},
      {R"(, "twist_keys": [])", w + "twist_keys: needs at least one key"},
      {R"(, "radius_keys": [[0, 1], [1, 0]])", w + "radius_keys[1][1]: must be > 0, got 0"},
      {R"(, "radius_keys": {"keys": [[0, -1]], "interp": "smooth"})",
       w + "radius_keys.keys[0][1]: must be > 0, got -1"},
      {R"(, "scale": 2, "scale_keys": [[0, 1]])",
       w + "scale_keys: cannot be given with scale (scale_keys replaces it)"},
      {R"(, "up": [0, 1, 0])", w + "up: is only used with \"frame\": \"rmf\""},
      {R"(, "deformed_up": [0, 1, 0])", w + "deformed_up: is only used with \"frame\": \"rmf\""},
      {R"(, "frame": "rmf", "up": [1, 0.01, 0])",
       w + "up: nearly parallel to the curve's start tangent (|up·T0| = 0.9999500037496877 > "
           "0.999)"},
      {R"(, "frame": "rmf", "deformed_up": [0, 0, 0])", w + "deformed_up: must not be zero"},
      {R"(, "frame": "rmf", "up": [1, 2])", w + "up: expected [x, y, z], got an array"},
  };
  for (const auto& [fields, message] : cases) EXPECT_EQ(error(fields), message) << fields;
}

}  // namespace
}  // namespace warpkit
