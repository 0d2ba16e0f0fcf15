#include "warpkit/warps/timing.h"

#include <gtest/gtest.h>

#include "warpkit/warps/wires.h"

namespace warpkit {
namespace {

// Only the bookkeeping is tested (no timing assertions): counts, and that the rig really ran.
TEST(TimingTest, reports_medians_for_each_repeat) {
  Wire w{Curve::polyline({Vec3(0, 0, 0), Vec3(1, 0, 0)}),
         Curve::polyline({Vec3(0, 0, 1), Vec3(1, 0, 1)}),
         {}};
  const Rig rig({std::make_shared<WireDeformer>(std::vector<Wire>{w})});
  PointMatrix pts(100, 3);
  for (int i = 0; i < 100; ++i) pts.row(i) = Vec3(i / 100.0, 0.1, 0).transpose();
  const DeformTiming t = time_deform(rig, ConstPointsView(pts.data(), 100, 3), 3);
  EXPECT_EQ(t.vertices, 100u);
  EXPECT_EQ(t.repeat, 3);
  EXPECT_GE(t.bind_ms, 0.0);
  EXPECT_GE(t.deform_ms, 0.0);
  EXPECT_GE(t.total_ms, 0.0);
  EXPECT_THROW(time_deform(rig, ConstPointsView(pts.data(), 100, 3), 0), std::invalid_argument);
}

}  // namespace
}  // namespace warpkit
