// The rig field `weight` (docs/rig-format.md "Weights and masks"): parsing, the canonical
// writer, the catalogue of malformed weights with the exact message each must produce, and
// per-vertex weights read from PLY vertex properties and weight files (io/weights.h).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "error_of.h"
#include "support/rig_checks.h"
#include "warpkit/core/errors.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/rig.h"
#include "warpkit/io/weights.h"
#include "warpkit/warps/mask.h"

namespace warpkit {
namespace {

const std::string kTwist = R"({"type": "twist", "axis": "z", "rate": 0.5)";

Rig rig_with(const std::string& weight) {
  return parse_rig("{\"deformers\": [" + kTwist + ", \"weight\": " + weight + "}]}", "rig.json");
}

std::string weight_error(const std::string& weight) {
  return test::error_of([&] { rig_with(weight); });
}

TEST(RigWeightTest, parses_every_source) {
  EXPECT_EQ(rig_with("0.25").stage(0).weight->value, 0.25);
  const StageWeight v = *rig_with(R"({"vertex_property": "quality"})").stage(0).weight;
  EXPECT_EQ(v.source, WeightSource::vertex_property);
  EXPECT_EQ(v.name, "quality");
  const Rig f = parse_rig(R"({"deformers": [)" + kTwist + R"(, "weight": {"file": "w.txt"}}]})",
                          "dir/sub/rig.json");
  EXPECT_EQ(f.stage(0).weight->file_path(), "dir/sub/w.txt");
  const StageWeight m = *rig_with(
      R"({"mask": "gradient", "axis": "y", "range": [0, 2], "falloff": "wyvill", "invert": true})")
      .stage(0).weight;
  ASSERT_EQ(m.source, WeightSource::mask);
  const auto& g = dynamic_cast<const GradientMask&>(*m.mask).options();
  EXPECT_EQ(g.axis, Vec3::UnitY());
  EXPECT_EQ(g.profile.falloff, Falloff::wyvill);
  EXPECT_TRUE(g.profile.invert);
  EXPECT_FALSE(parse_rig("{\"deformers\": [" + kTwist + "}]}", "rig.json").stage(0).weight);
}

TEST(RigWeightTest, canonical_form_writes_weight_last_with_defaults_omitted) {
  const Rig rig = parse_rig(R"({"deformers": [
    {"weight": {"invert": false, "radius": 0.5, "center": [1, 0, 0], "falloff": "smooth", "mask": "sphere"},
     "type": "twist", "rate": 0.5, "axis": "z"},
    {"type": "shear", "axis": "z", "direction": "x", "rate": 0.1, "weight": 1},
    {"type": "shear", "axis": "z", "direction": "x", "rate": 0.1,
     "weight": {"mask": "gradient", "axis": [0, 0.6, 0.8], "range": [1, -1], "invert": true}}]})",
                            "rig.json");
  const std::string text = serialize_rig(rig);
  EXPECT_EQ(text, R"({
  "deformers": [
    {
      "type": "twist",
      "axis": "z",
      "rate": 0.5,
      "weight": {
        "mask": "sphere",
        "center": [1, 0, 0],
        "radius": 0.5
      }
    },
    {
      "type": "shear",
      "axis": "z",
      "direction": "x",
      "rate": 0.1
    },
    {
      "type": "shear",
      "axis": "z",
      "direction": "x",
      "rate": 0.1,
      "weight": {
        "mask": "gradient",
        "axis": [0, 0.6, 0.8],
        "range": [1, -1],
        "invert": true
      }
    }
  ]
}
)");
  test::expect_round_trip(rig, "weights");
}

