// Ctrl-C (SIGINT) during a command: exit 130, "warpkit: interrupted", OUT as it was, no temporary
// file left (issue 9 §7). WARPKIT_TEST_INTERRUPT_AT raises the signal from inside the named
// stage (apps/warpkit/interrupt.h), so the test needs no timing.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/cli.h"

namespace warpkit {
namespace {

using test::q;
using test::read_text;
using test::run_cli;
using test::TempDir;
using test::write_text;

/// A grid of 200 × 200 vertices (more than one block of the bind loop reports progress for).
std::string big_obj() {
  std::string s;
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j)
      s += "v " + std::to_string(i * 0.01 - 1) + " " + std::to_string(j * 0.01 - 1) + " 0\n";
  return s;
}

const char* kWireRig = R"({"deformers": [{"type": "wires", "wires": [{"radius": 0.5,
  "reference": {"type": "polyline", "points": [[-1, 0, 0], [1, 0, 0]]},
  "deformed": {"type": "polyline", "points": [[-1, 0, 0.3], [1, 0, 0.3]]}}]}]})";

std::size_t files_in(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(CliInterruptTest, deform_interrupted_while_binding_exits_130_and_leaves_out_as_it_was) {
  TempDir dir;
  write_text(dir / "grid.obj", big_obj());
  write_text(dir / "rig.json", kWireRig);
  write_text(dir / "out.obj", "old contents\n");
  const auto r = run_cli(
      "deform " + q(dir / "rig.json") + " " + q(dir / "grid.obj") + " " + q(dir / "out.obj"),
      "WARPKIT_TEST_INTERRUPT_AT=binding");
  EXPECT_EQ(r.exit_code, 130);
  EXPECT_EQ(r.err, "warpkit: interrupted\n");
  EXPECT_EQ(read_text(dir / "out.obj"), "old contents\n");
  EXPECT_EQ(files_in(dir.path()), 3u);  // no temporary file beside OUT
  // Without the interrupt the same command succeeds (the hook is what stopped it).
  const auto ok = run_cli("deform " + q(dir / "rig.json") + " " + q(dir / "grid.obj") + " " +
                          q(dir / "out.obj"));
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(read_text(dir / "out.obj"), "old contents\n");
}

TEST(CliInterruptTest, polygonize_interrupted_while_sampling_writes_nothing) {
  TempDir dir;
  write_text(dir / "rig.json", R"({"deformers": [{"type": "twist", "axis": "z", "rate": 0.5}]})");
  write_text(dir / "scene.json",
             R"({"field": {"type": "sphere", "center": [0, 0, 0], "radius": 1}})");
  const auto r = run_cli("polygonize " + q(dir / "rig.json") + " " + q(dir / "scene.json") + " " +
                             q(dir / "out.obj") + " --resolution 48",
                         "WARPKIT_TEST_INTERRUPT_AT=sampling");
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.obj"));
  EXPECT_EQ(files_in(dir.path()), 2u);
}

}  // namespace
}  // namespace warpkit
