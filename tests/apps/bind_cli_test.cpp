// `warpkit bind` and `--binding` (docs/binding-format.md): deform and animate through a stored
// binding write byte for byte the files they write without one; a stale or corrupt binding is
// exit 1 with one line naming the file, the stage and the hash, and OUT untouched.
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

/// An n × n grid of quads in z = 0 with per-vertex normals (OBJ v/vn).
std::string grid_obj(int n = 21) {
  std::string s;
  const double h = 2.0 / (n - 1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      s += "v " + std::to_string(i * h - 1) + " " + std::to_string(j * h - 1) + " 0\nvn 0 0 1\n";
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const std::string a = std::to_string(i * n + j + 1), b = std::to_string(i * n + j + 1 + n),
                        c = std::to_string(i * n + j + 2 + n), d = std::to_string(i * n + j + 2);
      s +=
          "f " + a + "//" + a + " " + b + "//" + b + " " + c + "//" + c + " " + d + "//" + d + "\n";
    }
  return s;
}

/// A twist, then a wire whose deformed end is pulled up over the frames (W animated, R fixed).
const char* kRig = R"({"deformers": [
  {"type": "twist", "axis": "x", "rate": 0.2},
  {"type": "wires", "name": "pull", "wires": [{"radius": 0.6,
    "reference": {"type": "polyline", "points": [[-1, 0, 0], [1, 0, 0]]},
    "deformed": {"type": "polyline", "points": [[-1, 0, 0],
      {"keys": [[0, [1, 0, 0.2]], [1, [1, 0, 0.8]]]}]}}]}]})";

/// The static rig of kRig at time 0 (what `warpkit deform` reads).
const char* kStatic = R"({"deformers": [
  {"type": "twist", "axis": "x", "rate": 0.2},
  {"type": "wires", "name": "pull", "wires": [{"radius": 0.6,
    "reference": {"type": "polyline", "points": [[-1, 0, 0], [1, 0, 0]]},
    "deformed": {"type": "polyline", "points": [[-1, 0, 0], [1, 0, 0.2]]}}]}]})";

struct Files {
  TempDir dir;
  Files() {
    write_text(dir / "grid.obj", grid_obj());
    write_text(dir / "rig.json", kStatic);
    write_text(dir / "anim.json", kRig);
  }
  std::string operator()(const std::string& name) const { return q(dir / name); }
};

