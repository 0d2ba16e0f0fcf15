// The rig fields of the local deformers (wires, points, surface): parsing end to end from JSON
// text, and the catalogue of malformed fields with the exact message each must produce.
#include <gtest/gtest.h>

#include "support/rig_checks.h"

#include <fstream>
#include <sstream>

#include "io/deformer_registry.h"
#include "warpkit/core/errors.h"
#include "warpkit/io/rig.h"
#include "warpkit/warps/points.h"
#include "warpkit/warps/surface.h"
#include "warpkit/warps/wires.h"

namespace warpkit {
namespace {

const std::string kFile = "rig.json";

std::shared_ptr<const Warp> parse(const std::string& text) { return test::parse_stage(text); }
std::string error_of(const std::string& text) { return test::stage_error_of(text); }

const std::string kLine = R"({"type": "polyline", "points": [[0,0,0],[1,0,0]]})";
const std::string kLineUp = R"({"type": "polyline", "points": [[0,0,0.5],[1,0,0.5]]})";

std::string wires(const std::string& wire_fields, const std::string& top = "") {
  return R"({"type": "wires", )" + top + R"("wires": [{"reference": )" + kLine +
         R"(, "deformed": )" + kLineUp + ", " + wire_fields + "}]}";
}

TEST(RigLocalTest, parses_wires_with_defaults) {
  const auto w = parse(wires(R"("radius": 0.5)"));
  ASSERT_TRUE(w);
  EXPECT_EQ(w->type(), "wires");
  const auto& d = dynamic_cast<const WireDeformer&>(*w);
  EXPECT_EQ(d.wire(0).options.scale, 1.0);
  EXPECT_EQ(d.wire(0).options.rotation, 1.0);
  EXPECT_EQ(d.wire(0).options.falloff, Falloff::smooth);
  EXPECT_EQ(d.options().blend, Blend::biased);
  EXPECT_EQ(d.options().localization, 1.0);
  const Vec3 q = w->apply_point(Vec3(0.5, 0, 0));
  EXPECT_LT((q - Vec3(0.5, 0, 0.5)).norm(), 1e-12);
}

TEST(RigLocalTest, parses_bspline_bezier_and_rational_curves) {
  const std::string spline =
      R"({"type": "bspline", "degree": 2, "points": [[0,0,0],[1,1,0],[2,0,0],[3,1,0]],
      "knots": [0,0,0,0.4,1,1,1], "weights": [1,2,1,1]})";
  const std::string text = R"({"type": "wires", "blend": "max", "localization": 2, "wires": [
      {"reference": )" + spline +
                           R"(, "deformed": )" + spline + R"(, "radius": 1, "falloff": "wyvill"},
      {"reference": {"type": "bezier", "points": [[0,0,1],[1,0,2],[2,0,1]], "weights": [1,3,1]},
       "deformed": {"type": "bezier", "points": [[0,0,1],[1,0,3],[2,0,1]], "weights": [1,3,1]}, "radius": 0.3,
       "holder": {"type": "polyline", "points": [[0,1,1],[2,1,1]], "closed": false}},
      {"reference": {"type": "bspline", "points": [[1,0,0],[0,1,0],[-1,0,0],[0,-1,0]], "closed": true},
       "deformed": {"type": "bspline", "points": [[1,0,0],[0,1,0],[-1,0,0],[0,-2,0]], "closed": true}, "radius": 0.2}]})";
  const auto w = parse(text);
  const auto& d = dynamic_cast<const WireDeformer&>(*w);
  EXPECT_EQ(d.wire_count(), 3u);
  EXPECT_EQ(d.options().blend, Blend::max);
  EXPECT_TRUE(d.wire(0).reference.spline().rational());
  EXPECT_TRUE(d.wire(1).options.holder.has_value());
  EXPECT_TRUE(d.wire(2).reference.closed());
}

TEST(RigLocalTest, parses_points) {
  const auto w =
      parse(R"({"type": "points", "reference": [[0,0,0],[1,0,0]], "deformed": [[0,0,1],[1,0,0]],
      "radius": [0.5, 0.2], "scale": 1, "mode": "blend", "localization": 3, "rotation": 0.5,
      "reference_tangents": [[1,0,0],[1,0,0]], "deformed_tangents": [[0,1,0],[1,0,0]], "falloff": "smoothstep"})");
  const auto& d = dynamic_cast<const PointDeformer&>(*w);
  EXPECT_EQ(d.options().mode, PointsMode::blend);
  EXPECT_EQ(d.options().radius.size(), 2u);
  EXPECT_EQ(d.options().falloff, Falloff::smoothstep);
}

