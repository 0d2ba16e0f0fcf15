// `warpkit deform RIG IN.json OUT --mode control|exact|refit`: end to end through the executable.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/cli.h"
#include "warpkit/io/rig.h"
#include "warpkit/io/surface_file.h"
#include "warpkit/surfaces/deform_surface.h"

namespace warpkit {
namespace {

using test::read_text;
using test::run_cli;
using test::TempDir;
using test::write_text;

using test::q;

/// A 4×4 bicubic patch in the x-z plane (one Bézier patch as a B-spline) and a rational Bézier.
const char* kSurfaces = R"({"surfaces": [
  {"type": "bspline_surface", "size": [4, 4], "degree": [3, 3], "points": [
    [-1, 0, -1], [-1, 0.1, -0.3], [-1, 0, 0.3], [-1, 0, 1],
    [-0.3, 0, -1], [-0.3, 0.2, -0.3], [-0.3, 0, 0.3], [-0.3, 0, 1],
    [0.3, 0, -1], [0.3, 0, -0.3], [0.3, -0.2, 0.3], [0.3, 0, 1],
    [1, 0, -1], [1, 0, -0.3], [1, 0, 0.3], [1, 0.1, 1]]},
  {"type": "bezier_surface", "size": [2, 3], "points": [[0,0,0],[0,1,0],[0,2,0],[1,0,0],[1,1,1],[1,2,0]],
   "weights": [1, 1, 1, 1, 2, 1]}]})";

const char* kBend = R"({"deformers": [{"type": "bend", "axis": "z", "toward": "x", "rate": 0.8}]})";

struct Files {
  TempDir dir;
  Files() {
    write_text(dir / "surf.json", kSurfaces);
    write_text(dir / "rig.json", kBend);
  }
  std::string args(const std::string& out, const std::string& options) const {
    return "deform " + q(dir / "rig.json") + " " + q(dir / "surf.json") + " " + q(dir / out) + " " +
           options;
  }
};

std::size_t count_lines_starting(const std::string& text, const std::string& prefix) {
  std::size_t n = 0;
  for (std::size_t at = 0; (at = text.find("\n" + prefix, at)) != std::string::npos; ++at) ++n;
  return n + (text.rfind(prefix, 0) == 0);
}

