// The rig fields of the `lattice` deformer: parsing from JSON text, the canonical writer
// (defaults and undeformed points omitted), its controls, and the catalogue of malformed fields
// with the exact message each must produce.
#include <gtest/gtest.h>

#include "support/rig_checks.h"

#include "io/deformer_registry.h"
#include "support/rig_checks.h"
#include "warpkit/core/errors.h"
#include "warpkit/io/rig.h"
#include "warpkit/warps/lattice.h"

namespace warpkit {
namespace {

const std::string kFile = "rig.json";

std::shared_ptr<const Warp> parse(const std::string& text) { return test::parse_stage(text); }
std::string error_of(const std::string& text) { return test::stage_error_of(text); }

const Lattice& lattice_of(const Warp& w) { return dynamic_cast<const MapWarp<Lattice>&>(w).map(); }

const std::string kBox = R"("origin": [-1, -1, -1], "axes": [[2, 0, 0], [0, 2, 0], [0, 0, 2]])";

std::string lattice(const std::string& fields) {
  return R"({"type": "lattice", )" + kBox + ", " + fields + "}";
}

/// The 8 points of a 2×2×2 lattice on kBox, the last one moved up by 0.5.
const std::string kCorners =
    R"("points": [[-1,-1,-1],[1,-1,-1],[-1,1,-1],[1,1,-1],[-1,-1,1],[1,-1,1],[-1,1,1],[1,1,1.5]])";

TEST(RigLatticeTest, parses_with_defaults) {
  const auto w = parse(lattice(R"("divisions": [4, 3, 2])"));
  EXPECT_EQ(w->type(), "lattice");
  const Lattice& l = lattice_of(*w);
  EXPECT_EQ(l.options().interpolation, LatticeInterpolation::bspline);
  EXPECT_TRUE(l.undeformed());
  EXPECT_EQ(l.reference().size(), 24u);
  EXPECT_EQ(l.reference()[1], Vec3(-1 + 2.0 / 3, -1, -1));  // i fastest
  EXPECT_EQ(l.reference()[4], Vec3(-1, 0, -1));
  EXPECT_FALSE(find_deformer_type("lattice")->bound);
  EXPECT_FALSE(find_deformer_type("lattice")->exact_inverse);
}

TEST(RigLatticeTest, parses_points_and_every_interpolation) {
  for (const char* kind : {"bezier", "bspline", "cardinal", "catmull_rom", "linear"}) {
    const auto w = parse(lattice(std::string(R"("divisions": [2, 2, 2], )") + kCorners +
                                 R"(, "interpolation": ")" + kind + "\""));
    const Lattice& l = lattice_of(*w);
    EXPECT_STREQ(interpolation_name(l.options().interpolation), kind);
    EXPECT_FALSE(l.undeformed());
    // The interpolating kinds take the moved corner to its new place; the B-spline
    // approximates: at the corner its weights are 1/6 + 2/3 + 1/6 on the boundary point and
    // 1/6 on its neighbour per axis, so the corner moves by (5/6)³ of 0.5.
    const double moved = std::string(kind) == "bspline" ? 0.5 * 125 / 216 : 0.5;
    EXPECT_LT((w->apply_point(Vec3(1, 1, 1)) - Vec3(1, 1, 1 + moved)).norm(), 1e-15) << kind;
  }
}

TEST(RigLatticeTest, canonical_form_omits_defaults_and_undeformed_points) {
  const Rig plain = parse_rig(
      R"({"deformers": [{"type": "lattice", "origin": [-1,-1,-1], "axes": [[2,0,0],[0,2,0],[0,0,2]],
          "divisions": [2, 2, 2], "interpolation": "bspline",
          "points": [[-1,-1,-1],[1,-1,-1],[-1,1,-1],[1,1,-1],[-1,-1,1],[1,-1,1],[-1,1,1],[1,1,1]]}]})",
      kFile);
  EXPECT_EQ(serialize_rig(plain), R"({
  "deformers": [
    {
      "type": "lattice",
      "origin": [-1, -1, -1],
      "axes": [
        [2, 0, 0],
        [0, 2, 0],
        [0, 0, 2]
      ],
      "divisions": [2, 2, 2]
    }
  ]
}
)");
  const Rig moved =
      parse_rig(R"({"deformers": [)" +
                    lattice(std::string(R"("divisions": [2, 2, 2], "interpolation": "linear", )") +
                            kCorners) +
                    "]}",
                kFile);
  const std::string text = test::expect_round_trip(moved, "moved lattice");
  EXPECT_NE(text.find("\"points\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"interpolation\": \"linear\""), std::string::npos) << text;
  test::expect_round_trip(plain, "undeformed lattice");
}

