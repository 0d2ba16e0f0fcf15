// Weights through the CLI (docs/rig-format.md "Weights and masks"): `warpkit deform` with
// per-vertex weights from a PLY property and from a weights file (against the formula on the
// unweighted stage's output), their errors, `--refine` carrying weights, `rig format` rewriting
// a weight file's path, `rig check`, and `render --weights`.
#include <gtest/gtest.h>

#include <cmath>

#include "support/cli.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/rig.h"

namespace warpkit {
namespace {

using test::q;
using test::read_text;
using test::run_cli;
using test::TempDir;
using test::write_text;

/// Positions written by the CLI (shortest round-trip text) against the formula evaluated here:
/// the same operations, a few ulps of unit-size coordinates.
constexpr double kFormulaTolerance = 1e-14;
/// A rest point recovered by rotating the plain twist's output back: a few more roundings of
/// unit-size coordinates.
constexpr double kRotatedBackTolerance = 1e-12;

// A quad strip of 6 vertices with a weight per vertex (ascii PLY).
const char* kPly =
    "ply\nformat ascii 1.0\nelement vertex 6\nproperty double x\nproperty double y\n"
    "property double z\nproperty double w\nelement face 2\nproperty list uchar int vertex_indices\n"
    "end_header\n"
    "0 0 0.5 0\n1 0 0.5 0.25\n2 0 0.5 1\n0 1 0.5 0.5\n1 1 0.5 0.75\n2 1 0.5 1\n"
    "4 0 1 4 3\n4 1 2 5 4\n";
const double kWeights[6] = {0, 0.25, 1, 0.5, 0.75, 1};

const char* kTwist = R"({"type": "twist", "axis": "z", "rate": 0.7)";

std::vector<double> positions(const std::filesystem::path& p) {
  return read_mesh(p.string()).positions;
}

/// p + w(D(p) − p) for each vertex, D the unweighted twist's output in `plain`.
void expect_weighted(const std::vector<double>& rest, const std::vector<double>& plain,
                     const std::vector<double>& weighted, const double* w) {
  ASSERT_EQ(weighted.size(), rest.size());
  for (std::size_t i = 0; i < rest.size(); ++i) {
    const double wi = w[i / 3];
    const double expected =
        wi == 0 ? rest[i] : wi == 1 ? plain[i] : rest[i] + wi * (plain[i] - rest[i]);
    EXPECT_NEAR(weighted[i], expected, kFormulaTolerance) << "coordinate " << i;
  }
}

TEST(CliWeightsTest, deform_weights_by_a_ply_vertex_property_and_by_a_file) {
  TempDir dir;
  write_text(dir / "mesh.ply", kPly);
  write_text(dir / "plain.json", std::string("{\"deformers\": [") + kTwist + "}]}");
  write_text(dir / "property.json", std::string("{\"deformers\": [") + kTwist +
                                        R"(, "weight": {"vertex_property": "w"}}]})");
  std::filesystem::create_directories(dir / "rigs");
  write_text(dir / "rigs" / "w.txt", "0 0.25 1\n0.5 0.75 1\n");
  write_text(dir / "rigs" / "file.json", std::string("{\"deformers\": [") + kTwist +
                                             R"(, "weight": {"file": "w.txt"}}]})");
  for (const char* rig : {"plain.json", "property.json", "rigs/file.json"}) {
    const auto r = run_cli("deform " + q(dir / rig) + " " + q(dir / "mesh.ply") + " " +
                           q(dir / (std::string(rig).substr(0, 4) + ".out.ply")));
    ASSERT_EQ(r.exit_code, 0) << rig << ": " << r.err;
  }
  const std::vector<double> rest = positions(dir / "mesh.ply");
  const std::vector<double> plain = positions(dir / "plai.out.ply");
  expect_weighted(rest, plain, positions(dir / "prop.out.ply"), kWeights);
  expect_weighted(rest, plain, positions(dir / "rigs.out.ply"), kWeights);
  EXPECT_EQ(positions(dir / "prop.out.ply")[0], rest[0]);  // w = 0: exactly in place
}

TEST(CliWeightsTest, refine_interpolates_the_weights_at_new_vertices) {
  // w = x/2 at the vertices: linear, so its linear interpolation is exact at every vertex the
  // refinement adds. A twist about x bends the strip (its angle 0.7·x varies along it). The
  // refinement measures the rig with the weighted stage at full strength, so the plain twist
  // refines the same way: its output q gives every new vertex's rest point p (x is kept; y, z
  // rotated back by −0.7·x), and the weighted output must be p + (p.x/2)(q − p).
  // (An OBJ strip with a weights file: a PLY's own extra property could not be written for the
  // vertices refinement adds, so the writer refuses that, docs/refinement.md.)
  TempDir dir;
  write_text(dir / "mesh.obj",
             "v 0 0 0.5\nv 1 0 0.5\nv 2 0 0.5\nv 0 1 0.5\nv 1 1 0.5\nv 2 1 0.5\n"
             "f 1 2 5 4\nf 2 3 6 5\n");
  write_text(dir / "w.txt", "0 0.5 1 0 0.5 1\n");
  const std::string twist_x = R"({"type": "twist", "axis": "x", "rate": 0.7)";
  write_text(dir / "plain.json", "{\"deformers\": [" + twist_x + "}]}");
  write_text(dir / "rig.json",
             "{\"deformers\": [" + twist_x + R"(, "weight": {"file": "w.txt"}}]})");
  for (const char* rig : {"plain", "rig"}) {
    const auto r = run_cli("-q deform " + q(dir / (std::string(rig) + ".json")) + " " +
                           q(dir / "mesh.obj") + " " + q(dir / (std::string(rig) + ".obj")) +
                           " --refine 0.002");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::vector<double> plain = positions(dir / "plain.obj");
  const std::vector<double> weighted = positions(dir / "rig.obj");
  ASSERT_EQ(plain.size(), weighted.size());
  ASSERT_GT(plain.size(), 3u * 6);  // refined
  for (std::size_t v = 0; v < plain.size() / 3; ++v) {
    const double x = plain[3 * v], qy = plain[3 * v + 1], qz = plain[3 * v + 2];
    const double c = std::cos(-0.7 * x), s = std::sin(-0.7 * x);
    const double py = c * qy - s * qz, pz = s * qy + c * qz, w = x / 2;
    EXPECT_EQ(weighted[3 * v], x) << "vertex " << v;
    EXPECT_NEAR(weighted[3 * v + 1], py + w * (qy - py), kRotatedBackTolerance) << "vertex " << v;
    EXPECT_NEAR(weighted[3 * v + 2], pz + w * (qz - pz), kRotatedBackTolerance) << "vertex " << v;
  }
}

TEST(CliWeightsTest, per_vertex_weights_on_the_wrong_input_are_located_errors) {
  TempDir dir;
  write_text(dir / "mesh.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write_text(dir / "rig.json", std::string("{\"deformers\": [") + kTwist +
                                   R"(, "weight": {"vertex_property": "w"}}]})");
  auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "mesh.obj") + " " +
                   q(dir / "out.obj"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (dir / "rig.json").string() +
                       ": deformers[0].weight.vertex_property: " + (dir / "mesh.obj").string() +
                       ": is an OBJ file, which cannot hold vertex properties (only PLY can; or "
                       "give the weights as {\"file\": …})\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out.obj"));
  write_text(dir / "scene.json", R"({"field": {"type": "sphere", "center": [0, 0, 0], "radius": 1}})");
  r = run_cli("polygonize " + q(dir / "rig.json") + " " + q(dir / "scene.json") + " " +
              q(dir / "out.obj") + " --resolution 8");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (dir / "rig.json").string() +
                       ": deformers[0].weight: per-vertex weights exist only when deforming a "
                       "mesh; " +
                       (dir / "scene.json").string() +
                       " (an implicit scene) has no vertices to carry them (use a mask)\n");
}

