// `warpkit demo` and `warpkit render` through the executable (docs/rendering.md).
#if WARPKIT_HAS_RENDER
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "support/cli.h"
#include "support/rig_checks.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/rig.h"
#include "warpkit/io/scene_json.h"
#include "warpkit/mesh/mesh.h"
#include "warpkit/mesh/primitives.h"
#include "warpkit/render/image.h"

namespace warpkit {
namespace {

using test::read_text;
using test::run_cli;
using test::TempDir;
using test::write_text;

using test::q;

/// Share of pixels that differ from the background by more than a few levels: the object's
/// footprint. The background is a vertical gradient, so each pixel is compared with the left
/// pixel of its row (the demo and test objects never reach the left edge).
double object_share(const render::Image& image) {
  std::size_t differing = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      const std::uint8_t* row_background = image.pixel(0, y);
      int d = 0;
      for (int k = 0; k < 3; ++k) d += std::abs(int(p[k]) - int(row_background[k]));
      if (d > 12) ++differing;
    }
  return static_cast<double>(differing) / (static_cast<double>(image.width) * image.height);
}

// Every demo picture frames its object to fill most of the image; a tenth is a floor that only
// an empty or mis-framed picture falls under.
constexpr double kMinObjectShare = 0.10;

struct MeshItem {
  const char* name;
  const char* input;
};
const MeshItem kMeshItems[] = {{"sphere_wire", "sphere.obj"}, {"sphere_point", "sphere.obj"},
                               {"barr_twist", "bar.obj"},     {"barr_taper", "bar.obj"},
                               {"barr_bend", "bar.obj"},      {"multi_wire", "plate.obj"},
                               {"lattice_bar", "bar.obj"},    {"masked_twist", "bar.obj"},
                               {"path_helix", "bar.obj"},     {"wire_candy", "cylinder.obj"},
                               {"path_s", "tube.obj"}};

TEST(CliDemoTest, writes_every_file_and_the_rigs_reproduce_the_meshes) {
  TempDir dir;
  const std::filesystem::path out = dir / "demo";
  const auto r = run_cli("demo " + q(out) + " --size 160x120");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("warpkit deform"), std::string::npos) << r.out;

  for (const char* input : {"sphere.obj", "bar.obj", "plate.obj"})
    EXPECT_NO_THROW(read_mesh((out / input).string())) << input;
  EXPECT_NO_THROW(read_scene((out / "implicit_scene.json").string()));
  std::vector<std::string> names;
  for (const MeshItem& item : kMeshItems) names.push_back(item.name);
  names.push_back("implicit_twist");
  for (const std::string& name : names) {
    const std::string base = (out / name).string();
    EXPECT_NE(r.out.find(base + ".png"), std::string::npos) << "not listed: " << name;
    ASSERT_TRUE(std::filesystem::exists(base + ".png")) << name;
    const render::Image image = render::read_png(base + ".png");
    // sphere_wire is the headline picture: undeformed and deformed, each half 120×120.
    EXPECT_EQ(image.width, name == "sphere_wire" ? 240 : 160) << name;
    EXPECT_EQ(image.height, 120) << name;
    EXPECT_GT(object_share(image), kMinObjectShare) << name;
    const Mesh mesh = read_mesh(base + ".obj");
    EXPECT_GT(mesh.face_count(), 100u) << name;
    EXPECT_NO_THROW(read_rig(base + ".json")) << name;
    // The rig writer's contract holds for every demo rig (docs/rig-format.md).
    test::expect_round_trip(read_rig(base + ".json"), name);
  }
  // The written rig on the written input gives the written mesh, byte for byte.
  for (const MeshItem& item : kMeshItems) {
    const std::string redo = (dir / (std::string(item.name) + "_again.obj")).string();
    const auto d = run_cli("deform " + q(out / (std::string(item.name) + ".json")) + " " +
                           q(out / item.input) + " " + q(redo));
    ASSERT_EQ(d.exit_code, 0) << item.name << ": " << d.err;
    EXPECT_TRUE(read_text(redo) == read_text(out / (std::string(item.name) + ".obj"))) << item.name;
  }
  // The animation: 48 frames as morph targets on the sphere, the same as `warpkit animate`
  // gives for the written rig (frames 1..48 at 24 fps), and the 6-frame strip.
  const auto anim = run_cli("animate " + q(out / "wire_pull.json") + " " + q(out / "sphere.obj") +
                            " " + q(dir / "wire_pull_again.glb") + " --frames 1:48");
  ASSERT_EQ(anim.exit_code, 0) << anim.err;
  EXPECT_TRUE(read_text(dir / "wire_pull_again.glb") == read_text(out / "wire_pull.glb"));
  const std::string glb = read_text(out / "wire_pull.glb");
  std::size_t targets = 0;
  for (std::size_t at = glb.find("\"POSITION\""); at != std::string::npos;
       at = glb.find("\"POSITION\"", at + 1))
    ++targets;
  EXPECT_EQ(targets, 49u);  // the rest mesh's attribute and one per frame
  const render::Image strip = render::read_png((out / "wire_pull_strip.png").string());
  EXPECT_EQ(strip.width, 6 * 120);
  EXPECT_EQ(strip.height, 120);
  EXPECT_GT(object_share(strip), kMinObjectShare);

