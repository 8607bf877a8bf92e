// SPDX-License-Identifier: MIT
// The portable functions against libm over the ranges the leader tracker uses, and their edge cases.
#include "bristle/behaviors/portable_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace bristle::portable {
namespace {

TEST(PortableMath, SinAndCosMatchLibmToAFewUlps) {
  float worst = 0.0F;
  for (int i = -200000; i <= 200000; ++i) {
    const float x = static_cast<float>(i) * 1e-4F;  // -20 .. 20 radians
    worst = std::max(worst, std::fabs(Sin(x) - static_cast<float>(std::sin(static_cast<double>(x)))));
    worst = std::max(worst, std::fabs(Cos(x) - static_cast<float>(std::cos(static_cast<double>(x)))));
  }
  EXPECT_LT(worst, 4e-7F);
  EXPECT_EQ(Sin(0.0F), 0.0F);
  EXPECT_EQ(Cos(0.0F), 1.0F);
  EXPECT_NEAR(Sin(std::numbers::pi_v<float> / 2.0F), 1.0F, 1e-7F);
}

TEST(PortableMath, Atan2CoversEveryQuadrantAndTheAxes) {
  float worst = 0.0F;
  for (int i = 0; i < 3600; ++i) {
    const double angle = (i - 1800) * std::numbers::pi / 1800.0;
    for (const double r : {1e-3, 0.5, 3.0, 250.0}) {
      const auto y = static_cast<float>(r * std::sin(angle));
      const auto x = static_cast<float>(r * std::cos(angle));
      worst = std::max(
          worst,
          std::fabs(Atan2(y, x) - static_cast<float>(std::atan2(static_cast<double>(y), static_cast<double>(x)))));
    }
  }
  EXPECT_LT(worst, 5e-7F);
  EXPECT_EQ(Atan2(0.0F, 0.0F), 0.0F);
  EXPECT_NEAR(Atan2(1.0F, 0.0F), std::numbers::pi_v<float> / 2.0F, 1e-7F);
  EXPECT_NEAR(Atan2(0.0F, -1.0F), std::numbers::pi_v<float>, 1e-7F);
  EXPECT_NEAR(Atan2(-1.0F, 0.0F), -std::numbers::pi_v<float> / 2.0F, 1e-7F);
}

TEST(PortableMath, LogMatchesLibmRelativeToItsSize) {
  float worst = 0.0F;
  for (int i = 1; i <= 100000; ++i) {
    const float x = static_cast<float>(i) * 1e-3F;  // 0.001 .. 100
    const float expected = static_cast<float>(std::log(static_cast<double>(x)));
    worst = std::max(worst, std::fabs(Log(x) - expected) / std::max(1.0F, std::fabs(expected)));
  }
  EXPECT_LT(worst, 4e-7F);
  EXPECT_NEAR(Log(1e-6F), std::log(1e-6F), 1e-5F);
  EXPECT_EQ(Log(1.0F), 0.0F);
  EXPECT_EQ(Log(0.0F), -std::numeric_limits<float>::infinity());
  EXPECT_TRUE(std::isnan(Log(-1.0F)));
}

}  // namespace
}  // namespace bristle::portable
