#include "support/cli.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>

#include "warpkit/warps/simd.h"

namespace warpkit {
namespace {

using test::run_cli;

TEST(CliTest, version_and_help) {
  const auto v = run_cli("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out, std::string("warpkit ") + WARPKIT_VERSION + "\n");
  const auto h = run_cli("--help");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("deform"), std::string::npos) << h.out;
}

TEST(CliTest, wrong_usage_exits_with_2) {
  const auto r = run_cli("--no-such-flag");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(r.err.empty());
  EXPECT_EQ(run_cli("no-such-command").exit_code, 2);
}

}  // namespace
}  // namespace warpkit

namespace warpkit {
namespace {

using test::read_text;
using test::run_cli;
using test::TempDir;
using test::write_text;

const char* kCube =
    "# a cube\nmtllib cube.mtl\nv -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\n"
    "v 1 1 1\nv -1 1 1\nvt 0 0\nvn 0 0 -1\ng cube\nusemtl red\nf 1/1/1 4/1/1 3/1/1 2/1/1\nf 5 6 7 "
    "8\n"
    "f 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

using test::q;

TEST(CliDeformTest, empty_rig_returns_the_file_byte_for_byte) {
  TempDir dir;
  write_text(dir / "cube.obj", kCube);
  write_text(dir / "rig.json", R"({"deformers": []})");
  const auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "cube.obj") + " " +
                         q(dir / "out.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(read_text(dir / "out.obj"), kCube);
}

TEST(CliDeformTest, twist_moves_vertices_and_keeps_everything_else) {
  TempDir dir;
  write_text(dir / "cube.obj", kCube);
  write_text(dir / "rig.json", R"({"deformers": [{"type": "twist", "axis": "z", "rate": 0.5}]})");
  const auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "cube.obj") + " " +
                         q(dir / "out.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string out = read_text(dir / "out.obj");
  EXPECT_NE(out.find("\nusemtl red\nf 1/1/1 4/1/1 3/1/1 2/1/1\n"), std::string::npos) << out;
  EXPECT_NE(out.find("mtllib cube.mtl\n"), std::string::npos);
  // Vertex 7 (1, 1, 1) turns by θ = 0.5 to (cos .5 − sin .5, sin .5 + cos .5, 1); shortest
  // round-trip digits parse back to exactly those doubles.
  double x = 0, y = 0, z = 0;
  const std::size_t seventh = [&] {
    std::size_t pos = 0;
    for (int i = 0; i < 7; ++i) pos = out.find("\nv ", pos) + 1;
    return pos;
  }();
  ASSERT_EQ(std::sscanf(out.c_str() + seventh, "v %lf %lf %lf", &x, &y, &z), 3);
  constexpr double kUlps = 4e-16;  // the library's (cos θ − 1) form may round differently by an ulp
  EXPECT_NEAR(x, std::cos(0.5) - std::sin(0.5), kUlps);
  EXPECT_NEAR(y, std::sin(0.5) + std::cos(0.5), kUlps);
  EXPECT_EQ(z, 1.0);
}

struct BadRun {
  const char* rig;
  const char* error;  ///< stderr, with DIR standing for the temp directory
};

class CliErrorTest : public ::testing::TestWithParam<BadRun> {};

TEST_P(CliErrorTest, one_line_exit_1_and_no_output_file) {
  TempDir dir;
  write_text(dir / "cube.obj", kCube);
  write_text(dir / "rig.json", GetParam().rig);
  const auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "cube.obj") + " " +
                         q(dir / "out.obj"));
  EXPECT_EQ(r.exit_code, 1);
  std::string expected = GetParam().error;
  for (std::size_t at; (at = expected.find("DIR")) != std::string::npos;)
    expected.replace(at, 3, dir.path().string());
  EXPECT_EQ(r.err, expected + "\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out.obj"));
  EXPECT_EQ(read_text(dir / "cube.obj"), kCube);
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, CliErrorTest,
    ::testing::Values(
        BadRun{R"({"deformers": [{"type": "twist", "axis": "z", "rate": "fast"}]})",
               "DIR/rig.json: deformers[0].rate: expected a number, got \"fast\""},
        BadRun{R"({"deformers": [{"type": "taper", "axis": "z", "rate": -2}]})",
               "DIR/rig.json: deformers[0]: taper scale 1 + k*a is negative (the taper would turn "
               "the object "
               "inside out) at 4 of 8 vertices of DIR/cube.obj (first: vertex 5)"},
        BadRun{"{",
               "DIR/rig.json:1: invalid JSON: syntax error while parsing object key - unexpected "
               "end of input; expected string literal"}));

