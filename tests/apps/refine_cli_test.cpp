// `warpkit deform --refine TOL | --refine-rel T [--stats]` (docs/refinement.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "support/cli.h"
#include "warpkit/io/mesh_io.h"

namespace warpkit {
namespace {

using test::q;
using test::read_text;
using test::run_cli;
using test::TempDir;
using test::write_text;

const char* const kTall =
    "# fixture\nmtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\n"
    "g flat\nusemtl red\nf 1/1 2/2 3/3\ng tall\nusemtl blue\ns 2\nf 1/1 2/2 4/3\nf 2/2 3/3 4/1\nf "
    "3/3 1/1 4/2\n";

struct Fixture {
  TempDir dir;
  Fixture(const char* rig) {
    write_text(dir / "in.obj", kTall);
    write_text(dir / "rig.json", rig);
  }
  std::string args(const std::string& options) const {
    return "deform " + q(dir / "rig.json") + " " + q(dir / "in.obj") + " " + q(dir / "out.obj") +
           " " + options;
  }
};

const char* const kTwist = R"({"deformers": [{"type": "twist", "axis": "z", "rate": 2}]})";

TEST(RefineCliTest, refines_keeps_groups_and_materials_and_reports) {
  Fixture f(kTwist);
  const auto r = run_cli(f.args("--refine 0.01 --stats"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("added vertices: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("max deviation: "), std::string::npos) << r.out;
  EXPECT_EQ(r.err.rfind("warpkit: refine ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const std::string out = read_text(f.dir / "out.obj");
  EXPECT_NE(out.find("g flat\nusemtl red\nf 1/1 2/2 3/3\ng tall\nusemtl blue\ns 2\nf "),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("mtllib m.mtl\n"), std::string::npos);
  const Mesh m = parse_mesh(out, MeshFormat::obj, "out.obj");
  EXPECT_GT(m.vertex_count(), 4u);
  EXPECT_EQ(m.groups, (std::vector<std::string>{"flat", "tall"}));
  EXPECT_EQ(m.materials, (std::vector<std::string>{"red", "blue"}));
}

TEST(RefineCliTest, relative_tolerance_and_quiet) {
  Fixture f(kTwist);
  const auto r = run_cli("--quiet " + f.args("--refine-rel 0.01"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out, "");
  EXPECT_GT(parse_mesh(read_text(f.dir / "out.obj"), MeshFormat::obj, "out.obj").vertex_count(),
            4u);
}

TEST(RefineCliTest, empty_rig_with_refine_returns_the_file_byte_for_byte) {
  Fixture f(R"({"deformers": []})");
  const auto r = run_cli(f.args("--refine 1e-9"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(f.dir / "out.obj"), kTall);
  EXPECT_NE(r.err.find(": 0 vertices added, max deviation 0 "), std::string::npos) << r.err;
}

TEST(RefineCliTest, bad_tolerances_are_usage_errors_and_write_nothing) {
  for (const char* options : {"--refine 0", "--refine -1", "--refine nan", "--refine-rel 0",
                              "--refine 0.1 --refine-rel 0.1"}) {
    Fixture f(kTwist);
    const auto r = run_cli(f.args(options));
    EXPECT_EQ(r.exit_code, 2) << options << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(f.dir / "out.obj")) << options;
  }
}

TEST(RefineCliTest, refine_is_refused_for_surface_files) {
  Fixture f(kTwist);
  write_text(f.dir / "surf.json", "{}");
  const auto r = run_cli("deform " + q(f.dir / "rig.json") + " " + q(f.dir / "surf.json") + " " +
                         q(f.dir / "out.obj") + " --refine 0.01");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--refine: applies only to mesh files (surface files: --tessellate N)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(f.dir / "out.obj"));
}

TEST(RefineCliTest, input_errors_are_one_line_exit_1) {
  Fixture f(kTwist);
  write_text(f.dir / "in.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 0 1 0 0 1\nf 1 2 3\n");
  auto r = run_cli(f.args("--refine 0.01"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "cannot refine " + (f.dir / "in.obj").string() +
                       ": it has vertex colours, which warpkit does not hold in memory and so "
                       "cannot interpolate\n");
  EXPECT_FALSE(std::filesystem::exists(f.dir / "out.obj"));
  write_text(f.dir / "in.obj", "v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\n");
  r = run_cli(f.args("--refine-rel 0.01"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(
      r.err,
      (f.dir / "in.obj").string() +
          ": --refine-rel needs a mesh with a bounding box of non-zero size; use --refine TOL\n");
  EXPECT_FALSE(std::filesystem::exists(f.dir / "out.obj"));
}

}  // namespace
}  // namespace warpkit
