// SPDX-License-Identifier: MIT
// The turn-until-minimum search on hand-made signals.
#include <gtest/gtest.h>

#include "bristle/behaviors/seeker.h"

namespace bristle {
namespace {

SeekerConfig Literal() {
  SeekerConfig config;
  config.speed = 0.1;
  config.turn = 0.1745;
  return config;
}

TEST(Seeker, TurnsUntilTheDerivativeMinimumThenCorrectsThenGoesStraight) {
  DerivativeSeeker seeker(Literal());
  // Derivatives: -, -0.02, -0.06, -0.09 (minimum), -0.07 (rose, still negative).
  const double signal[] = {5.0, 4.98, 4.92, 4.83, 4.76};
  for (int i = 0; i < 4; ++i) {
    const Command c = seeker.Step(signal[i]);
    EXPECT_DOUBLE_EQ(c.turn, 0.1745) << "round " << i;
    EXPECT_EQ(seeker.CurrentPhase(), DerivativeSeeker::Phase::Turning);
  }
  const Command correction = seeker.Step(signal[4]);
  EXPECT_DOUBLE_EQ(correction.turn, -0.1745);  // opposite to the search turn
  EXPECT_DOUBLE_EQ(correction.speed, 0.1);
  EXPECT_EQ(seeker.Minima(), 1);
  const Command straight = seeker.Step(4.66);
  EXPECT_DOUBLE_EQ(straight.turn, 0.0);
  EXPECT_EQ(seeker.CurrentPhase(), DerivativeSeeker::Phase::Straight);
}

TEST(Seeker, RestartsWhenTheDerivativeBecomesPositive) {
  DerivativeSeeker seeker(Literal());
  for (const double s : {5.0, 4.98, 4.92, 4.83, 4.76, 4.66}) seeker.Step(s);
  ASSERT_EQ(seeker.CurrentPhase(), DerivativeSeeker::Phase::Straight);
  seeker.Step(4.60);
  EXPECT_EQ(seeker.Restarts(), 0);
  const Command c = seeker.Step(4.65);  // passed the goal
  EXPECT_EQ(seeker.Restarts(), 1);
  EXPECT_EQ(seeker.CurrentPhase(), DerivativeSeeker::Phase::Turning);
  EXPECT_DOUBLE_EQ(c.turn, 0.1745);
}

TEST(Seeker, LiteralKeepsPushingOnAZeroDerivativeRobustRestarts) {
  SeekerConfig robust = Literal();
  robust.restart_on_no_progress = true;
  for (const bool isRobust : {false, true}) {
    DerivativeSeeker seeker(isRobust ? robust : Literal());
    for (const double s : {5.0, 4.98, 4.92, 4.83, 4.76, 4.66}) seeker.Step(s);
    seeker.Step(4.66);  // blocked head-on: derivative exactly 0
    EXPECT_EQ(seeker.Restarts(), isRobust ? 1 : 0);
  }
}

TEST(Seeker, DepthConditionIgnoresAShallowMinimum) {
  SeekerConfig deep = Literal();
  deep.min_depth = 0.05;
  DerivativeSeeker literal(Literal());
  DerivativeSeeker robust(deep);
  // A noisy wiggle: derivatives -0.01, -0.03, -0.02 (a shallow minimum of -0.03).
  for (const double s : {5.0, 4.99, 4.96, 4.94}) {
    literal.Step(s);
    robust.Step(s);
  }
  EXPECT_EQ(literal.Minima(), 1);
  EXPECT_EQ(robust.Minima(), 0);
  EXPECT_EQ(robust.CurrentPhase(), DerivativeSeeker::Phase::Turning);
}

TEST(Seeker, MissingReadingKeepsTurningAndBreaksTheHistory) {
  DerivativeSeeker seeker(Literal());
  seeker.Step(5.0);
  seeker.Step(4.98);
  const Command c = seeker.Step(std::nullopt);
  EXPECT_DOUBLE_EQ(c.turn, 0.1745);
  EXPECT_FALSE(seeker.LastDerivative().has_value());
  // After the gap two fresh derivatives are needed before a minimum can be accepted.
  seeker.Step(4.80);
  seeker.Step(4.79);
  EXPECT_EQ(seeker.Minima(), 0);
}

TEST(Seeker, AHampelFilterKeepsASpikeFromRestartingTheStraightRun) {
  // Heading straight in, d falls 0.1 a round; one reading jumps +1.5. The raw difference
  // sees the goal passed and restarts; the Hampel-gated signal keeps going straight.
  for (const FilterKind kind : {FilterKind::None, FilterKind::Hampel}) {
    SeekerConfig config = Literal();
    config.filter.kind = kind;
    DerivativeSeeker seeker(config);
    for (const double s : {5.0, 4.98, 4.92, 4.83, 4.76, 4.66}) seeker.Step(s);
    ASSERT_EQ(seeker.CurrentPhase(), DerivativeSeeker::Phase::Straight) << FilterKindName(kind);
    double d = 4.66;
    for (int round = 0; round < 8; ++round) {
      d -= 0.1;
      seeker.Step(round == 4 ? d + 1.5 : d);
    }
    EXPECT_EQ(seeker.Restarts(), kind == FilterKind::None ? 1 : 0) << FilterKindName(kind);
  }
}

TEST(Seeker, FeedReturnsTheFilteredValueAndActUsesIt) {
  SeekerConfig config = Literal();
  config.filter.kind = FilterKind::Median;
  config.filter.window = 3;
  DerivativeSeeker seeker(config);
  EXPECT_DOUBLE_EQ(*seeker.Feed(2.0), 2.0);
  seeker.Act();
  EXPECT_DOUBLE_EQ(*seeker.Feed(9.0), 5.5);  // median of {2, 9}
  seeker.Act();
  EXPECT_DOUBLE_EQ(*seeker.Feed(2.2), 2.2);  // median of {2, 9, 2.2}
  EXPECT_FALSE(seeker.Feed(std::nullopt).has_value());
  EXPECT_FALSE(seeker.LastDerivative().has_value());  // a gap forgets the history
}

}  // namespace
}  // namespace bristle
