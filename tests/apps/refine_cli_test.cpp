// `warpkit deform --refine TOL | --refine-rel T [--stats]` (docs/refinement.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "support/cli.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/warps/barr.h"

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

/// The number printed after `label` in `text` (the CLI prints shortest round-trip numbers, so this
/// is the double it measured); NaN when the label is missing.
double printed_number(const std::string& text, const std::string& label) {
  const std::size_t at = text.find(label);
  if (at == std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + at + label.size(), nullptr);
}

/// The deviation RefineStats documents, computed here from the written mesh alone: every vertex
/// v' of OUT is D(v) with D the twist of kTwist, so v = D⁻¹(v') (a twist of rate -2); over every
/// edge |D((a+b)/2) − (a'+b')/2| and every fan triangle |D(centroid) − centroid'|.
struct Deviation {
  double edges = 0, centroids = 0;
};
Deviation deviation_of_twisted(const Mesh& out) {
  const Twist twist({Axis::z, Vec3::Zero(), 2.0, {}}), untwist({Axis::z, Vec3::Zero(), -2.0, {}});
  const auto deformed = [&](std::uint32_t v) {
    return Vec3(out.positions[3 * v], out.positions[3 * v + 1], out.positions[3 * v + 2]);
  };
  Deviation d;
  for (std::size_t f = 0; f < out.face_count(); ++f) {
    const std::uint32_t first = out.face_offsets[f], end = out.face_offsets[f + 1];
    for (std::uint32_t c = first; c < end; ++c) {
      const Vec3 a = deformed(out.corner_positions[c]);
      const Vec3 b = deformed(out.corner_positions[c + 1 < end ? c + 1 : first]);
      const Vec3 mid = twist.apply(0.5 * (untwist.apply(a) + untwist.apply(b)));
      d.edges = std::max(d.edges, (mid - 0.5 * (a + b)).norm());
    }
    const Vec3 p0 = deformed(out.corner_positions[first]);
    for (std::uint32_t c = first + 1; c + 1 < end; ++c) {
      const Vec3 p1 = deformed(out.corner_positions[c]), p2 = deformed(out.corner_positions[c + 1]);
      const Vec3 centroid =
          twist.apply((untwist.apply(p0) + untwist.apply(p1) + untwist.apply(p2)) / 3.0);
      d.centroids = std::max(d.centroids, (centroid - (p0 + p1 + p2) / 3.0).norm());
    }
  }
  return d;
}

TEST(RefineCliTest, refines_keeps_groups_and_materials_and_reports) {
  Fixture f(kTwist);
  constexpr double kTolerance = 0.01;  // --refine, model units (the mesh spans 1)
  const auto r = run_cli(f.args("--refine 0.01 --stats"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("added vertices: "), std::string::npos) << r.out;
  EXPECT_EQ(printed_number(r.out, "tolerance: "), kTolerance) << r.out;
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

TEST(RefineCliTest, printed_deviation_is_the_deviation_of_the_written_mesh) {
  // The vertices D⁻¹ rebuilds from OUT carry a few ulps of rounding (coordinates of size 1), which
  // the deviations computed from them inherit; the deviations themselves are about 1e-3.
  constexpr double kRebuildError = 1e-12;
  constexpr double kTolerance = 0.01;  // --refine, model units
  Fixture f(kTwist);
  const auto r = run_cli(f.args("--refine 0.01 --stats"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const double printed = printed_number(r.out, "max deviation: ");
  const double edges = printed_number(r.out, "(edges ");
  const double centroids = printed_number(r.out, ", triangle centroids ");
  const Deviation d =
      deviation_of_twisted(parse_mesh(read_text(f.dir / "out.obj"), MeshFormat::obj, "out.obj"));
  EXPECT_NEAR(edges, d.edges, kRebuildError) << r.out;
  EXPECT_NEAR(centroids, d.centroids, kRebuildError) << r.out;
  EXPECT_EQ(printed, std::max(edges, centroids)) << r.out;
  EXPECT_LE(printed, kTolerance) << r.out;
  EXPECT_GT(printed, 0.0) << "a twist of rate 2 bends every edge off the z axis: " << r.out;
  // Without --refine, --stats measures the input as it is: far above the tolerance.
  const auto unrefined = run_cli(f.args("--stats"));
  ASSERT_EQ(unrefined.exit_code, 0) << unrefined.err;
  const Deviation u =
      deviation_of_twisted(parse_mesh(read_text(f.dir / "out.obj"), MeshFormat::obj, "out.obj"));
  EXPECT_NEAR(printed_number(unrefined.out, "max deviation: "), std::max(u.edges, u.centroids),
              kRebuildError)
      << unrefined.out;
  EXPECT_GT(printed_number(unrefined.out, "max deviation: "), kTolerance) << unrefined.out;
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