TEST(RigLatticeTest, controls_are_the_cage) {
  const Rig rig = parse_rig(
      R"({"deformers": [)" + lattice(std::string(R"("divisions": [2, 2, 2], )") + kCorners) + "]}",
      kFile);
  DeformerControls c;
  add_controls(rig, c);
  ASSERT_EQ(c.lattices.size(), 1u);
  EXPECT_EQ(c.lattices[0].divisions, (std::array<int, 3>{2, 2, 2}));
  ASSERT_EQ(c.lattices[0].deformed.size(), 8u);
  EXPECT_EQ(c.lattices[0].reference[7], Vec3(1, 1, 1));
  EXPECT_EQ(c.lattices[0].deformed[7], Vec3(1, 1, 1.5));
}

TEST(RigLatticeTest, error_catalogue) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {lattice(R"("divisions": [4, 1, 4])"),
       "rig.json: deformers[0].divisions[1]: must be between 2 and 64, got 1"},
      {lattice(R"("divisions": [4, 4, 100000000000])"),
       "rig.json: deformers[0].divisions[2]: must be between 2 and 64, got 100000000000"},
      {lattice(R"("divisions": [4, -3, 4])"),
       "rig.json: deformers[0].divisions[1]: must be between 2 and 64, got -3"},
      {lattice(R"("divisions": [4, 4])"),
       "rig.json: deformers[0].divisions: expected [l, m, n] (three whole numbers), got an array"},
      {lattice(R"("divisions": [4, 2.5, 4])"),
       "rig.json: deformers[0].divisions[1]: expected a whole number, got 2.5"},
      {lattice(R"("divisions": [2, 2, 3], "points": [[0,0,0],[1,1,1]])"),
       "rig.json: deformers[0].points: expected 12 points (divisions 2 x 2 x 3), got 2"},
      {lattice(
           R"("divisions": [2, 2, 2], "points": [[0,0,0],[1,0,0],[0,1,0],[1,1,0],[0,0,1],[1,0,1],[0,1,1],[1,1,1e999]])"),
       "rig.json: invalid JSON: number overflow parsing '1e999'"},
      {R"({"type": "lattice", "origin": [0,0,0], "axes": [[1,0,0],[0,1,0],[1,1,0]], "divisions": [2,2,2]})",
       "rig.json: deformers[0].axes: the three axes must be linearly independent, got det [a0 a1 "
       "a2] = 0"},
      {R"({"type": "lattice", "origin": [0,0,0], "axes": [[1,0,0],[0,1,0]], "divisions": [2,2,2]})",
       "rig.json: deformers[0].axes: expected three axes [[x, y, z], [x, y, z], [x, y, z]], got an "
       "array"},
      {R"({"type": "lattice", "axes": [[1,0,0],[0,1,0],[0,0,1]], "divisions": [2,2,2]})",
       "rig.json: deformers[0].origin: missing required field"},
      {lattice(R"("divisions": [2, 2, 2], "interpolation": "cubic")"),
       "rig.json: deformers[0].interpolation: unknown interpolation \"cubic\" (expected bspline, "
       "bezier, cardinal, catmull_rom or linear)"},
      {lattice(R"("divisions": [2, 2, 2], "tension": 0.5)"),
       "rig.json: deformers[0].tension: unknown field"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i)
    EXPECT_EQ(error_of(cases[i].first), cases[i].second) << "case " << i;
}

}  // namespace
}  // namespace warpkit