TEST(RigWeightTest, malformed_weights_get_located_messages) {
  const std::string at = "rig.json: deformers[0].weight";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"1.5", at + ": must be in [0, 1], got 1.5"},
      {"-0.1", at + ": must be in [0, 1], got -0.1"},
      {"\"full\"", at + ": expected a number in [0, 1] or an object with \"vertex_property\", "
                        "\"file\" or \"mask\", got \"full\""},
      {"{}", at + ": expected one of \"vertex_property\", \"file\" or \"mask\""},
      {R"({"vertex_property": "w", "file": "w.txt"})",
       at + ".file: a weight has one source: \"vertex_property\" and \"file\" both given"},
      {R"({"vertex_property": ""})", at + ".vertex_property: must not be empty"},
      {R"({"file": 3})", at + ".file: expected a string, got 3"},
      {R"({"file": "w.txt", "invert": true})", at + ".invert: unknown field"},
      {R"({"mask": "cone"})",
       at + ".mask: unknown mask \"cone\" (expected sphere, box, gradient or curve)"},
      {R"({"mask": "sphere", "radius": 1})", at + ".center: missing required field"},
      {R"({"mask": "sphere", "center": [0, 0, 0], "radius": 0})",
       at + ".radius: must be > 0, got 0"},
      {R"({"mask": "sphere", "center": [0, 0, 0], "radius": 1, "falloff": "cubic"})",
       at + ".falloff: unknown falloff \"cubic\" (expected smooth, smoothstep or wyvill)"},
      {R"({"mask": "sphere", "center": [0, 0, 0], "radius": 1, "margin": 1})",
       at + ".margin: unknown field"},
      {R"({"mask": "box", "min": [0, 0, 0], "max": [1, 1, -1], "margin": 1})",
       at + ".max: must be ≥ min in every coordinate, got -1 < 0 in z"},
      {R"({"mask": "box", "min": [0, 0, 0], "max": [1, 1, 1], "margin": 0})",
       at + ".margin: must be > 0, got 0"},
      {R"({"mask": "gradient", "axis": "w", "range": [0, 1]})",
       at + ".axis: expected \"x\", \"y\" or \"z\", got \"w\""},
      {R"({"mask": "gradient", "axis": [1, 1, 0], "range": [0, 1]})",
       at + ".axis: must be a unit vector, got length 1.4142135623730951"},
      {R"({"mask": "gradient", "axis": "x", "range": [0, 1, 2]})",
       at + ".range: expected [start, end] (two numbers), got an array"},
      {R"({"mask": "gradient", "axis": "x", "range": [1, 1]})",
       at + ".range: must be two different numbers, got 1 twice"},
      {R"({"mask": "curve", "curve": {"type": "polyline", "points": [[0, 0, 0]]}, "radius": 1})",
       at + ".curve: a polyline needs at least 2 points, got 1"},
      {R"({"mask": "curve", "curve": {"type": "polyline", "points": [[0, 0, 0], [1, 0, 0]]}, "radius": -1})",
       at + ".radius: must be > 0, got -1"},
  };
  for (const auto& [weight, message] : cases) EXPECT_EQ(weight_error(weight), message) << weight;
}

TEST(RigWeightTest, set_parameter_edits_a_weight_like_a_file_would) {
  Rig rig = rig_with(R"({"mask": "sphere", "center": [0, 0, 0], "radius": 1})");
  set_parameter(rig, 0, "weight.radius", "2");
  EXPECT_EQ(dynamic_cast<const SphereMask&>(*rig.stage(0).weight->mask).options().radius, 2.0);
  EXPECT_EQ(test::error_of([&] { set_parameter(rig, 0, "weight.radius", "-1"); }),
            "<rig>: deformers[0].weight.radius: must be > 0, got -1");
  EXPECT_EQ(dynamic_cast<const SphereMask&>(*rig.stage(0).weight->mask).options().radius, 2.0);
  set_parameter(rig, 0, "weight", "0.5");
  EXPECT_EQ(rig.stage(0).weight->value, 0.5);
}

// ---- per-vertex weights ------------------------------------------------------------------------

const std::string kPlyAscii =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nproperty uchar red\nproperty float w\nelement face 1\n"
    "property list uchar int vertex_indices\nend_header\n"
    "0 0 0 255 0.25\n1 0 0 255 1\n0 1 0 255 0\n3 0 1 2\n";

std::string binary_ply() {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nproperty double w\nend_header\n";
  for (const double w : {0.75, 0.125}) {
    const float xyz[3] = {1, 2, 3};
    s.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
    s.append(reinterpret_cast<const char*>(&w), sizeof w);
  }
  return s;
}

TEST(VertexWeightsTest, reads_a_ply_vertex_property_ascii_and_binary) {
  const Mesh ascii = parse_mesh(kPlyAscii, MeshFormat::ply, "mesh.ply");
  EXPECT_EQ(vertex_property(ascii, "w"), (std::vector<double>{0.25, 1, 0}));
  EXPECT_EQ(vertex_property(ascii, "red"), (std::vector<double>{255, 255, 255}));
  const Mesh binary = parse_mesh(binary_ply(), MeshFormat::ply, "bin.ply");
  EXPECT_EQ(vertex_property(binary, "w"), (std::vector<double>{0.75, 0.125}));
  EXPECT_EQ(test::error_of([&] { vertex_property(ascii, "q"); }),
            "mesh.ply: has no vertex property \"q\" (it has x, y, z, red, w)");
  const Mesh obj = parse_mesh("v 0 0 0\n", MeshFormat::obj, "mesh.obj");
  EXPECT_EQ(test::error_of([&] { vertex_property(obj, "w"); }),
            "mesh.obj: is an OBJ file, which cannot hold vertex properties (only PLY can; or give "
            "the weights as {\"file\": …})");
}

