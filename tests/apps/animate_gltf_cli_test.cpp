// `warpkit animate … OUT.glb|.gltf` (docs/animation.md "glTF output"): the rest mesh, one morph
// target per frame (or per K-th with --sample-every) and weights keyed 1 at each target's
// frame. Each target played (rest + delta) is the frame `warpkit animate` writes as a mesh, to
// float rounding. Files go to $WARPKIT_GLTF_OUT when set (validated by ctest gltf.validator).
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "support/cli.h"
#include "support/gltf_checks.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit {
namespace {

using test::accessor_floats;

using test::q;
using test::run_cli;
using test::TempDir;
using test::write_text;

/// rest + delta are two float roundings of values of size ≤ 2 away from the exact frame.
constexpr double kPlayed = 2 * 2 * 1.2e-7;

std::string out_path(const TempDir& temp, const std::string& name) {
  const char* dir = std::getenv("WARPKIT_GLTF_OUT");
  return ((dir && *dir) ? std::filesystem::path(dir) : temp.path()) / name;
}

tinygltf::Model load(const std::string& path, bool binary) {
  tinygltf::TinyGLTF gltf;
  tinygltf::Model m;
  std::string err, warn;
  const bool ok = binary ? gltf.LoadBinaryFromFile(&m, &err, &warn, path)
                         : gltf.LoadASCIIFromFile(&m, &err, &warn, path);
  EXPECT_TRUE(ok) << err;
  return m;
}

const char* kRig = R"({"deformers": [
  {"type": "bend", "axis": "x", "toward": "z", "rate": {"keys": [[0, 0], [0.25, 0.9]]}},
  {"type": "wires", "wires": [{"radius": 0.6,
    "reference": {"type": "polyline", "points": [[-1, 0, 0], [1, 0, 0]]},
    "deformed": {"type": "polyline", "points": [[-1, 0, 0],
      {"keys": [[0, [1, 0, 0]], [0.25, [1, 0, 0.5]]], "interp": "smooth"}]}}]}]})";

/// A 9 × 9 vertex grid, triangles, per-vertex normals.
std::string grid_obj() {
  std::string s;
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; j <= 8; ++j)
      s += "v " + std::to_string(i * 0.25 - 1) + " " + std::to_string(j * 0.25 - 1) + " 0\nvn 0 0 1\n";
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      const int a = i * 9 + j + 1, b = a + 9;
      s += "f " + std::to_string(a) + "//" + std::to_string(a) + " " + std::to_string(b) + "//" +
           std::to_string(b) + " " + std::to_string(b + 1) + "//" + std::to_string(b + 1) + "\n";
      s += "f " + std::to_string(a) + "//" + std::to_string(a) + " " + std::to_string(b + 1) +
           "//" + std::to_string(b + 1) + " " + std::to_string(a + 1) + "//" +
           std::to_string(a + 1) + "\n";
    }
  return s;
}

void check_targets(const std::string& path, bool binary, const TempDir& dir,
                   const std::vector<int>& target_frames) {
  const tinygltf::Model m = load(path, binary);
  ASSERT_EQ(m.meshes.size(), 1u);
  const tinygltf::Primitive& p = m.meshes[0].primitives.at(0);
  ASSERT_EQ(p.targets.size(), target_frames.size());
  ASSERT_EQ(m.animations.size(), 1u);
  const tinygltf::AnimationSampler& s = m.animations[0].samplers.at(0);
  EXPECT_EQ(s.interpolation, "LINEAR");
  const std::vector<float> times = accessor_floats(m, s.input), weights = accessor_floats(m, s.output);
  ASSERT_EQ(times.size(), target_frames.size());
  ASSERT_EQ(weights.size(), target_frames.size() * target_frames.size());
  const std::vector<float> rest = accessor_floats(m, p.attributes.at("POSITION"));
  // Which rest vertex each glTF vertex is: the glTF positions equal the OBJ's as floats.
  const Mesh obj = read_mesh((dir / "grid.obj").string());
  std::vector<std::size_t> vertex_of(rest.size() / 3);
  for (std::size_t i = 0; i < vertex_of.size(); ++i)
    for (std::size_t v = 0; v < obj.vertex_count(); ++v)
      if (static_cast<float>(obj.positions[3 * v]) == rest[3 * i] &&
          static_cast<float>(obj.positions[3 * v + 1]) == rest[3 * i + 1])
        vertex_of[i] = v;
  for (std::size_t k = 0; k < target_frames.size(); ++k) {
    EXPECT_FLOAT_EQ(times[k], static_cast<float>(target_frames[k] / 24.0));
    for (std::size_t j = 0; j < target_frames.size(); ++j)
      EXPECT_EQ(weights[k * target_frames.size() + j], j == k ? 1.0f : 0.0f);
    const std::string frame = (dir / ("frame_" + std::to_string(target_frames[k]) + ".obj")).string();
    const Mesh expected = read_mesh(frame);
    const std::vector<float> delta = accessor_floats(m, p.targets[k].at("POSITION"));
    for (std::size_t i = 0; i < vertex_of.size(); ++i)
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(double(rest[3 * i + c]) + double(delta[3 * i + c]),
                    expected.positions[3 * vertex_of[i] + c], kPlayed)
            << "target " << k << " vertex " << i;
  }
}

TEST(CliAnimateGltfTest, one_target_per_frame_plays_each_frame) {
  TempDir dir;
  write_text(dir / "grid.obj", grid_obj());
  write_text(dir / "rig.json", kRig);
  const std::string base = "animate " + q(dir / "rig.json") + " " + q(dir / "grid.obj") + " ";
  const auto frames = run_cli(base + q(dir / "frame_%d.obj") + " --frames 0:6");
  ASSERT_EQ(frames.exit_code, 0) << frames.err;
  const std::string glb = out_path(dir, "animate_grid.glb");
  const auto r = run_cli(base + q(glb) + " --frames 0:6 --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  check_targets(glb, true, dir, {0, 1, 2, 3, 4, 5, 6});
  const std::string gltf = out_path(dir, "animate_grid_sampled.gltf");
  const auto sampled = run_cli(base + q(gltf) + " --frames 0:6 --sample-every 4");
  ASSERT_EQ(sampled.exit_code, 0) << sampled.err;
  check_targets(gltf, false, dir, {0, 4, 6});
  // The glTF written from glTF: the same targets on the mesh read back from the .glb.
  const std::string again = out_path(dir, "animate_from_glb.glb");
  const auto from_glb = run_cli("animate " + q(dir / "rig.json") + " " + q(glb) + " " + q(again) +
                                " --frames 0:2");
  EXPECT_EQ(from_glb.exit_code, 1);  // the .glb has morph targets now: refused, naming the mesh
  EXPECT_NE(from_glb.err.find("has morph targets"), std::string::npos) << from_glb.err;
}

TEST(CliAnimateGltfTest, sample_every_needs_gltf_output) {
  TempDir dir;
  write_text(dir / "grid.obj", grid_obj());
  write_text(dir / "rig.json", kRig);
  const auto r = run_cli("animate " + q(dir / "rig.json") + " " + q(dir / "grid.obj") + " " +
                         q(dir / "f_%d.obj") + " --frames 0:2 --sample-every 2");
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace warpkit
