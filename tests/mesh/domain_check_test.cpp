#include "warpkit/mesh/domain_check.h"

#include <gtest/gtest.h>

#include "warpkit/core/rig.h"
#include "warpkit/io/mesh_io.h"
#include "warpkit/io/rig.h"
#include "warpkit/mesh/mesh.h"

namespace warpkit {
namespace {

// Four vertices at x = z = 0, 1, 2, 3.
const char* const kColumn = "v 0 0 0\nv 1 0 1\nv 2 0 2\nv 3 0 3\nf 1 2 3\nf 1 3 4\n";

TEST(DomainCheckTest, findings_carry_stage_count_first_point_and_total) {
  // Stage 0 changes nothing, stage 1 bends past its centre of curvature (k*x >= 1 at x >= 2).
  const Rig rig = parse_rig(R"({"deformers": [
      {"type": "twist", "axis": "z", "rate": 0},
      {"type": "bend", "axis": "z", "rate": 0.5, "toward": "x"}]})",
                            "rig.json");
  const Mesh mesh = parse_mesh(kColumn, MeshFormat::obj, "column.obj");
  const std::vector<DomainFinding> findings = check_domain(rig, mesh);
  ASSERT_EQ(findings.size(), 1u);
  const DomainFinding& f = findings[0];
  EXPECT_EQ(f.stage, 1u);
  EXPECT_FALSE(f.invalid);
  EXPECT_EQ(f.count, 2u);
  EXPECT_EQ(f.first, 2u);
  EXPECT_EQ(f.total, 4u);
  EXPECT_EQ(f.path(), "deformers[1]");
  EXPECT_EQ(describe(f, {"vertices", "vertex", "column.obj"}),
            f.what + " at 2 of 4 vertices of column.obj (first: vertex 3)");
  EXPECT_EQ(describe(f, {"surface samples", "", "s.json surfaces[0]"}),
            f.what + " at 2 of 4 surface samples of s.json surfaces[0]");
}

TEST(DomainCheckTest, an_invalid_stage_is_reported_without_its_folds) {
  const Rig rig =
      parse_rig(R"({"deformers": [{"type": "taper", "axis": "z", "rate": -0.5}]})", "rig.json");
  const Mesh mesh = parse_mesh(kColumn, MeshFormat::obj, "column.obj");
  const std::vector<DomainFinding> findings = check_domain(rig, mesh);
  ASSERT_EQ(findings.size(), 1u);
  EXPECT_TRUE(findings[0].invalid);
  EXPECT_EQ(findings[0].count, 1u);  // 1 + k*z < 0 only at z = 3
  EXPECT_EQ(findings[0].first, 3u);
  EXPECT_EQ(findings[0].what,
            "taper scale 1 + k*a is negative (the taper would turn the object inside out)");
}

TEST(DomainCheckTest, nothing_to_report_on_a_valid_rig) {
  const Rig rig =
      parse_rig(R"({"deformers": [{"type": "twist", "axis": "z", "rate": 1}]})", "rig.json");
  EXPECT_TRUE(check_domain(rig, parse_mesh(kColumn, MeshFormat::obj, "c.obj")).empty());
  EXPECT_TRUE(check_domain(rig, Mesh()).empty());
}

}  // namespace
}  // namespace warpkit