const std::string kSquare = R"({"type": "bspline_surface", "size": [2, 2], "degree": [1, 1],
    "points": [[-1,-1,0],[-1,1,0],[1,-1,0],[1,1,0]]})";
const std::string kSquareUp = R"({"type": "bspline_surface", "size": [2, 2], "degree": [1, 1],
    "points": [[-1,-1,1],[-1,1,1],[1,-1,1],[1,1,1]]})";

TEST(RigLocalTest, parses_surface) {
  const auto w =
      parse(R"({"type": "surface", "reference": )" + kSquare + R"(, "deformed": )" + kSquareUp +
            R"(, "radius": 0.4, "scale": 1, "rotation": 1.0, "falloff": "smooth"})");
  const auto& d = dynamic_cast<const SurfaceDeformer&>(*w);
  EXPECT_EQ(d.options().radius, 0.4);
  EXPECT_LT((w->apply_point(Vec3(0.2, 0.1, 0)) - Vec3(0.2, 0.1, 1)).norm(), 1e-12);
  const auto b = parse(R"({"type": "surface", "radius": 1,
      "reference": {"type": "bezier_surface", "size": [2, 3], "points": [[0,0,0],[0,1,0],[0,2,0],[1,0,0],[1,1,1],[1,2,0]], "weights": [1,1,1,1,2,1]},
      "deformed": {"type": "bezier_surface", "size": [2, 3], "points": [[0,0,0],[0,1,0],[0,2,0],[1,0,0],[1,1,2],[1,2,0]], "weights": [1,1,1,1,2,1]}})");
  EXPECT_EQ(dynamic_cast<const SurfaceDeformer&>(*b).reference().degree_v(), 2);
}