TEST(CliDeformTest, bend_fold_warns_and_still_writes) {
  TempDir dir;
  write_text(dir / "cube.obj", kCube);
  write_text(dir / "rig.json",
             R"({"deformers": [{"type": "bend", "axis": "z", "toward": "x", "rate": 1}]})");
  const auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "cube.obj") + " " +
                         q(dir / "out.obj"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.err,
            "warpkit: warning: " + (dir / "rig.json").string() +
                ": deformers[0]: bend folds the object where k*z >= 1 (points beyond the centre of "
                "curvature) at 4 of 8 vertices of " +
                (dir / "cube.obj").string() + " (first: vertex 2)\n");
  EXPECT_TRUE(std::filesystem::exists(dir / "out.obj"));
  const auto quiet = run_cli("--quiet deform " + q(dir / "rig.json") + " " + q(dir / "cube.obj") +
                             " " + q(dir / "out2.obj"));
  EXPECT_EQ(quiet.err, "");
}

TEST(CliDeformTest, refuses_to_overwrite_its_input) {
  TempDir dir;
  write_text(dir / "cube.obj", kCube);
  write_text(dir / "rig.json", R"({"deformers": [{"type": "twist", "axis": "z", "rate": 0.5}]})");
  const auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "cube.obj") + " " +
                         q(dir / "cube.obj"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (dir / "cube.obj").string() + ": is also an input (" +
                       (dir / "cube.obj").string() +
                       "); warpkit never overwrites its inputs, write to another file\n");
  EXPECT_EQ(read_text(dir / "cube.obj"), kCube);
}

/// `deform` of `input` (text in `dir`) to an existing `output` that cannot hold it: exit 1 with
/// `message`, the previous output kept, and no temporary file left beside it (the OBJ and PLY
/// writers stream to one).
void expect_refused_conversion(const TempDir& dir, const std::string& input, const std::string& text,
                               const std::string& output, const std::string& message) {
  write_text(dir / input, text);
  write_text(dir / "rig.json", R"({"deformers": []})");
  write_text(dir / output, "previous");
  const auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / input) + " " +
                         q(dir / output));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_EQ(read_text(dir / output), "previous");
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename().string().find(".warpkit-"), std::string::npos)
        << entry.path();
}

TEST(CliDeformTest, refused_conversion_keeps_previous_output) {
  // OBJ groups, materials and UVs cannot go to STL.
  TempDir dir;
  expect_refused_conversion(dir, "cube.obj", kCube, "out.stl", "STL cannot hold");
}

TEST(CliDeformTest, refused_streamed_conversion_keeps_previous_output_and_no_temporary) {
  // A refused conversion to a streamed format is found before the first byte.
  TempDir dir;
  expect_refused_conversion(
      dir, "q.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty float quality\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n",
      "out.obj", "OBJ cannot hold PLY property vertex.quality");
}

TEST(CliInfoTest, counts_and_bounding_box) {
  TempDir dir;
  write_text(dir / "cube.obj", kCube);
  const auto r = run_cli("info " + q(dir / "cube.obj"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("vertices: 8\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bounding box: [-1, -1, -1] .. [1, 1, 1]\n"), std::string::npos) << r.out;
}

// Bad input that used to pass (issue 9): random bytes named .obj, a mesh without vertices, and
// bytes that are not printable UTF-8 in names and in messages.
const char* const kTwistRig = R"({"deformers": [{"type": "twist", "axis": "z", "rate": 0.5}]})";

TEST(CliBadInputTest, random_bytes_are_not_an_obj) {
  TempDir dir;
  std::mt19937 rng(9);
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(rng() & 0xff);
  const std::size_t nul = garbage.find('\0');
  ASSERT_NE(nul, std::string::npos);
  const auto line =
      1 + std::count(garbage.begin(), garbage.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
  write_text(dir / "garbage.obj", garbage);
  write_text(dir / "rig.json", kTwistRig);
  const auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "garbage.obj") + " " +
                         q(dir / "out.obj"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (dir / "garbage.obj").string() + ":" + std::to_string(line) +
                       ": NUL byte: not a text OBJ\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out.obj"));
  EXPECT_EQ(read_text(dir / "garbage.obj"), garbage);
}

TEST(CliBadInputTest, a_mesh_without_vertices_warns) {
  TempDir dir;
  write_text(dir / "empty.obj", "# nothing here\n");
  write_text(dir / "rig.json", kTwistRig);
  const std::string warning =
      "warpkit: warning: " + (dir / "empty.obj").string() + ": the mesh has no vertices\n";
  const std::string deform =
      "deform " + q(dir / "rig.json") + " " + q(dir / "empty.obj") + " " + q(dir / "out.obj");
  auto r = run_cli(deform);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.err, warning);
  EXPECT_EQ(read_text(dir / "out.obj"), "# nothing here\n");
  r = run_cli("info " + q(dir / "empty.obj"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.err, warning);
  EXPECT_NE(r.out.find("vertices: 0\n"), std::string::npos) << r.out;
  for (const std::string& args : {"-q " + deform, "-q info " + q(dir / "empty.obj")}) {
    r = run_cli(args);
    EXPECT_EQ(r.exit_code, 0) << args;
    EXPECT_EQ(r.err, "") << args;
  }
}