  // `warpkit render` with the README's options draws the demo's picture, pixel for pixel.
  const std::string again = (dir / "sphere_wire_again.png").string();
  const auto w = run_cli("render " + q(out / "sphere_wire.json") + " " + q(out / "sphere.obj") +
                         " " + q(again) + " --view 20,15 --size 120x120 --compare");
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_TRUE(render::read_png(again).rgba ==
              render::read_png((out / "sphere_wire.png").string()).rgba);

  const std::string redo = (dir / "implicit_again.obj").string();
  const auto p = run_cli("polygonize " + q(out / "implicit_twist.json") + " " +
                         q(out / "implicit_scene.json") + " " + q(redo) + " --resolution 96");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_TRUE(read_text(redo) == read_text(out / "implicit_twist.obj"));
}

class CliRenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SphereOptions sphere;
    sphere.axis = Axis::y;
    sphere.rings = 12;
    sphere.segments = 24;
    write_mesh(mesh_from_triangles(uv_sphere(sphere)), (dir_ / "ball.obj").string());
    write_text(dir_ / "rig.json", R"({"deformers": [{"type": "points", "reference": [[0, 1, 0]],
      "deformed": [[0, 1.5, 0]], "radius": 0.8}]})");
  }
  std::string args(const std::string& rig, const std::string& png) const {
    return "render " + q(dir_ / rig) + " " + q(dir_ / "ball.obj") + " " + q(dir_ / png);
  }
  TempDir dir_;
};

TEST_F(CliRenderTest, writes_a_png_of_the_requested_size) {
  const auto r = run_cli(args("rig.json", "ball.png") + " --size 96x64 --view front");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // stderr is not a terminal: no progress line
  const render::Image image = render::read_png((dir_ / "ball.png").string());
  EXPECT_EQ(image.width, 96);
  EXPECT_EQ(image.height, 64);
  EXPECT_GT(object_share(image), kMinObjectShare);
}

TEST_F(CliRenderTest, compare_doubles_the_width) {
  const auto r =
      run_cli(args("rig.json", "both.png") + " --size 96x64 --compare --wire-frame --influence");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const render::Image image = render::read_png((dir_ / "both.png").string());
  EXPECT_EQ(image.width, 192);
  EXPECT_EQ(image.height, 64);
}