TEST(RigLocalTest, surface_error_catalogue) {
  auto surface = [](const std::string& ref, const std::string& def, const std::string& extra) {
    return R"({"type": "surface", "reference": )" + ref + R"(, "deformed": )" + def + ", " + extra +
           "}";
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {surface(kSquare, kSquareUp, R"("radius": 0)"),
       "rig.json: deformers[0].radius: must be > 0, got 0"},
      {surface(kSquare, kSquareUp, R"("radius": 1, "rotation": 2)"),
       "rig.json: deformers[0].rotation: must be in [0, 1], got 2"},
      {surface(
           kSquare,
           R"({"type": "bspline_surface", "size": [2, 2], "degree": [1, 1], "points": [[0,0,0],[0,1,0],[1,0,0]]})",
           R"("radius": 1)"),
       "rig.json: deformers[0].deformed.points: expected 4 points (size 2 x 2), got 3"},
      {surface(
           kSquare,
           R"({"type": "bezier_surface", "size": [2, 2], "points": [[0,0,0],[0,1,0],[1,0,0],[1,1,0]]})",
           R"("radius": 1)"),
       "rig.json: deformers[0].deformed: deformed is a bezier_surface but reference is a "
       "bspline_surface"},
      {surface(R"({"type": "nurbs", "size": [2, 2], "points": []})", kSquare, R"("radius": 1)"),
       "rig.json: deformers[0].reference.type: unknown surface type \"nurbs\" (expected "
       "bspline_surface or bezier_surface)"},
      {surface(R"({"type": "bspline_surface", "size": [2], "points": []})", kSquare,
               R"("radius": 1)"),
       "rig.json: deformers[0].reference.size: expected [u, v] (two whole numbers), got an array"},
      {surface(R"({"type": "bspline_surface", "size": [2, 2], "degree": [1, 16], "points": []})",
               kSquare, R"("radius": 1)"),
       "rig.json: deformers[0].reference.degree[1]: must be between 1 and 15, got 16"},
      {surface(
           R"({"type": "bspline_surface", "size": [2, 2], "degree": [1, 1], "knots_u": [0, 1, 0, 1], "points": [[-1,-1,0],[-1,1,0],[1,-1,0],[1,1,0]]})",
           kSquare, R"("radius": 1)"),
       "rig.json: deformers[0].reference.knots_u[2]: must be non-decreasing, got 0 after 1"},
      {surface(kSquare, kSquareUp, R"("radius": 1, "holder": 1)"),
       "rig.json: deformers[0].holder: unknown field"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i)
    EXPECT_EQ(error_of(cases[i].first), cases[i].second) << "case " << i;
}

// The deformer examples in docs/rig-format.md parse and build (docs cannot drift from the parser).
TEST(RigLocalTest, docs_examples_parse) {
  const std::string data = WARPKIT_TEST_DATA;  // <root>/tests/data, which need not exist
  const std::string docs = data.substr(0, data.rfind("/tests/data")) + "/docs/";
  std::ifstream in(docs + "rig-format.md");
  ASSERT_TRUE(in) << "docs/rig-format.md not found";
  std::stringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  int parsed = 0;
  for (std::size_t at = all.find("```json\n"); at != std::string::npos;
       at = all.find("```json\n", at + 1)) {
    const std::size_t begin = at + 8, end = all.find("```", begin);
    const std::string block = all.substr(begin, end - begin);
    for (const char* type : {"\"wires\"", "\"points\"", "\"surface\"", "\"twist\"", "\"taper\"",
                             "\"bend\"", "\"shear\"", "\"path\"", "\"lattice\""}) {
      if (block.find(std::string("{\"type\": ") + type) != 0) continue;
      EXPECT_NO_THROW(
          EXPECT_EQ(parse_rig("{\"deformers\": [" + block + "]}", "rig-format.md").size(), 1u))
          << block;
      ++parsed;
    }
  }
  EXPECT_EQ(parsed, 10);  // one example per deformer type, and wires with keys (issue 10)
}

// The benchmark rig (bench/data/wires_1m.json, written by warpkit_wires_bench --write) parses.
TEST(RigLocalTest, benchmark_rig_parses) {
  const std::string data = WARPKIT_TEST_DATA;
  const std::string path = data.substr(0, data.rfind("/tests/data")) + "/bench/data/wires_1m.json";
  const nlohmann::json j = json::parse_file(path);
  json::Object o(j.at("deformers").at(0), path, "deformers[0]");
  const std::string type = o["type"].string();
  const auto w = rig_detail::find_entry(type)->parse(o);
  ASSERT_TRUE(w);
  EXPECT_EQ(dynamic_cast<const WireDeformer&>(*w).wire_count(), 8u);
  EXPECT_EQ(dynamic_cast<const WireDeformer&>(*w).wire(0).reference.spans().size(), 64u);
}

// The registry knows which types bind and which have closed-form inverses.
TEST(RigLocalTest, registry_says_which_types_bind) {
  for (const char* t : {"wires", "points", "surface"}) {
    ASSERT_NE(find_deformer_type(t), nullptr) << t;
    EXPECT_TRUE(find_deformer_type(t)->bound) << t;
    EXPECT_FALSE(find_deformer_type(t)->exact_inverse) << t;
  }
  for (const char* t : {"twist", "taper", "bend", "shear"}) {
    ASSERT_NE(find_deformer_type(t), nullptr) << t;
    EXPECT_FALSE(find_deformer_type(t)->bound) << t;
    EXPECT_TRUE(find_deformer_type(t)->exact_inverse) << t;
  }
  EXPECT_EQ(find_deformer_type("spin"), nullptr);
  EXPECT_EQ(deformer_type_list(),
            "twist, taper, bend, shear, lattice, wires, points, surface or path");
}

TEST(RigLocalTest, error_catalogue) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {wires(R"("radius": -1)"), "rig.json: deformers[0].wires[0].radius: must be > 0, got -1"},
      {wires(R"("radius": 0)"), "rig.json: deformers[0].wires[0].radius: must be > 0, got 0"},
      {wires(R"("scale": 2)"), "rig.json: deformers[0].wires[0].radius: missing required field"},
      {wires(R"("radius": 1, "rotation": 1.5)"),
       "rig.json: deformers[0].wires[0].rotation: must be in [0, 1], got 1.5"},
      {wires(R"("radius": 1, "rotation": -0.5)"),
       "rig.json: deformers[0].wires[0].rotation: must be in [0, 1], got -0.5"},
      {wires(R"("radius": 1, "falloff": "gauss")"),
       "rig.json: deformers[0].wires[0].falloff: unknown falloff \"gauss\" (expected smooth, "
       "smoothstep or wyvill)"},
      {wires(R"("radius": 1, "speed": 2)"), "rig.json: deformers[0].wires[0].speed: unknown field"},
      {wires(R"("radius": 1)", R"("localization": 0, )"),
       "rig.json: deformers[0].localization: must be > 0, got 0 (m <= 0 makes the blend jump at "
       "influence boundaries)"},
      {wires(R"("radius": 1)", R"("blend": "average", )"),
       "rig.json: deformers[0].blend: unknown blend \"average\" (expected biased, sum or max)"},
      {wires(R"("radius": 1)", R"("extra": 1, )"), "rig.json: deformers[0].extra: unknown field"},
      {R"({"type": "wires", "wires": []})",
       "rig.json: deformers[0].wires: needs at least one wire"},
      {R"({"type": "wires"})", "rig.json: deformers[0].wires: missing required field"},
      {R"({"type": "wires", "wires": [{"reference": {"type": "nurbs", "points": []}, "deformed": {}, "radius": 1}]})",
       "rig.json: deformers[0].wires[0].reference.type: unknown curve type \"nurbs\" (expected "
       "polyline, bezier or bspline)"},
      {R"({"type": "wires", "wires": [{"reference": {"type": "polyline", "points": [[0,0,0]]}, "deformed": {}, "radius": 1}]})",
       "rig.json: deformers[0].wires[0].reference: a polyline needs at least 2 points, got 1"},
      {R"({"type": "wires", "wires": [{"reference": {"type": "polyline", "points": [[0,0,0],[0,0]]}, "deformed": {}, "radius": 1}]})",
       "rig.json: deformers[0].wires[0].reference.points[1]: expected [x, y, z], got an array"},
      {R"({"type": "wires", "wires": [{"reference": {"type": "polyline", "points": [[0,0,0],[1,0,0]], "degree": 2}, "deformed": {}, "radius": 1}]})",
       "rig.json: deformers[0].wires[0].reference.degree: unknown field"},
      {R"({"type": "wires", "wires": [{"reference": {"type": "bspline", "degree": 20, "points": [[0,0,0],[1,0,0]]}, "deformed": {}, "radius": 1}]})",
       "rig.json: deformers[0].wires[0].reference.degree: must be between 1 and 15, got 20"},
      {R"({"type": "wires", "wires": [{"reference": {"type": "bspline", "degree": 1, "points": [[0,0,0],[1,0,0]], "knots": [0,0,1]}, "deformed": {}, "radius": 1}]})",
       "rig.json: deformers[0].wires[0].reference.knots: expected 4 values (points + degree + 1), "
       "got 3"},
      {R"({"type": "wires", "wires": [{"reference": {"type": "bspline", "degree": 1, "points": [[0,0,0],[1,0,0]], "knots": [0,1,0.5,1]}, "deformed": {}, "radius": 1}]})",
       "rig.json: deformers[0].wires[0].reference.knots[2]: must be non-decreasing, got 0.5 after "
       "1"},
      {R"({"type": "wires", "wires": [{"reference": {"type": "bezier", "points": [[0,0,0],[1,0,0]], "weights": [1,-1]}, "deformed": {}, "radius": 1}]})",
       "rig.json: deformers[0].wires[0].reference.weights[1]: must be finite and > 0, got -1"},
      {R"({"type": "wires", "wires": [{"reference": )" + kLine +
           R"(, "deformed": {"type": "polyline", "points": [[0,0,0],[1,0,0],[2,0,0]]}, "radius": 1}]})",
       "rig.json: deformers[0].wires[0].deformed: deformed has 3 points but reference has 2"},
      {R"({"type": "wires", "wires": [{"reference": )" + kLine +
           R"(, "deformed": {"type": "bezier", "points": [[0,0,0],[1,0,0]]}, "radius": 1}]})",
       "rig.json: deformers[0].wires[0].deformed: deformed is a bezier but reference is a "
       "polyline"},
      {R"({"type": "wires", "wires": [{"reference": {"type": "polyline", "points": [[0,0,0],[0,0,0]]}, "deformed": {"type": "polyline", "points": [[0,0,0],[0,0,0]]}, "radius": 1}]})",
       "rig.json: deformers[0].wires[0].reference: points[1] repeats points[0]: a zero-length "
       "segment has no direction"},
      {R"({"type": "points", "reference": [], "deformed": [], "radius": 1})",
       "rig.json: deformers[0].reference: a points deformer needs at least one point"},
      {R"({"type": "points", "reference": [[0,0,0]], "deformed": [[0,0,0],[1,1,1]], "radius": 1})",
       "rig.json: deformers[0].deformed: expected 1 points (as reference), got 2"},
      {R"({"type": "points", "reference": [[0,0,0],[1,0,0]], "deformed": [[0,0,0],[1,1,1]], "radius": [1, -2]})",
       "rig.json: deformers[0].radius[1]: must be > 0, got -2"},
      {R"({"type": "points", "reference": [[0,0,0]], "deformed": [[0,0,0]]})",
       "rig.json: deformers[0].radius: missing required field"},
      {R"({"type": "points", "reference": [[0,0,0]], "deformed": [[0,0,0]], "radius": 1, "mode": "nearest"})",
       "rig.json: deformers[0].mode: unknown mode \"nearest\" (expected closest or blend)"},
      {R"({"type": "points", "reference": [[0,0,0]], "deformed": [[0,0,0]], "radius": 1, "reference_tangents": [[1,0,0]]})",
       "rig.json: deformers[0].deformed_tangents: reference_tangents and deformed_tangents must be "
       "given together"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i)
    EXPECT_EQ(error_of(cases[i].first), cases[i].second) << "case " << i;
}

}  // namespace
}  // namespace warpkit
