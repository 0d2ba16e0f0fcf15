// Keys along a curve (issue 10, "Keys along a curve"): linear, step and the Fritsch–Butland
// monotone cubic, constant outside the keys, and the messages of malformed tracks.
#include "warpkit/core/keys.h"

#include <gtest/gtest.h>

#include <cmath>

#include "error_of.h"

namespace warpkit {
namespace {

using test::error_of;

// Values are sums of a few products of doubles: exact to a few ulps.
constexpr double kExact = 1e-14;

TEST(KeysTest, linear_interpolates_and_is_constant_outside) {
  const KeyTrack k({{0.2, 1}, {0.6, 3}, {1, -1}}, KeyInterp::linear);
  EXPECT_EQ(k.value(-1), 1);
  EXPECT_EQ(k.value(0.1), 1);
  EXPECT_EQ(k.value(0.2), 1);
  EXPECT_NEAR(k.value(0.4), 2, kExact);
  EXPECT_NEAR(k.value(0.8), 1, kExact);
  EXPECT_EQ(k.value(1), -1);
  EXPECT_EQ(k.value(7), -1);
  EXPECT_NEAR(k.derivative(0.4), 5, kExact);
  EXPECT_NEAR(k.derivative(0.7), -10, kExact);
  EXPECT_EQ(k.derivative(0.1), 0);
  EXPECT_EQ(k.derivative(1.5), 0);
}

TEST(KeysTest, one_key_is_a_constant) {
  const KeyTrack k({{0.5, 2.5}}, KeyInterp::smooth);
  for (double t : {-1.0, 0.0, 0.5, 0.7, 1.0}) {
    EXPECT_EQ(k.value(t), 2.5);
    EXPECT_EQ(k.derivative(t), 0);
  }
  EXPECT_TRUE(k.constant());
  EXPECT_EQ(KeyTrack(3).value(0.4), 3);
}

TEST(KeysTest, step_holds_the_key_before) {
  const KeyTrack k({{0, 1}, {0.5, 2}, {1, 4}}, KeyInterp::step);
  EXPECT_EQ(k.value(0.49), 1);
  EXPECT_EQ(k.value(0.5), 2);
  EXPECT_EQ(k.value(0.99), 2);
  EXPECT_EQ(k.value(1), 4);
  EXPECT_EQ(k.derivative(0.3), 0);
}

// The interior slope is the weighted harmonic mean of issue 10 (SciPy's PCHIP), written out:
// keys (0, 0), (0.25, 1), (1, 3): h0 = 0.25, h1 = 0.75, δ0 = 4, δ1 = 8/3,
// m1 = 3(h0 + h1) / ((2h1 + h0)/δ0 + (h1 + 2h0)/δ1).
TEST(KeysTest, smooth_uses_the_fritsch_butland_slopes) {
  const KeyTrack k({{0, 0}, {0.25, 1}, {1, 3}}, KeyInterp::smooth);
  const double m1 = 3 * (0.25 + 0.75) / ((2 * 0.75 + 0.25) / 4 + (0.75 + 2 * 0.25) / (8.0 / 3));
  EXPECT_NEAR(k.derivative(0.25), m1, kExact);
  EXPECT_EQ(k.derivative(0), 0);  // slope 0 at the end keys
  EXPECT_NEAR(k.derivative(1 - 1e-12), 0, 1e-9);
  EXPECT_NEAR(k.value(0.25), 1, kExact);
  EXPECT_NEAR(k.value(1), 3, kExact);
  // The Hermite cubic of the first interval at its midpoint, by hand:
  // v = (v0 + v1)/2 + h·(m0 − m1)/8.
  EXPECT_NEAR(k.value(0.125), 0.5 + 0.25 * (0 - m1) / 8, kExact);
}

// Monotone data give a monotone curve; an extremum key gets slope 0 (no overshoot); the curve
// is C¹ at every key, including into the constant extension.
TEST(KeysTest, smooth_is_monotone_and_c1) {
  const KeyTrack up({{0, 0}, {0.1, 0.05}, {0.3, 2}, {0.35, 2.01}, {1, 6}}, KeyInterp::smooth);
  double last = up.value(0);
  for (int i = 1; i <= 10000; ++i) {
    const double t = i / 10000.0, v = up.value(t);
    ASSERT_GE(v, last) << "t = " << t;
    last = v;
  }
  const KeyTrack bump({{0, 0}, {0.5, 1}, {1, 0}}, KeyInterp::smooth);
  EXPECT_EQ(bump.derivative(0.5), 0);
  for (int i = 0; i <= 1000; ++i) {
    const double v = bump.value(i / 1000.0);
    ASSERT_LE(v, 1.0) << i;
    ASSERT_GE(v, 0.0) << i;
  }
  // C¹: one-sided difference quotients at each key agree with derivative() (h = 1e-6, the
  // quotient's error h·|v''|/2 ≲ 1e-4 here).
  for (const KeyTrack* k : {&up, &bump})
    for (const Key& key : k->keys()) {
      const double h = 1e-6;
      const double left = (k->value(key.t) - k->value(key.t - h)) / h;
      const double right = (k->value(key.t + h) - k->value(key.t)) / h;
      EXPECT_NEAR(left, right, 1e-3) << "t = " << key.t;
      EXPECT_NEAR(right, k->derivative(key.t), 1e-3) << "t = " << key.t;
    }
}

TEST(KeysTest, error_catalogue) {
  const auto error = [](std::vector<Key> keys) {
    return error_of([&] { KeyTrack(std::move(keys), KeyInterp::linear); });
  };
  EXPECT_EQ(error({}), "<keys>: needs at least one key");
  EXPECT_EQ(error({{0, 0}, {0.5, 1}, {0.5, 2}}),
            "<keys>: [2][0]: t must increase from key to key, got 0.5 after 0.5");
  EXPECT_EQ(error({{0.5, 0}, {0.2, 1}}),
            "<keys>: [1][0]: t must increase from key to key, got 0.2 after 0.5");
  EXPECT_EQ(error({{0, 0}, {1.5, 1}}), "<keys>: [1][0]: t must be in [0, 1], got 1.5");
  EXPECT_EQ(error({{-0.1, 0}}), "<keys>: [0][0]: t must be in [0, 1], got -0.1");
  EXPECT_EQ(error({{0, NAN}}), "<keys>: [0][1]: value is not finite");
}

}  // namespace
}  // namespace warpkit
