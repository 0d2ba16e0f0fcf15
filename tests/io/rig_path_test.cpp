// The `path` deformer's rig fields (issue 10 §2): parsing, the canonical writer, and the
// catalogue of malformed fields with the exact message each must produce.
#include <gtest/gtest.h>

#include "error_of.h"
#include "support/rig_checks.h"
#include "warpkit/io/rig.h"
#include "warpkit/warps/path.h"

namespace warpkit {
namespace {

using test::error_of;

const std::string kCurve =
    R"("curve": {"type": "bspline", "degree": 3, "points": [[0,0,0],[1,0,0],[2,1,0],[3,1,1]]})";

Rig rig_of(const std::string& fields) {
  return parse_rig(R"({"deformers": [{"type": "path", )" + fields + "}]}", "rig.json");
}

std::string error(const std::string& fields) {
  return error_of([&] { rig_of(fields); });
}

TEST(RigPathTest, parses_every_field_and_round_trips) {
  const Rig rig = rig_of(kCurve + R"(, "axis": "x", "origin": [0,0,0], "mode": "keep_length",
      "offset": 0, "stretch": 1, "up": [0,1,0], "frame": "rmf",
      "twist_keys": [[0,0],[1,1.5707963267948966]],
      "scale_keys": {"keys": [[0,1],[1,0.5]], "interp": "smooth"}, "volume": "keep")");
  const Path& p = dynamic_cast<const MapWarp<Path>&>(rig.warp(0)).map();
  EXPECT_EQ(p.options().volume, PathVolume::keep);
  EXPECT_EQ(p.options().scale_keys->interp(), KeyInterp::smooth);
  EXPECT_EQ(p.options().twist_keys->keys().size(), 2u);
  const std::string text = test::expect_round_trip(rig, "path rig");
  // Defaults omitted; "up" given is kept, linear keys are written as the plain list.
  EXPECT_EQ(text.find("\"mode\""), std::string::npos) << text;
  EXPECT_EQ(text.find("\"stretch\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"interp\": \"smooth\""), std::string::npos) << text;
  test::expect_round_trip(
      rig_of(kCurve + R"(, "axis": "z", "mode": "fit", "range": [-1, 2], "frame": "up",
      "offset": 0.25, "stretch": 0.5, "twist_keys": {"keys": [[0.5, 1]], "interp": "step"})"),
      "fit rig");
  test::expect_round_trip(
      rig_of(R"("curve": {"type": "polyline", "points": [[0,0,0],[2,0,0],[2,2,1]], "closed": true},
      "axis": "y", "close_frame": false)"),
      "closed rig");
}

TEST(RigPathTest, error_catalogue) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"("curve": {"type": "polyline", "points": [[1,1,1],[1,1,1]]}, "axis": "x")",
       "rig.json: deformers[0].curve: has zero length (a path needs a curve of positive length)"},
      {kCurve, "rig.json: deformers[0].axis: missing required field"},
      {kCurve + R"(, "axis": "w")",
       "rig.json: deformers[0].axis: expected \"x\", \"y\" or \"z\", got \"w\""},
      {kCurve + R"(, "axis": "x", "stretch": 0)",
       "rig.json: deformers[0].stretch: must be > 0, got 0"},
      {kCurve + R"(, "axis": "x", "mode": "fit")",
       "rig.json: deformers[0].range: missing required field (mode \"fit\" needs [lo, hi])"},
      {kCurve + R"(, "axis": "x", "mode": "fit", "range": [1, 1])",
       "rig.json: deformers[0].range: needs lo < hi, got [1, 1]"},
      {kCurve + R"(, "axis": "x", "mode": "fit", "range": [1])",
       "rig.json: deformers[0].range: expected [lo, hi], got an array"},
      {kCurve + R"(, "axis": "x", "range": [0, 1])",
       "rig.json: deformers[0].range: is only used with mode \"fit\""},
      {kCurve + R"(, "axis": "x", "mode": "bend")",
       "rig.json: deformers[0].mode: unknown mode \"bend\" (expected keep_length or fit)"},
      {kCurve + R"(, "axis": "x", "frame": "bishop")",
       "rig.json: deformers[0].frame: unknown frame \"bishop\" (expected rmf, frenet or up)"},
      {kCurve + R"(, "axis": "x", "volume": "preserve")",
       "rig.json: deformers[0].volume: unknown volume \"preserve\" (expected none or keep)"},
      {kCurve + R"(, "axis": "x", "up": [1, 0.01, 0])",
       "rig.json: deformers[0].up: nearly parallel to the curve's start tangent (|up·T0| = "
       "0.9999500037496877 > 0.999)"},
      {kCurve + R"(, "axis": "x", "up": [0, 0, 0])", "rig.json: deformers[0].up: must not be zero"},
      {kCurve + R"(, "axis": "x", "frame": "frenet", "up": [0, 1, 0])",
       "rig.json: deformers[0].up: is not used with frame \"frenet\" (N follows the curvature)"},
      {kCurve + R"(, "axis": "x", "close_frame": true)",
       "rig.json: deformers[0].close_frame: only applies to a closed curve with frame \"rmf\""},
      {kCurve + R"(, "axis": "x", "twist_keys": [[0, 0], [0.5, 1], [0.5, 2]])",
       "rig.json: deformers[0].twist_keys[2][0]: t must increase from key to key, got 0.5 after "
       "0.5"},
      {kCurve + R"(, "axis": "x", "twist_keys": [[0, 0], [1.5, 1]])",
       "rig.json: deformers[0].twist_keys[1][0]: t must be in [0, 1], got 1.5"},
      {kCurve + R"(, "axis": "x", "twist_keys": [])",
       "rig.json: deformers[0].twist_keys: needs at least one key"},
      {kCurve + R"(, "axis": "x", "twist_keys": [[0, 0, 1]])",
       "rig.json: deformers[0].twist_keys[0]: expected [t, value], got an array"},
      {kCurve + R"(, "axis": "x", "twist_keys": 3)",
       "rig.json: deformers[0].twist_keys: expected [[t, value], ...] or {\"keys\": ..., "
       "\"interp\": ...}, got 3"},
      {kCurve + R"(, "axis": "x", "scale_keys": {"keys": [[0, 1]], "interp": "cubic"})",
       "rig.json: deformers[0].scale_keys.interp: unknown interp \"cubic\" (expected linear, "
       "smooth or step)"},
      {kCurve + R"(, "axis": "x", "scale_keys": {"keys": [[0, 1]], "interp": "step", "x": 1})",
       "rig.json: deformers[0].scale_keys.x: unknown field"},
      {kCurve + R"(, "axis": "x", "scale_keys": [[0, 1], [1, -0.5]])",
       "rig.json: deformers[0].scale_keys[1][1]: must be >= 0, got -0.5 (a negative scale turns "
       "the cross-section inside out)"},
      {kCurve + R"(, "axis": "x", "radius": 1)", "rig.json: deformers[0].radius: unknown field"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i)
    EXPECT_EQ(error(cases[i].first), cases[i].second) << "case " << i;
}

}  // namespace
}  // namespace warpkit
