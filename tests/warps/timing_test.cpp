#include "warpkit/warps/timing.h"

#include <gtest/gtest.h>

#include <limits>

#include "warpkit/warps/wires.h"

namespace warpkit {
namespace {

// The bookkeeping of time_deform, not the clock: how the repeats' bind and deform times are
// reduced to medians, and the counts. No assertion depends on how long anything took.

Rig wire_rig() {
  Wire w{Curve::polyline({Vec3(0, 0, 0), Vec3(1, 0, 0)}),
         Curve::polyline({Vec3(0, 0, 1), Vec3(1, 0, 1)}),
         {}};
  return Rig({std::make_shared<WireDeformer>(std::vector<Wire>{w})});
}
PointMatrix line_of_points(int n) {
  PointMatrix pts(n, 3);
  for (int i = 0; i < n; ++i) pts.row(i) = Vec3(i / double(n), 0.1, 0).transpose();
  return pts;
}

TEST(TimingTest, counts_are_the_inputs) {
  const PointMatrix pts = line_of_points(100);
  const DeformTiming t = time_deform(wire_rig(), ConstPointsView(pts.data(), 100, 3), 3);
  EXPECT_EQ(t.vertices, 100u);
  EXPECT_EQ(t.repeat, 3);
  EXPECT_THROW(time_deform(wire_rig(), ConstPointsView(pts.data(), 100, 3), 0),
               std::invalid_argument);
}

TEST(TimingTest, one_repeat_total_is_bind_plus_deform) {
  // With one repeat each median is that repeat's value, and the total is the sum of the two.
  const PointMatrix pts = line_of_points(100);
  const DeformTiming t = time_deform(wire_rig(), ConstPointsView(pts.data(), 100, 3), 1);
  EXPECT_EQ(t.total_ms, t.bind_ms + t.deform_ms);
}

TEST(TimingTest, two_repeats_median_is_the_mean) {
  // The median of two values is their mean, so median(bind + deform) = median(bind) +
  // median(deform) up to the rounding of three sums and halvings.
  constexpr double kRounding = 8 * std::numeric_limits<double>::epsilon();
  const PointMatrix pts = line_of_points(100);
  const DeformTiming t = time_deform(wire_rig(), ConstPointsView(pts.data(), 100, 3), 2);
  EXPECT_NEAR(t.total_ms, t.bind_ms + t.deform_ms, kRounding * t.total_ms);
}

}  // namespace
}  // namespace warpkit
