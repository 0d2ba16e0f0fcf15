#include "warpkit/core/falloff.h"

#include <gtest/gtest.h>

#include <cmath>

namespace warpkit {
namespace {

constexpr Falloff kFalloffs[] = {Falloff::smooth, Falloff::smoothstep, Falloff::wyvill};

// The falloffs are low-degree polynomials evaluated in double: values to a few ulps.
constexpr double kValueTolerance = 1e-15;
// Central differences with h = 1e-6 on polynomials with |f'''| ≤ ~30: truncation h²·30/6 ≈
// 5e-12, rounding ε/h ≈ 1e-10.
constexpr double kDerivativeTolerance = 1e-9;
constexpr double kStep = 1e-6;

TEST(FalloffTest, one_at_zero_zero_at_one_and_beyond) {
  for (Falloff f : kFalloffs) {
    EXPECT_NEAR(falloff(f, 0.0), 1.0, kValueTolerance) << falloff_name(f);
    EXPECT_NEAR(falloff(f, 1.0), 0.0, kValueTolerance) << falloff_name(f);
    // Just inside 1 the value is already tiny (C¹ contact: O((1 − x)²)).
    EXPECT_LT(falloff(f, 1 - 1e-6), 1e-10) << falloff_name(f);
    EXPECT_EQ(falloff(f, 1.5), 0.0) << falloff_name(f);
    EXPECT_EQ(falloff(f, -0.3), falloff(f, 0.3)) << falloff_name(f);  // |x|
  }
}

TEST(FalloffTest, monotone_decreasing_on_the_unit_interval) {
  for (Falloff f : kFalloffs) {
    const int n = 10000;
    double previous = falloff(f, 0.0);
    for (int i = 1; i <= n; ++i) {
      const double x = static_cast<double>(i) / n;
      const double value = falloff(f, x);
      EXPECT_LE(value, previous) << falloff_name(f) << " sample " << i;
      EXPECT_LE(falloff_derivative(f, x), 0.0) << falloff_name(f) << " sample " << i;
      previous = value;
    }
  }
}

TEST(FalloffTest, derivative_matches_differences_and_is_continuous_at_zero_and_one) {
  for (Falloff f : kFalloffs) {
    for (int i = 1; i < 1000; ++i) {
      const double x = static_cast<double>(i) / 1000;
      const double fd = (falloff(f, x + kStep) - falloff(f, x - kStep)) / (2 * kStep);
      EXPECT_NEAR(falloff_derivative(f, x), fd, kDerivativeTolerance)
          << falloff_name(f) << " sample " << i;
    }
    // C¹ at 0 (f even: f'(0) = 0 from both sides) and at 1 (f' → 0 from inside, 0 outside).
    EXPECT_EQ(falloff_derivative(f, 0.0), 0.0) << falloff_name(f);
    EXPECT_NEAR(falloff_derivative(f, 1e-9), 0.0, 1e-8) << falloff_name(f);
    EXPECT_NEAR(falloff_derivative(f, -1e-9), 0.0, 1e-8) << falloff_name(f);
    EXPECT_NEAR(falloff_derivative(f, 1 - 1e-9), 0.0, 1e-7) << falloff_name(f);
    EXPECT_EQ(falloff_derivative(f, 1.0), 0.0) << falloff_name(f);
    EXPECT_EQ(falloff_derivative(f, 1.2), 0.0) << falloff_name(f);
    // One-sided differences at the ends agree with f' = 0 there.
    EXPECT_NEAR((falloff(f, kStep) - falloff(f, 0.0)) / kStep, 0.0, 1e-5) << falloff_name(f);
    EXPECT_NEAR((falloff(f, 1.0) - falloff(f, 1 - kStep)) / kStep, 0.0, 1e-5) << falloff_name(f);
    // Odd derivative: f'(−x) = −f'(x).
    EXPECT_EQ(falloff_derivative(f, -0.4), -falloff_derivative(f, 0.4)) << falloff_name(f);
  }
}

}  // namespace
}  // namespace warpkit