TEST_F(CliRenderTest, bad_rig_is_one_line_exit_1_and_no_png) {
  write_text(dir_ / "bad.json",
             R"({"deformers": [{"type": "twist", "axis": "z", "rate": "fast"}]})");
  const auto r = run_cli(args("bad.json", "bad.png") + " --size 32x24");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (dir_ / "bad.json").string() +
                       ": deformers[0].rate: expected a number, got \"fast\"\n");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "bad.png"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir_.path()), {}), 3)
      << "no temporary left";
}

TEST_F(CliRenderTest, bad_size_or_view_is_a_usage_error) {
  EXPECT_EQ(run_cli(args("rig.json", "x.png") + " --size 0x10").exit_code, 2);
  EXPECT_EQ(run_cli(args("rig.json", "x.png") + " --view sideways").exit_code, 2);
  EXPECT_EQ(run_cli("demo " + q(dir_ / "d") + " --size big").exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "x.png"));
}

TEST_F(CliRenderTest, missing_input_is_exit_1) {
  const auto r = run_cli("render " + q(dir_ / "rig.json") + " " + q(dir_ / "none.obj") + " " +
                         q(dir_ / "y.png"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, (dir_ / "none.obj").string() + ": cannot open: No such file or directory\n");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "y.png"));
}

TEST_F(CliRenderTest, implicit_scene_is_polygonised_and_drawn) {
  write_text(dir_ / "twist.json",
             R"({"deformers": [{"type": "twist", "axis": "y", "rate": 0.8}]})");
  write_text(dir_ / "scene.json",
             R"({"field": {"type": "box", "center": [0, 0, 0], "size": [0.6, 2, 0.6]}})");
  const std::string base = "render " + q(dir_ / "twist.json") + " " + q(dir_ / "scene.json") + " ";
  const auto r = run_cli(base + q(dir_ / "box.png") + " --size 64x64 --resolution 16 --compare");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const render::Image image = render::read_png((dir_ / "box.png").string());
  EXPECT_EQ(image.width, 128);
  EXPECT_GT(object_share(image), kMinObjectShare / 2);  // two thin bars in a wide picture
  // A .json without "field" is read as a surface file, and refused by that reader.
  write_text(dir_ / "empty.json", R"({"fields": {}})");
  const auto bad = run_cli("render " + q(dir_ / "twist.json") + " " + q(dir_ / "empty.json") + " " +
                           q(dir_ / "none.png"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_EQ(bad.err.rfind((dir_ / "empty.json").string() + ": ", 0), 0u) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "none.png"));
}

TEST_F(CliRenderTest, surface_file_is_tessellated_and_drawn) {
  write_text(dir_ / "lift.json", R"({"deformers": [{"type": "taper", "axis": "x", "rate": 0.2}]})");
  write_text(dir_ / "patch.json", R"({"surfaces": [{"type": "bezier_surface", "size": [2, 3],
    "points": [[0, 0, 0], [0, 1, 0], [0, 2, 0], [1, 0, 0], [1, 1, 1], [1, 2, 0]]}]})");
  const auto r = run_cli("render " + q(dir_ / "lift.json") + " " + q(dir_ / "patch.json") + " " +
                         q(dir_ / "patch.png") + " --size 64x48 --compare");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const render::Image image = render::read_png((dir_ / "patch.png").string());
  EXPECT_EQ(image.width, 128);
  EXPECT_GT(object_share(image), kMinObjectShare / 2);  // two patches in a wide picture
  // A bad surface is the surface reader's one line, with the JSON path.
  write_text(dir_ / "flat.json", R"({"surfaces": [{"type": "bezier_surface", "size": [2, 2],
    "points": [[0, 0, 0]]}]})");
  const auto bad = run_cli("render " + q(dir_ / "lift.json") + " " + q(dir_ / "flat.json") + " " +
                           q(dir_ / "flat.png"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_EQ(bad.err.rfind((dir_ / "flat.json").string() + ": surfaces[0]", 0), 0u) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "flat.png"));
}

}  // namespace
}  // namespace warpkit
#endif  // WARPKIT_HAS_RENDER
