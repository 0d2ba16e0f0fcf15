// `warpkit animate` (docs/animation.md): every frame file is byte for byte what `warpkit deform`
// writes with the static rig at that frame's time (AnimatedRig::at, written out by
// serialize_rig); --jobs gives the same files; Ctrl-C leaves only complete frames.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/cli.h"
#include "warpkit/io/animation.h"
#include "warpkit/io/rig.h"

namespace warpkit {
namespace {

using test::q;
using test::read_text;
using test::run_cli;
using test::TempDir;
using test::write_text;

/// A 21 × 21 grid of quads in z = 0 with per-vertex normals (OBJ v/vn).
std::string grid_obj() {
  std::string s;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j)
      s += "v " + std::to_string(i * 0.1 - 1) + " " + std::to_string(j * 0.1 - 1) + " 0\nvn 0 0 1\n";
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      const int a = i * 21 + j + 1, b = a + 21;
      s += "f " + std::to_string(a) + "//" + std::to_string(a) + " " + std::to_string(b) + "//" +
           std::to_string(b) + " " + std::to_string(b + 1) + "//" + std::to_string(b + 1) + " " +
           std::to_string(a + 1) + "//" + std::to_string(a + 1) + "\n";
    }
  return s;
}

/// A twist winding up and a wire pulled up over the frames (the twist changes the wire
/// stage's input, so that stage rebinds; the wire's curve moving rebinds nothing).
const char* kRig = R"({"deformers": [
  {"type": "twist", "axis": "x", "rate": {"keys": [[0, 0], [0.25, 0.4]], "interp": "smooth"}},
  {"type": "wires", "wires": [{"radius": 0.6,
    "reference": {"type": "polyline", "points": [[-1, 0, 0], [1, 0, 0]]},
    "deformed": {"type": "polyline", "points": [[-1, 0, 0],
      {"keys": [[0, [1, 0, 0]], [0.25, [1, 0, 0.5]]]}]}}]}]})";

std::size_t files_in(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

/// `warpkit deform` of the static rig at frame / fps, written out as a rig file.
std::string deform_static(const TempDir& dir, long long frame, double fps, const std::string& ext) {
  const AnimatedRig rig = read_animated_rig((dir / "rig.json").string());
  const std::string name = "static_" + std::to_string(frame);
  write_text(dir / (name + ".json"), serialize_rig(rig.at(static_cast<double>(frame) / fps)));
  const auto r = run_cli("deform " + q(dir / (name + ".json")) + " " + q(dir / "grid.obj") + " " +
                         q(dir / (name + ext)));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return read_text(dir / (name + ext));
}

TEST(CliAnimateTest, each_frame_is_warpkit_deform_of_the_static_rig_at_its_time) {
  TempDir dir;
  write_text(dir / "grid.obj", grid_obj());
  write_text(dir / "rig.json", kRig);
  std::filesystem::create_directory(dir / "out");
  const auto r = run_cli("animate " + q(dir / "rig.json") + " " + q(dir / "grid.obj") + " " +
                         q(dir / "out/f_%03d.obj") + " --frames 0:6:2 --fps 24");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(files_in(dir / "out"), 4u);
  for (long long f : {0, 2, 4, 6}) {
    char name[32];
    std::snprintf(name, sizeof name, "out/f_%03lld.obj", f);
    EXPECT_EQ(read_text(dir / name), deform_static(dir, f, 24, ".obj")) << "frame " << f;
  }
  EXPECT_NE(read_text(dir / "out/f_000.obj"), read_text(dir / "out/f_006.obj"));
}

TEST(CliAnimateTest, jobs_write_the_same_frames_in_another_format) {
  TempDir dir;
  write_text(dir / "grid.obj", grid_obj());
  write_text(dir / "rig.json", kRig);
  const auto one = run_cli("animate " + q(dir / "rig.json") + " " + q(dir / "grid.obj") + " " +
                           q(dir / "a_%d.ply") + " --frames 3:8 --fps 30");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto three = run_cli("animate " + q(dir / "rig.json") + " " + q(dir / "grid.obj") + " " +
                             q(dir / "b_%d.ply") + " --frames 3:8 --fps 30 --jobs 3");
  ASSERT_EQ(three.exit_code, 0) << three.err;
  for (int f = 3; f <= 8; ++f) {
    EXPECT_EQ(read_text(dir / ("a_" + std::to_string(f) + ".ply")),
              read_text(dir / ("b_" + std::to_string(f) + ".ply")))
        << "frame " << f;
  }
  EXPECT_EQ(read_text(dir / "a_5.ply"), deform_static(dir, 5, 30, ".ply"));
}

TEST(CliAnimateTest, interrupted_after_a_frame_leaves_only_complete_frames) {
  TempDir dir;
  write_text(dir / "grid.obj", grid_obj());
  write_text(dir / "rig.json", kRig);
  std::filesystem::create_directory(dir / "out");
  const auto r = run_cli("animate " + q(dir / "rig.json") + " " + q(dir / "grid.obj") + " " +
                             q(dir / "out/f_%02d.obj") + " --frames 0:5",
                         "WARPKIT_TEST_INTERRUPT_AT=frames");
  EXPECT_EQ(r.exit_code, 130);
  EXPECT_EQ(r.err, "warpkit: interrupted\n");
  // The hook raises SIGINT when the first frame is reported done: that frame, complete, and no
  // temporary file of the next.
  EXPECT_EQ(files_in(dir / "out"), 1u);
  EXPECT_EQ(read_text(dir / "out/f_00.obj"), deform_static(dir, 0, 24, ".obj"));
}

TEST(CliAnimateTest, usage_errors_name_the_option_or_file) {
  TempDir dir;
  write_text(dir / "grid.obj", grid_obj());
  write_text(dir / "rig.json", kRig);
  const std::string base = "animate " + q(dir / "rig.json") + " " + q(dir / "grid.obj") + " ";
  auto r = run_cli(base + q(dir / "out.obj") + " --frames 0:3");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (dir / "out.obj").string() +
                       ": OUT must hold a frame number (out/frame_%04d.obj) or end in .glb or "
                       ".gltf\n");
  r = run_cli(base + q(dir / "f_%d.obj") + " --frames 3:0");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "--frames: END is before START (expected START:END[:STEP], whole numbers, "
                   "e.g. 1:48 or 0:96:2), got \"3:0\"\n");
  r = run_cli(base + q(dir / "f_%d.xyz") + " --frames 0:1");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (dir / "f_0.xyz").string() +
                       ": unknown mesh format (the name must end in .obj, .ply, .stl, .off, "
                       ".gltf or .glb)\n");
  EXPECT_EQ(files_in(dir.path()), 2u);  // nothing written
}

}  // namespace
}  // namespace warpkit
