// SPDX-License-Identifier: MIT
// Distance filters on synthetic sequences: spikes rejected, a ramp's slope recovered,
// state kept per target, gaps reset.
#include "bristle/api/filters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace bristle {
namespace {

FilterConfig Config(FilterKind kind) {
  FilterConfig config;
  config.kind = kind;
  return config;
}

// A flat signal at 2.0 with small deterministic jitter, one spike of +3 at index 10.
std::vector<double> SpikySequence() {
  std::vector<double> values;
  for (int i = 0; i < 20; ++i) values.push_back(2.0 + 0.01 * std::sin(1.7 * i));
  values[10] += 3.0;
  return values;
}

TEST(Filters, NamesRoundTrip) {
  for (const std::string& name : FilterKindNames()) {
    const auto kind = FilterKindFromName(name);
    ASSERT_TRUE(kind.has_value()) << name;
    EXPECT_EQ(FilterKindName(*kind), name);
  }
  EXPECT_FALSE(FilterKindFromName("kalman").has_value());
  EXPECT_EQ(FilterKindNames().size(), 4U);
}

TEST(Filters, MedianOfOddEvenAndEmpty) {
  EXPECT_DOUBLE_EQ(MedianOf({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(MedianOf({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_TRUE(std::isnan(MedianOf({})));
}

TEST(Filters, NoneIsTheRawReadingAndRawDifference) {
  ScalarFilter filter(Config(FilterKind::None));
  const FilterOutput first = filter.Update(1.0);
  EXPECT_DOUBLE_EQ(first.value, 1.0);
  EXPECT_FALSE(first.rate.has_value());
  const FilterOutput second = filter.Update(1.25);
  EXPECT_DOUBLE_EQ(second.value, 1.25);
  ASSERT_TRUE(second.rate.has_value());
  EXPECT_DOUBLE_EQ(*second.rate, 0.25);
}

TEST(Filters, MedianAndHampelRejectASpike) {
  const std::vector<double> values = SpikySequence();
  for (const FilterKind kind : {FilterKind::Median, FilterKind::Hampel}) {
    ScalarFilter filter(Config(kind));
    ScalarFilter raw(Config(FilterKind::None));
    for (std::size_t i = 0; i < values.size(); ++i) {
      const FilterOutput out = filter.Update(values[i]);
      const FilterOutput unfiltered = raw.Update(values[i]);
      if (i == 10) {
        EXPECT_GT(unfiltered.value, 4.0);  // the spike is in the input
      }
      EXPECT_NEAR(out.value, 2.0, 0.02) << FilterKindName(kind) << " at " << i;
      if (out.rate) {
        EXPECT_LT(std::abs(*out.rate), 0.05) << FilterKindName(kind) << " at " << i;
      }
    }
    if (kind == FilterKind::Hampel) {
      EXPECT_EQ(filter.Rejected(), 1);
    }
  }
}

TEST(Filters, HampelGivesNoRateOnARejectedReadingAndBridgesIt) {
  // A ramp falling 0.1 a round with one spike: no rate at the spike, then the next rate
  // spans two rounds and is still the slope.
  ScalarFilter filter(Config(FilterKind::Hampel));
  for (int i = 0; i < 8; ++i) filter.Update(5.0 - 0.1 * i);
  EXPECT_FALSE(filter.Update(5.0 - 0.8 + 2.0).rate.has_value());
  const FilterOutput next = filter.Update(5.0 - 0.9);
  ASSERT_TRUE(next.rate.has_value());
  EXPECT_NEAR(*next.rate, -0.1, 1e-12);
}

TEST(Filters, HampelPassesOrdinaryReadingsUnchanged) {
  // Readings within the gate come through exactly: Hampel only replaces outliers.
  ScalarFilter filter(Config(FilterKind::Hampel));
  const std::vector<double> values{1.0, 1.1, 0.9, 1.05, 0.95, 1.02, 0.98, 1.1};
  for (const double value : values) EXPECT_DOUBLE_EQ(filter.Update(value).value, value);
  EXPECT_EQ(filter.Rejected(), 0);
}

TEST(Filters, HampelFollowsARampAfterAFlatNoiseFreeStretch) {
  // A constant window has MAD 0; the floor keeps a real change from being gated for long.
  ScalarFilter filter(Config(FilterKind::Hampel));
  for (int i = 0; i < 5; ++i) filter.Update(3.0);
  double value = 3.0;
  FilterOutput out;
  for (int i = 1; i <= 10; ++i) out = filter.Update(value = 3.0 - 0.1 * i);
  EXPECT_DOUBLE_EQ(out.value, value);
}

TEST(Filters, AlphaBetaRecoversARampSlope) {
  // A ramp falling 0.07 a round, with alternating +-0.05 jitter: the tracked rate
  // settles on the slope, while the raw difference swings by 0.1 around it.
  ScalarFilter filter(Config(FilterKind::AlphaBeta));
  FilterOutput out;
  double worstRaw = 0.0;
  double previous = 0.0;
  for (int i = 0; i < 80; ++i) {
    const double reading = 5.0 - 0.07 * i + (i % 2 == 0 ? 0.05 : -0.05);
    out = filter.Update(reading);
    if (i > 0) worstRaw = std::max(worstRaw, std::abs((reading - previous) + 0.07));
    previous = reading;
  }
  ASSERT_TRUE(out.rate.has_value());
  EXPECT_NEAR(*out.rate, -0.07, 0.01);
  EXPECT_NEAR(worstRaw, 0.1, 1e-9);
  EXPECT_NEAR(out.value, 5.0 - 0.07 * 79, 0.06);
}

TEST(Filters, AlphaBetaTracksANoiseFreeRampFromItsSecondSample) {
  ScalarFilter filter(Config(FilterKind::AlphaBeta));
  EXPECT_FALSE(filter.Update(2.0).rate.has_value());
  for (int i = 1; i < 6; ++i) {
    const FilterOutput out = filter.Update(2.0 + 0.1 * i);
    ASSERT_TRUE(out.rate.has_value());
    EXPECT_NEAR(*out.rate, 0.1, 1e-12);
    EXPECT_NEAR(out.value, 2.0 + 0.1 * i, 1e-12);
  }
}

TEST(Filters, ResetForgetsHistory) {
  ScalarFilter filter(Config(FilterKind::Median));
  for (int i = 0; i < 5; ++i) filter.Update(10.0);
  EXPECT_EQ(filter.Samples(), 5U);
  filter.Reset();
  EXPECT_EQ(filter.Samples(), 0U);
  const FilterOutput out = filter.Update(1.0);
  EXPECT_DOUBLE_EQ(out.value, 1.0);
  EXPECT_FALSE(out.rate.has_value());
}

TEST(Filters, BankKeepsStatePerTarget) {
  FilterBank bank(Config(FilterKind::Median));
  for (int i = 0; i < 5; ++i) {
    bank.Update(2, 1.0);
    bank.Update(7, 4.0);
  }
  // A spike on target 2 does not move target 7's median, and vice versa.
  const auto two = bank.Update(2, 50.0);
  const auto seven = bank.Update(7, 4.0);
  ASSERT_TRUE(two && seven);
  EXPECT_DOUBLE_EQ(two->value, 1.0);
  EXPECT_DOUBLE_EQ(seven->value, 4.0);
  EXPECT_EQ(bank.Find(3), nullptr);
  // A missing reading resets only that target.
  EXPECT_FALSE(bank.Update(2, std::nullopt).has_value());
  EXPECT_EQ(bank.Find(2)->Samples(), 0U);
  EXPECT_EQ(bank.Find(7)->Samples(), 5U);
}

TEST(Filters, BankCountsHampelRejectionsOverTargets) {
  FilterBank bank(Config(FilterKind::Hampel));
  for (const std::uint32_t target : {1U, 2U}) {
    for (const double value : SpikySequence()) bank.Update(target, value);
  }
  EXPECT_EQ(bank.Rejected(), 2);
  bank.ResetAll();
  EXPECT_EQ(bank.Find(1)->Samples(), 0U);
}

}  // namespace
}  // namespace bristle
