// RunOptions: progress reaches the caller, and a set cancel flag stops bind, deform, polygonise,
// refine and atomic writes with Cancelled, writing nothing (issue 9 §7).
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>

#include "support/cli.h"
#include "warpkit/core/rig.h"
#include "warpkit/implicit/polygonize.h"
#include "warpkit/io/atomic_file.h"
#include "warpkit/io/rig.h"
#include "warpkit/mesh/primitives.h"
#include "warpkit/mesh/refine.h"

namespace warpkit {
namespace {

const char* kWireRig = R"({"deformers": [{"type": "twist", "axis": "z", "rate": 0.3},
  {"type": "wires", "wires": [{"radius": 0.5,
  "reference": {"type": "polyline", "points": [[-1, 0, 0], [1, 0, 0]]},
  "deformed": {"type": "polyline", "points": [[-1, 0, 0.3], [1, 0, 0.3]]}}]}]})";

PointMatrix grid_points(int n) {
  PointMatrix p(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) p.row(i * n + j) << 2.0 * i / n - 1, 2.0 * j / n - 1, 0.1;
  return p;
}

TEST(CancelTest, bind_reports_progress_and_stops_when_cancelled) {
  const Rig rig = parse_rig(kWireRig, "rig.json");
  const PointMatrix p = grid_points(300);  // 90 000 points: several blocks
  std::vector<double> fractions;
  RunOptions run;
  run.progress = [&](double f, const char* stage) {
    EXPECT_STREQ(stage, "binding");
    fractions.push_back(f);
  };
  const RigBinding b = bind(rig, ConstPointsView(p.data(), p.rows(), 3), run);
  ASSERT_GE(fractions.size(), 3u);
  EXPECT_EQ(fractions.front(), 0.0);
  EXPECT_EQ(fractions.back(), 1.0);
  for (std::size_t i = 1; i < fractions.size(); ++i) EXPECT_GE(fractions[i], fractions[i - 1]);

  std::atomic<bool> cancel{false};
  run.cancel = &cancel;
  run.progress = [&](double f, const char*) {
    if (f > 0) cancel = true;  // cancelled from inside the operation, after its first block
  };
  EXPECT_THROW(bind(rig, ConstPointsView(p.data(), p.rows(), 3), run), Cancelled);
  // deform and the rig's own binding copy: a set flag stops before any stage runs.
  RigBinding again = b;
  PointMatrix out(p.rows(), 3);
  EXPECT_THROW(deform(rig, again, PointsView(out.data(), out.rows(), 3), nullptr, run), Cancelled);
}

TEST(CancelTest, polygonize_and_refine_stop_when_cancelled) {
  std::atomic<bool> cancel{true};
  implicit::PolygonizeOptions o;
  o.resolution = 24;
  o.run.cancel = &cancel;
  const Rig rig = parse_rig(R"({"deformers": [{"type": "twist", "axis": "z", "rate": 0.5}]})", "r");
  const implicit::FieldPtr sphere = std::make_shared<implicit::Sphere>(Vec3::Zero(), 1.0);
  EXPECT_THROW(implicit::polygonize(sphere, std::make_shared<const Rig>(rig), o), Cancelled);
  Mesh mesh = mesh_from_triangles(box_grid({}));
  const Mesh before = mesh;
  RefineOptions r;
  r.tolerance = 1e-4;
  r.run.cancel = &cancel;
  EXPECT_THROW(refine_for_warp(mesh, rig, r), Cancelled);
  EXPECT_EQ(mesh.positions, before.positions);  // the mesh unchanged
}

TEST(CancelTest, a_cancelled_atomic_write_leaves_the_old_file_and_no_temporary) {
  test::TempDir dir;
  test::write_text(dir / "out.txt", "old\n");
  std::atomic<bool> cancel{true};
  RunOptions run;
  run.cancel = &cancel;
  EXPECT_THROW(write_file_atomically((dir / "out.txt").string(), "new\n", run), Cancelled);
  EXPECT_EQ(test::read_text(dir / "out.txt"), "old\n");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1u);
}

}  // namespace
}  // namespace warpkit