TEST(CliSurfaceTest, control_writes_the_library_result) {
  Files f;
  const auto r = run_cli(f.args("out.json", "--mode control"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out, "");
  const Rig rig = read_rig((f.dir / "rig.json").string());
  std::vector<Surface> expected;
  for (const Surface& s : read_surfaces((f.dir / "surf.json").string())) {
    SurfaceDeformOptions o;
    o.mode = SurfaceMode::control;
    expected.push_back(*deform_surface(s, rig, o).surface);
  }
  EXPECT_EQ(read_text(f.dir / "out.json"), serialize_surfaces(expected));
}

TEST(CliSurfaceTest, exact_writes_the_warped_tessellation_with_uvs) {
  Files f;
  const auto r = run_cli(f.args("out.obj", "--mode exact --tessellate 4"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string obj = read_text(f.dir / "out.obj");
  // Surface 0: one patch, 5×5 vertices; surface 1: one patch, 5×5 vertices.
  EXPECT_EQ(count_lines_starting(obj, "v "), 50u);
  EXPECT_EQ(count_lines_starting(obj, "vt "), 50u);
  EXPECT_EQ(count_lines_starting(obj, "vn "), 50u);
  EXPECT_EQ(count_lines_starting(obj, "f "), 64u);
}

TEST(CliSurfaceTest, refit_to_json_with_stats) {
  Files f;
  const auto r = run_cli(f.args("out.json", "--mode refit --tolerance 1e-4 --stats"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("mode: refit\nsurfaces: 2\ncontrol points: 22 -> ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\ntolerance: 0.0001, met\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("max deviation: "), std::string::npos) << r.out;
  EXPECT_EQ(read_surfaces((f.dir / "out.json").string()).size(), 2u);
}

TEST(CliSurfaceTest, default_mode_follows_the_output) {
  Files f;
  const auto mesh = run_cli(f.args("out.ply", "--stats"));
  ASSERT_EQ(mesh.exit_code, 0) << mesh.err;
  EXPECT_EQ(mesh.out.rfind("mode: exact\n", 0), 0u) << mesh.out;
  const auto surf = run_cli(f.args("out.json", "--stats"));
  ASSERT_EQ(surf.exit_code, 0) << surf.err;
  EXPECT_EQ(surf.out.rfind("mode: refit\n", 0), 0u) << surf.out;
  const auto control_mesh = run_cli(f.args("c.obj", "--mode control --tessellate 2"));
  ASSERT_EQ(control_mesh.exit_code, 0) << control_mesh.err;
  EXPECT_EQ(count_lines_starting(read_text(f.dir / "c.obj"), "v "), 18u);
}

TEST(CliSurfaceTest, refit_at_the_cap_warns_and_still_writes) {
  Files f;
  const auto r = run_cli(f.args("out.json", "--mode refit --tolerance 1e-9 --max-control-points 30 --stats"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string prefix = "warpkit: warning: refit of " + (f.dir / "surf.json").string() +
                             " surfaces[0] stopped at 25 control points (the cap) with deviation ";
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << r.err;
  EXPECT_NE(r.out.find("\ntolerance: 1e-09, not met (control-point cap)\n"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(f.dir / "out.json"));
}

TEST(CliSurfaceTest, every_mesh_format_is_written) {
  Files f;
  for (const char* out : {"out.obj", "out.ply", "out.off", "out.stl"}) {
    const auto r = run_cli(f.args(out, "--mode exact --tessellate 2"));
    EXPECT_EQ(r.exit_code, 0) << out << ": " << r.err;
    EXPECT_TRUE(std::filesystem::exists(f.dir / out)) << out;
  }
  EXPECT_NE(read_text(f.dir / "out.ply").find("property double u\n"), std::string::npos);
  EXPECT_EQ(read_text(f.dir / "out.off").rfind("NOFF\n", 0), 0u);
}

struct BadSurfaceRun {
  const char* options;
  const char* surfaces;  ///< nullptr: the good file
  const char* out;
  int exit_code;
  const char* error;  ///< the first line of stderr, DIR standing for the temp directory
};

class CliSurfaceErrorTest : public ::testing::TestWithParam<BadSurfaceRun> {};

TEST_P(CliSurfaceErrorTest, exit_code_message_and_no_output_file) {
  Files f;
  if (GetParam().surfaces) write_text(f.dir / "surf.json", GetParam().surfaces);
  const auto r = run_cli(f.args(GetParam().out, GetParam().options));
  EXPECT_EQ(r.exit_code, GetParam().exit_code);
  std::string expected = GetParam().error;
  for (std::size_t at; (at = expected.find("DIR")) != std::string::npos;)
    expected.replace(at, 3, f.dir.path().string());
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')), expected);
  EXPECT_FALSE(std::filesystem::exists(f.dir / GetParam().out));
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, CliSurfaceErrorTest,
    ::testing::Values(
        BadSurfaceRun{"--mode exact", nullptr, "out.json", 2,
                      "--mode: exact makes a triangle mesh, not a surface: give a mesh OUT (.obj "
                      ".ply .stl .off), "
                      "or --mode control or refit for DIR/out.json"},
        BadSurfaceRun{"--mode control --tolerance 0.1", nullptr, "out.json", 2,
                      "--tolerance: applies only to --mode refit"},
        BadSurfaceRun{"--mode exact --max-control-points 10", nullptr, "out.obj", 2,
                      "--max-control-points: applies only to --mode refit"},
        BadSurfaceRun{"--mode spline", nullptr, "out.json", 2,
                      "--mode: spline not in {control,exact,refit}"},
        BadSurfaceRun{"", R"({"surfaces": []})", "out.json", 1,
                      "DIR/surf.json: surfaces: needs at least one surface"},
        BadSurfaceRun{
            "",
            R"({"surfaces": [{"type": "bezier_surface", "size": [2, 2], "points": [[0,0,0]]}]})",
            "out.obj", 1,
            "DIR/surf.json: surfaces[0].points: expected 4 points (size 2 x 2), got 1"},
        BadSurfaceRun{
            "--mode control", nullptr, "out.xyz", 1,
            "DIR/out.xyz: unknown mesh format (the name must end in .obj, .ply, .stl, .off, .gltf or .glb)"}));

TEST(CliSurfaceTest, taper_undefined_on_the_surface_is_an_error) {
  Files f;
  write_text(f.dir / "rig.json", R"({"deformers": [{"type": "taper", "axis": "z", "rate": -2}]})");
  for (const char* mode : {"control", "refit"}) {
    const auto r = run_cli(f.args("out.json", std::string("--mode ") + mode));
    EXPECT_EQ(r.exit_code, 1);
    const std::string what =
        std::string(mode) == "control" ? "4 of 16 control points" : "1040 of 4225 surface samples";
    EXPECT_EQ(r.err, (f.dir / "rig.json").string() +
                         ": deformers[0]: taper scale 1 + k*a is negative (the taper would turn "
                         "the object inside "
                         "out) at " +
                         what + " of " + (f.dir / "surf.json").string() + " surfaces[0]\n");
    EXPECT_FALSE(std::filesystem::exists(f.dir / "out.json"));
  }
}

TEST(CliSurfaceTest, surface_options_are_refused_for_meshes) {
  TempDir dir;
  write_text(dir / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write_text(dir / "rig.json", R"({"deformers": []})");
  for (const char* option : {"--mode exact", "--tessellate 4"}) {
    const auto r = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "tri.obj") + " " +
                           q(dir / "out.obj") + " " + option);
    EXPECT_EQ(r.exit_code, 2) << option;
    EXPECT_NE(r.err.find("applies only to surface files (IN ending in .json)"), std::string::npos)
        << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.obj"));
  }
}

}  // namespace
}  // namespace warpkit
