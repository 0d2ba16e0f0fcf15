#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/cli.h"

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
    "v 1 1 1\nv -1 1 1\nvt 0 0\nvn 0 0 -1\ng cube\nusemtl red\nf 1/1/1 4/1/1 3/1/1 2/1/1\nf 5 6 7 8\n"
    "f 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

using test::q;

TEST(CliDeformTest, empty_rig_returns_the_file_byte_for_byte) {
  TempDir dir;
  write_text(dir / "cube.obj", kCube);
  write_text(dir / "rig.json", R"({"deformers": []})");
  const auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "cube.obj") + " " + q(dir / "out.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(read_text(dir / "out.obj"), kCube);
}

TEST(CliDeformTest, twist_moves_vertices_and_keeps_everything_else) {
  TempDir dir;
  write_text(dir / "cube.obj", kCube);
  write_text(dir / "rig.json", R"({"deformers": [{"type": "twist", "axis": "z", "rate": 0.5}]})");
  const auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "cube.obj") + " " + q(dir / "out.obj"));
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
  const auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "cube.obj") + " " + q(dir / "out.obj"));
  EXPECT_EQ(r.exit_code, 1);
  std::string expected = GetParam().error;
  for (std::size_t at; (at = expected.find("DIR")) != std::string::npos;) expected.replace(at, 3, dir.path().string());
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
               "DIR/rig.json: deformers[0]: taper scale 1 + k*a is negative (the taper would turn the object "
               "inside out) at 4 of 8 vertices of DIR/cube.obj (first: vertex 5)"},
        BadRun{"{", "DIR/rig.json:1: invalid JSON: syntax error while parsing object key - unexpected "
                    "end of input; expected string literal"}));

TEST(CliDeformTest, bend_fold_warns_and_still_writes) {
  TempDir dir;
  write_text(dir / "cube.obj", kCube);
  write_text(dir / "rig.json", R"({"deformers": [{"type": "bend", "axis": "z", "toward": "x", "rate": 1}]})");
  const auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "cube.obj") + " " + q(dir / "out.obj"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.err, "warpkit: warning: " + (dir / "rig.json").string() +
                       ": deformers[0]: bend folds the object where k*z >= 1 (points beyond the centre of "
                       "curvature) at 4 of 8 vertices of " + (dir / "cube.obj").string() + " (first: vertex 2)\n");
  EXPECT_TRUE(std::filesystem::exists(dir / "out.obj"));
  const auto quiet = run_cli("--quiet deform " + q(dir / "rig.json") + " " + q(dir / "cube.obj") + " " + q(dir / "out2.obj"));
  EXPECT_EQ(quiet.err, "");
}

TEST(CliDeformTest, refuses_to_overwrite_its_input) {
  TempDir dir;
  write_text(dir / "cube.obj", kCube);
  write_text(dir / "rig.json", R"({"deformers": [{"type": "twist", "axis": "z", "rate": 0.5}]})");
  const auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "cube.obj") + " " + q(dir / "cube.obj"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (dir / "cube.obj").string() + ": is also an input (" + (dir / "cube.obj").string() +
                       "); warpkit never overwrites its inputs, write to another file\n");
  EXPECT_EQ(read_text(dir / "cube.obj"), kCube);
}

TEST(CliDeformTest, refused_conversion_keeps_previous_output) {
  TempDir dir;
  write_text(dir / "cube.obj", kCube);
  write_text(dir / "rig.json", R"({"deformers": []})");
  write_text(dir / "out.stl", "previous");
  // OBJ groups, materials and UVs cannot go to STL: a clear error, and the old out.stl stays.
  const auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "cube.obj") + " " + q(dir / "out.stl"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("STL cannot hold"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(dir / "out.stl"), "previous");
}

TEST(CliInfoTest, counts_and_bounding_box) {
  TempDir dir;
  write_text(dir / "cube.obj", kCube);
  const auto r = run_cli("info " + q(dir / "cube.obj"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("vertices: 8\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bounding box: [-1, -1, -1] .. [1, 1, 1]\n"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace warpkit
