// The heat map of `warpkit render --weights` (render.h heat_colour): Moreland's cool-warm ends
// and middle, linear between, clamped outside [0, 1].
#include <gtest/gtest.h>

#include "warpkit/render/render.h"

namespace warpkit::render {
namespace {

constexpr double kColourTolerance = 1e-15;  ///< one rounding of components in [0, 1]

void expect_colour(const Colour& c, double r, double g, double b, const char* label) {
  EXPECT_NEAR(c.r, r, kColourTolerance) << label;
  EXPECT_NEAR(c.g, g, kColourTolerance) << label;
  EXPECT_NEAR(c.b, b, kColourTolerance) << label;
}

TEST(HeatColourTest, cool_warm_ends_middle_and_linear_between) {
  expect_colour(heat_colour(0.0), 0.230, 0.299, 0.754, "w = 0");
  expect_colour(heat_colour(0.5), 0.865, 0.865, 0.865, "w = 0.5");
  expect_colour(heat_colour(1.0), 0.706, 0.016, 0.150, "w = 1");
  expect_colour(heat_colour(0.25), (0.230 + 0.865) / 2, (0.299 + 0.865) / 2, (0.754 + 0.865) / 2,
                "w = 0.25");
  expect_colour(heat_colour(0.75), (0.865 + 0.706) / 2, (0.865 + 0.016) / 2, (0.865 + 0.150) / 2,
                "w = 0.75");
  expect_colour(heat_colour(-3), 0.230, 0.299, 0.754, "below 0");
  expect_colour(heat_colour(7), 0.706, 0.016, 0.150, "above 1");
}

}  // namespace
}  // namespace warpkit::render