TEST(VertexWeightsTest, read_vertex_weights_locates_every_error_in_the_rig) {
  const Mesh mesh = parse_mesh(kPlyAscii, MeshFormat::ply, "mesh.ply");
  const Rig w = parse_rig(R"({"deformers": [)" + kTwist + R"(}, )" + kTwist +
                              R"(, "weight": {"vertex_property": "w"}}]})",
                          "rig.json");
  const VertexWeights weights = read_vertex_weights(w, mesh, "rig.json");
  ASSERT_EQ(weights.stages.size(), 2u);
  EXPECT_TRUE(weights.stages[0].empty());
  EXPECT_EQ(weights.stages[1], (std::vector<double>{0.25, 1, 0}));
  const Rig red = rig_with(R"({"vertex_property": "red"})");
  EXPECT_EQ(test::error_of([&] { read_vertex_weights(red, mesh, "rig.json"); }),
            "rig.json: deformers[0].weight.vertex_property: vertex 0 of mesh.ply has red = 255, "
            "outside [0, 1]");
  const Mesh obj = parse_mesh("v 0 0 0\n", MeshFormat::obj, "mesh.obj");
  EXPECT_EQ(test::error_of([&] { read_vertex_weights(w, obj, "rig.json"); }),
            "rig.json: deformers[1].weight.vertex_property: mesh.obj: is an OBJ file, which cannot "
            "hold vertex properties (only PLY can; or give the weights as {\"file\": …})");
}

TEST(VertexWeightsTest, weight_files_resolve_beside_the_rig_and_count_must_match) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "warpkit_weight_files";
  fs::create_directories(dir / "rigs");
  std::ofstream(dir / "rigs" / "w.txt") << "0.5 1\n0\n";
  std::ofstream(dir / "rigs" / "bad.txt") << "0.5\n1 x\n";
  std::ofstream(dir / "rigs" / "big.txt") << "0.5 2 0\n";
  const std::string rig_path = (dir / "rigs" / "rig.json").string();
  const auto rig_of = [&](const std::string& file) {
    std::ofstream(rig_path) << R"({"deformers": [)" + kTwist + R"(, "weight": {"file": ")" + file +
                                   "\"}}]}";
    return read_rig(rig_path);
  };
  const Mesh mesh = parse_mesh(kPlyAscii, MeshFormat::ply, "mesh.ply");
  EXPECT_EQ(read_vertex_weights(rig_of("w.txt"), mesh, rig_path).stages[0],
            (std::vector<double>{0.5, 1, 0}));
  const std::string at = rig_path + ": deformers[0].weight.file: ";
  const std::string file = (dir / "rigs").string() + "/";
  EXPECT_EQ(test::error_of([&] { read_vertex_weights(rig_of("bad.txt"), mesh, rig_path); }),
            file + "bad.txt:2: expected a weight, got \"x\"");
  EXPECT_EQ(test::error_of([&] { read_vertex_weights(rig_of("big.txt"), mesh, rig_path); }),
            file + "big.txt:1: weight must be in [0, 1], got 2");
  const Mesh two = parse_mesh(binary_ply(), MeshFormat::ply, "bin.ply");
  EXPECT_EQ(test::error_of([&] { read_vertex_weights(rig_of("w.txt"), two, rig_path); }),
            at + file + "w.txt holds 3 weights but bin.ply has 2 vertices");
  EXPECT_EQ(test::error_of([&] { read_vertex_weights(rig_of("none.txt"), mesh, rig_path); }),
            at + file + "none.txt: cannot open: No such file or directory");

  // `rig format RIG OUT`: the path rewritten relative to OUT's directory.
  Rig moved = rig_of("w.txt");
  relocate_weight_files(moved, (dir / "out" / "rig.json").string());
  EXPECT_EQ(moved.stage(0).weight->name, "../rigs/w.txt");
  EXPECT_EQ(fs::weakly_canonical(moved.stage(0).weight->file_path()),
            fs::weakly_canonical(dir / "rigs" / "w.txt"));
  fs::remove_all(dir);
}

TEST(VertexWeightsTest, surfaces_and_scenes_refuse_per_vertex_weights) {
  const Rig rig = rig_with(R"({"file": "w.txt"})");
  EXPECT_EQ(test::error_of([&] { refuse_vertex_weights(rig, "rig.json", "s.json (a surface file)"); }),
            "rig.json: deformers[0].weight: per-vertex weights exist only when deforming a mesh; "
            "s.json (a surface file) has no vertices to carry them (use a mask)");
  EXPECT_EQ(test::error_of([&] {
              refuse_vertex_weights(rig_with(R"({"mask": "sphere", "center": [0, 0, 0], "radius": 1})"),
                                    "rig.json", "s.json");
            }),
            "no error");
}

}  // namespace
}  // namespace warpkit