TEST(CliBindTest, deform_with_binding_writes_what_deform_without_writes) {
  const Files f;
  auto r = run_cli("bind " + f("rig.json") + " " + f("grid.obj") + " " + f("b.wkb"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(read_text(f.dir / "b.wkb").substr(0, 8), std::string("WKBIND\r\n"));
  r = run_cli("deform " + f("rig.json") + " " + f("grid.obj") + " " + f("plain.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("deform " + f("rig.json") + " " + f("grid.obj") + " " + f("reused.obj") +
              " --binding " + f("b.wkb"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(f.dir / "reused.obj"), read_text(f.dir / "plain.obj"));
  EXPECT_NE(read_text(f.dir / "plain.obj"), read_text(f.dir / "grid.obj"));
}

TEST(CliBindTest, animate_with_binding_writes_the_frames_animate_without_writes) {
  const Files f;
  auto r = run_cli("bind " + f("anim.json") + " " + f("grid.obj") + " " + f("b.wkb"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("animate " + f("anim.json") + " " + f("grid.obj") + " " + f("a_%d.obj") +
              " --frames 0:24:8");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("animate " + f("anim.json") + " " + f("grid.obj") + " " + f("b_%d.obj") +
              " --frames 0:24:8 --jobs 2 --binding " + f("b.wkb"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int frame : {0, 8, 16, 24})
    EXPECT_EQ(read_text(f.dir / ("b_" + std::to_string(frame) + ".obj")),
              read_text(f.dir / ("a_" + std::to_string(frame) + ".obj")))
        << "frame " << frame;
  EXPECT_NE(read_text(f.dir / "a_0.obj"), read_text(f.dir / "a_24.obj"));
}

TEST(CliBindTest, a_stale_binding_is_one_line_exit_1_and_out_untouched) {
  const Files f;
  ASSERT_EQ(run_cli("bind " + f("rig.json") + " " + f("grid.obj") + " " + f("b.wkb")).exit_code, 0);
  write_text(f.dir / "out.obj", "old\n");
  const std::string b = (f.dir / "b.wkb").string();
  // Another mesh.
  write_text(f.dir / "small.obj", grid_obj(5));
  auto r = run_cli("deform " + f("rig.json") + " " + f("small.obj") + " " + f("out.obj") +
                   " --binding " + f("b.wkb"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, b + ": the binding was made for a mesh of 441 points, this one has 25 "
                       "(another mesh)\n");
  // Another reference set.
  std::string rig = kStatic;
  rig.replace(rig.find("[1, 0, 0]]"), 10, "[1, 0.1, 0]]");
  write_text(f.dir / "moved_r.json", rig);
  r = run_cli("deform " + f("moved_r.json") + " " + f("grid.obj") + " " + f("out.obj") +
              " --binding " + f("b.wkb"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, b + ": deformers[1]: the wires stage \"pull\": bind fingerprint differs: its "
                       "bind-time parameters (reference set, radius, falloff, mode, ...) are not "
                       "the ones it was bound with; bind again (warpkit bind)\n");
  // The twist before the wire turned: the wire's input differs.
  rig = kStatic;
  rig.replace(rig.find("0.2}"), 4, "0.25}");
  write_text(f.dir / "turned.json", rig);
  r = run_cli("deform " + f("turned.json") + " " + f("grid.obj") + " " + f("out.obj") +
              " --binding " + f("b.wkb"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, b + ": deformers[1]: the wires stage \"pull\": input points hash differs: its "
                       "input (the output of the stages before it) is not the one it was bound "
                       "on; bind again (warpkit bind)\n");
  // A corrupt file.
  std::string bytes = read_text(f.dir / "b.wkb");
  bytes[bytes.size() / 2] ^= 0x40;
  write_text(f.dir / "bad.wkb", bytes);
  r = run_cli("deform " + f("rig.json") + " " + f("grid.obj") + " " + f("out.obj") + " --binding " +
              f("bad.wkb"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (f.dir / "bad.wkb").string() +
                       ": byte 24: checksum mismatch: the file is corrupt (changed after "
                       "`warpkit bind` wrote it)\n");
  // Not a binding file.
  r = run_cli("deform " + f("rig.json") + " " + f("grid.obj") + " " + f("out.obj") + " --binding " +
              f("grid.obj"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (f.dir / "grid.obj").string() +
                       ": byte 0: not a warpkit binding file (wrong magic; written by `warpkit "
                       "bind`)\n");
  EXPECT_EQ(read_text(f.dir / "out.obj"), "old\n");
}

TEST(CliBindTest, animate_refuses_a_binding_whose_bind_time_fields_are_animated) {
  const Files f;
  std::string rig = kRig;
  rig.replace(rig.find("\"radius\": 0.6"), 13, R"("radius": {"keys": [[0, 0.6], [1, 0.7]]})");
  write_text(f.dir / "radius.json", rig);
  ASSERT_EQ(run_cli("bind " + f("radius.json") + " " + f("grid.obj") + " " + f("b.wkb")).exit_code,
            0);
  const auto r = run_cli("animate " + f("radius.json") + " " + f("grid.obj") + " " +
                         f("out_%d.obj") + " --frames 0:24:12 --binding " + f("b.wkb"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (f.dir / "b.wkb").string() +
                       ": deformers[1]: the wires stage \"pull\": bind fingerprint differs: its "
                       "bind-time parameters (reference set, radius, falloff, mode, ...) are not "
                       "the ones it was bound with; bind again (warpkit bind) (at frame 12)\n");
  EXPECT_FALSE(std::filesystem::exists(f.dir / "out_0.obj"));  // nothing written
  // bind --time binds the rig as it is at that time: frame 24 alone reuses it.
  ASSERT_EQ(
      run_cli("bind " + f("radius.json") + " " + f("grid.obj") + " " + f("b1.wkb") + " --time 1")
          .exit_code,
      0);
  EXPECT_EQ(run_cli("animate " + f("radius.json") + " " + f("grid.obj") + " " + f("out_%d.obj") +
                    " --frames 24:24 --binding " + f("b1.wkb"))
                .exit_code,
            0);
}

TEST(CliBindTest, animate_to_gltf_with_binding_writes_the_same_file) {
  const Files f;
  ASSERT_EQ(run_cli("bind " + f("anim.json") + " " + f("grid.obj") + " " + f("b.wkb")).exit_code,
            0);
  auto r = run_cli("animate " + f("anim.json") + " " + f("grid.obj") + " " + f("a.glb") +
                   " --frames 0:24:6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("animate " + f("anim.json") + " " + f("grid.obj") + " " + f("b.glb") +
              " --frames 0:24:6 --binding " + f("b.wkb"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(f.dir / "b.glb"), read_text(f.dir / "a.glb"));
}

TEST(CliBindTest, animate_with_a_stale_binding_writes_no_frame) {
  const Files f;
  ASSERT_EQ(run_cli("bind " + f("anim.json") + " " + f("grid.obj") + " " + f("b.wkb")).exit_code,
            0);
  // The twist before the wire turned further at every frame: the wire's input differs from
  // the first frame on, found as that frame is deformed.
  std::string rig = kRig;
  rig.replace(rig.find("0.2}"), 4, "0.25}");
  write_text(f.dir / "turned.json", rig);
  const auto r = run_cli("animate " + f("turned.json") + " " + f("grid.obj") + " " +
                         f("out_%d.obj") + " --frames 0:24:8 --binding " + f("b.wkb"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (f.dir / "b.wkb").string() +
                       ": deformers[1]: the wires stage \"pull\": input points hash differs: its "
                       "input (the output of the stages before it) is not the one it was bound "
                       "on; bind again (warpkit bind) (at frame 0)\n");
  for (int frame : {0, 8, 16, 24})
    EXPECT_FALSE(std::filesystem::exists(f.dir / ("out_" + std::to_string(frame) + ".obj")))
        << "frame " << frame;
}

TEST(CliBindTest, usage_errors) {
  const Files f;
  ASSERT_EQ(run_cli("bind " + f("rig.json") + " " + f("grid.obj") + " " + f("b.wkb")).exit_code, 0);
  // A stored binding is of the unrefined vertices.
  auto r = run_cli("deform " + f("rig.json") + " " + f("grid.obj") + " " + f("out.obj") +
                   " --refine 0.01 --binding " + f("b.wkb"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("--refine excludes --binding\n", 0), 0u) << r.err;
  // Surface files bind themselves.
  r = run_cli("deform " + f("rig.json") + " " + f("s.json") + " " + f("out.json") + " --binding " +
              f("b.wkb"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("--binding: applies only to mesh files\n", 0), 0u) << r.err;
  r = run_cli("bind " + f("rig.json") + " " + f("s.json") + " " + f("s.wkb"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (f.dir / "s.json").string() +
                       ": bindings on disk are for meshes (a surface file is bound by `warpkit "
                       "deform` itself)\n");
  // Never overwrite an input.
  r = run_cli("bind " + f("rig.json") + " " + f("grid.obj") + " " + f("grid.obj"));
  EXPECT_EQ(r.exit_code, 1);
  r = run_cli("deform " + f("rig.json") + " " + f("grid.obj") + " " + f("b.wkb") + " --binding " +
              f("b.wkb"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (f.dir / "b.wkb").string() + ": is also an input (" +
                       (f.dir / "b.wkb").string() +
                       "); warpkit never overwrites its inputs, write to another file\n");
  EXPECT_EQ(read_text(f.dir / "grid.obj"), grid_obj());
}

}  // namespace
}  // namespace warpkit