TEST(CliWeightsTest, rig_format_rewrites_a_weight_file_relative_to_out) {
  TempDir dir;
  std::filesystem::create_directories(dir / "a");
  std::filesystem::create_directories(dir / "b" / "c");
  write_text(dir / "a" / "rig.json", std::string("{\"deformers\": [") + kTwist +
                                         R"(, "weight": {"file": "w.txt"}}]})");
  const auto r = run_cli("rig format " + q(dir / "a" / "rig.json") + " " +
                         q(dir / "b" / "c" / "rig.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Rig moved = read_rig((dir / "b" / "c" / "rig.json").string());
  EXPECT_EQ(moved.stage(0).weight->name, "../../a/w.txt");
  const auto check = run_cli("rig check " + q(dir / "a" / "rig.json"));
  EXPECT_EQ(check.out, "deformers[0] twist: rotates about its axis, weighted by file \"w.txt\"\n");
}

#if WARPKIT_HAS_RENDER
TEST(CliWeightsTest, render_weights_draws_the_heat_map) {
  TempDir dir;
  write_text(dir / "mesh.ply", kPly);
  write_text(dir / "rig.json", std::string("{\"deformers\": [") + kTwist +
                                   R"(, "name": "spin", "weight": {"vertex_property": "w"}}]})");
  const auto plain = run_cli("render " + q(dir / "rig.json") + " " + q(dir / "mesh.ply") + " " +
                             q(dir / "plain.png") + " --size 64x48 --view front");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const auto heat = run_cli("render " + q(dir / "rig.json") + " " + q(dir / "mesh.ply") + " " +
                            q(dir / "heat.png") + " --size 64x48 --view front --weights spin");
  ASSERT_EQ(heat.exit_code, 0) << heat.err;
  EXPECT_NE(read_text(dir / "plain.png"), read_text(dir / "heat.png"));
  const auto by_index = run_cli("render " + q(dir / "rig.json") + " " + q(dir / "mesh.ply") +
                                " " + q(dir / "index.png") + " --size 64x48 --view front --weights 0");
  ASSERT_EQ(by_index.exit_code, 0) << by_index.err;
  EXPECT_EQ(read_text(dir / "index.png"), read_text(dir / "heat.png"));
  const auto bad = run_cli("render " + q(dir / "rig.json") + " " + q(dir / "mesh.ply") + " " +
                           q(dir / "bad.png") + " --weights twirl");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--weights: no stage named or numbered \"twirl\" (the rig has 1 stages)"),
            std::string::npos)
      << bad.err;
}
#endif

}  // namespace
}  // namespace warpkit