TEST(CliBadInputTest, names_that_are_not_utf8_are_escaped) {
  TempDir dir;
  // A PLY property named "qu\xf6lity" (Latin-1): kept as other data, named escaped.
  write_text(
      dir / "q.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty float qu\xf6lity\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n");
  auto r = run_cli("info " + q(dir / "q.ply"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\nother data: PLY property vertex.qu\\xf6lity\n"), std::string::npos)
      << r.out;
  write_text(dir / "rig.json", R"({"deformers": []})");
  r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "q.ply") + " " + q(dir / "q.stl"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (dir / "q.stl").string() +
                       ": STL cannot hold PLY property vertex.qu\\xf6lity of " +
                       (dir / "q.ply").string() + "; write .ply\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "q.stl"));
  // A token that is not UTF-8, with a control character, in a parse error: one line.
  write_text(dir / "bad.obj", "v 0 0 0\nv 1 \xf6\x1b[2J 0\n");
  r = run_cli("info " + q(dir / "bad.obj"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (dir / "bad.obj").string() + ":2: expected a number, got \"\\xf6\\x1b[2J\"\n");
}

// `warpkit bench`: the fields, their order and their relations (no assertion on how long anything
// took).
TEST(CliBenchTest, prints_the_documented_fields_and_their_relations) {
  TempDir dir;
  write_text(dir / "cube.obj", kCube);
  write_text(dir / "twist.json", kTwistRig);
  write_text(dir / "wire.json",
             R"({"deformers": [{"type": "wires", "wires": [{"radius": 1,
                 "reference": {"type": "polyline", "points": [[-1, 0, 0], [1, 0, 0]]},
                 "deformed": {"type": "polyline", "points": [[-1, 0, 0.5], [1, 0, 0.5]]}}]}]})");
  const auto bench = [&](const std::string& rig, int repeat) {
    const auto r = run_cli("bench " + q(dir / rig) + " " + q(dir / "cube.obj") + " --repeat " +
                           std::to_string(repeat));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.back(), '\n');
    return nlohmann::ordered_json::parse(r.out);
  };
  for (const char* rig : {"twist.json", "wire.json"}) {
    const nlohmann::ordered_json j = bench(rig, 3);
    std::vector<std::string> keys;
    for (const auto& item : j.items()) keys.push_back(item.key());
    EXPECT_EQ(keys,
              (std::vector<std::string>{"vertices", "repeat", "bind_ms", "deform_ms", "median_ms"}))
        << rig;
    EXPECT_EQ(j["vertices"].get<int>(), 8) << rig;
    EXPECT_EQ(j["repeat"].get<int>(), 3) << rig;
  }
  // One repeat: each median is that repeat's time, and the total their sum (printed exactly).
  const nlohmann::ordered_json wire = bench("wire.json", 1);
  EXPECT_EQ(wire["median_ms"].get<double>(),
            wire["bind_ms"].get<double>() + wire["deform_ms"].get<double>());
  // Two repeats: the median of two is their mean, so the same holds up to the rounding of the sums.
  constexpr double kRounding = 8 * std::numeric_limits<double>::epsilon();
  const nlohmann::ordered_json two = bench("wire.json", 2);
  EXPECT_NEAR(two["median_ms"].get<double>(),
              two["bind_ms"].get<double>() + two["deform_ms"].get<double>(),
              kRounding * two["median_ms"].get<double>());
}

// `warpkit bench --float32 [--simd T]`: the fields, the precision, the instruction set asked for
// (or the best one the library reports), and bind_ms 0 with the median equal to deform_ms.
TEST(CliBenchTest, float32_reports_its_precision_and_instruction_set) {
  TempDir dir;
  write_text(dir / "cube.obj", kCube);
  write_text(dir / "twist.json", kTwistRig);
  for (const std::string& simd : {std::string(), std::string("scalar"), simd_targets().front()}) {
    const auto r = run_cli("bench " + q(dir / "twist.json") + " " + q(dir / "cube.obj") + " --repeat 3 --float32" +
                           (simd.empty() ? "" : " --simd " + simd));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(r.out);
    std::vector<std::string> keys;
    for (const auto& item : j.items()) keys.push_back(item.key());
    EXPECT_EQ(keys, (std::vector<std::string>{"vertices", "repeat", "precision", "simd", "bind_ms", "deform_ms",
                                              "median_ms"}));
    EXPECT_EQ(j["vertices"].get<int>(), 8);
    EXPECT_EQ(j["precision"].get<std::string>(), "float32");
    EXPECT_EQ(j["simd"].get<std::string>(), simd.empty() ? simd_targets().front() : simd);
    EXPECT_EQ(j["bind_ms"].get<double>(), 0.0);
    EXPECT_EQ(j["median_ms"].get<double>(), j["deform_ms"].get<double>());
  }
  const auto bad = run_cli("bench " + q(dir / "twist.json") + " " + q(dir / "cube.obj") + " --simd AVX9000");
  EXPECT_NE(bad.exit_code, 0);
}

}  // namespace
}  // namespace warpkit
