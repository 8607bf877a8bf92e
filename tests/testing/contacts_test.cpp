// SPDX-License-Identifier: MIT
// bristle::testing: every assertion passes on a run that does what it says and fails, naming the round,
// the pair and the distance, on one that does not.
#include "bristle/testing/contacts.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <numbers>

#include "test_support.h"

namespace bristle {
namespace {
using test::kDeg;

// The failure message of `result` contains `text`.
::testing::AssertionResult Says(const ::testing::AssertionResult& result, std::string_view text) {
  if (std::string_view(result.message()).find(text) != std::string_view::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "message \"" << result.message() << "\" does not contain \"" << text << "\"";
}

// Steps `world` `rounds` times and returns its trajectory from round 0.
testing::Trajectory RunRecorded(World& world, std::int64_t rounds) {
  testing::Trajectory trajectory;
  Observer* observers[] = {&trajectory};
  RunRounds(world, rounds, observers);
  return trajectory;
}

// Robot 1 drives from x = 4 into robot 2 resting at x = 5.5: they touch in round 13.
struct PushScene {
  explicit PushScene(double ground_friction = 2.0) {
    WorldDef def = test::Def();
    def.physics.ground_friction = ground_friction;
    world = std::make_unique<World>(def, std::vector<Pose>{{4.0, 5.0, 0.0}, {5.5, 5.0, 0.0}},
                                    test::Commands({{0.1, 0.0}, {0.0, 0.0}}));
    trajectory = RunRecorded(*world, 60);
  }
  std::unique_ptr<World> world;
  testing::Trajectory trajectory;
};

TEST(TestingTrajectory, RecordsEveryRoundFromThePlacement) {
  PushScene scene;
  EXPECT_EQ(scene.trajectory.FirstRound(), 0);
  EXPECT_EQ(scene.trajectory.LastRound(), 60);
  EXPECT_DOUBLE_EQ(scene.trajectory.At(1, 0).x, 4.0);
  EXPECT_THROW((void)scene.trajectory.At(3, 0), std::out_of_range);
}

TEST(TestingNoOverlap, PassesWithinTheSlopAndFailsNamingRoundPairAndDistance) {
  PushScene scene;
  EXPECT_TRUE(testing::NoOverlap(scene.trajectory, 0.01));
  // Box2D keeps touching bodies a hair's width inside each other: with no tolerance at all that is an overlap.
  const ::testing::AssertionResult strict = testing::NoOverlap(scene.trajectory, 0.0);
  ASSERT_FALSE(strict);
  EXPECT_TRUE(Says(strict, "round 13: robots 1 and 2 overlap by"));
  EXPECT_TRUE(Says(strict, "(centres 0.25 apart, diameter 0.25); tolerance 0"));
}

TEST(TestingNoOverlap, NamesTheWallARobotOverlaps) {
  const std::vector<Pose> poses{{1.0, 3.0, std::numbers::pi}};
  World world(test::Def(), poses, test::Everyone({0.1, 0.0}));
  const testing::Trajectory trajectory = RunRecorded(world, 20);
  EXPECT_TRUE(testing::NoOverlap(trajectory));
  const ::testing::AssertionResult strict = testing::NoOverlap(trajectory, -0.01);
  ASSERT_FALSE(strict);
  EXPECT_TRUE(Says(strict, "robot 1 overlaps the left wall"));
}

TEST(TestingContactBegan, PassesInTheRightRoundsAndSaysWhenItReallyBegan) {
  PushScene scene;
  EXPECT_TRUE(testing::ContactBegan(*scene.world, scene.trajectory, 1, 2, {12, 14}));
  EXPECT_TRUE(testing::ContactBegan(*scene.world, scene.trajectory, 2, 1, {13, 13}));
  const ::testing::AssertionResult early = testing::ContactBegan(*scene.world, scene.trajectory, 1, 2, {1, 5});
  ASSERT_FALSE(early);
  EXPECT_TRUE(Says(early, "robots 1 and 2 began touching in round(s) 13, not in rounds 1..5"));
  EXPECT_TRUE(Says(early, "in round 5 their centres were 1 apart"));
}

TEST(TestingContactBegan, SaysHowCloseRobotsThatNeverTouchedCame) {
  const std::vector<Pose> poses{{4.0, 5.0, 0.0}, {5.5, 5.3, 0.0}};
  World world(test::Def(), poses, test::Commands({{0.1, 0.0}, {0.0, 0.0}}));
  const testing::Trajectory trajectory = RunRecorded(world, 25);
  const ::testing::AssertionResult never = testing::ContactBegan(world, trajectory, 1, 2, {0, 25});
  ASSERT_FALSE(never);
  // Robot 1 passes 0.3 beside robot 2's centre, level with it after 15 rounds.
  EXPECT_TRUE(Says(never, "never touched"));
  EXPECT_TRUE(Says(never, "closest: centres 0.3 apart in round 15"));
}

TEST(TestingWallContactBegan, PassesForTheRightWallAndNamesTheOneTouched) {
  const std::vector<Pose> poses{{1.0, 3.0, std::numbers::pi}};
  World world(test::Def(), poses, test::Everyone({0.1, 0.0}));
  const testing::Trajectory trajectory = RunRecorded(world, 20);
  EXPECT_TRUE(testing::WallContactBegan(world, trajectory, 1, "left", {8, 10}));
  const ::testing::AssertionResult wrong = testing::WallContactBegan(world, trajectory, 1, "bottom", {8, 10});
  ASSERT_FALSE(wrong);
  EXPECT_TRUE(Says(wrong, "robot 1 and the bottom wall never touched"));
  EXPECT_TRUE(Says(wrong, "its surface 2.875 from the wall in round 0"));
  EXPECT_TRUE(Says(wrong, "it touched the left in round 9"));
  const ::testing::AssertionResult late = testing::WallContactBegan(world, trajectory, 1, "left", {15, 20});
  ASSERT_FALSE(late);
  EXPECT_TRUE(Says(late, "began touching in round(s) 9, not in rounds 15..20"));
  EXPECT_TRUE(Says(testing::WallContactBegan(world, trajectory, 1, "roof", {0, 20}), "no wall named 'roof'"));
}

TEST(TestingHaltedWhileSliding, AGlancingRobotHaltsAndSlidesAHeadOnOneOnlyHalts) {
  // 45 degrees into the left wall: halted against it, sliding 0.07 per round along it (from round 9 on).
  {
    const std::vector<Pose> poses{{0.6, 2.0, 135.0 * kDeg}};
    World world(test::Def(), poses, test::Everyone({0.1, 0.0}));
    const testing::Trajectory trajectory = RunRecorded(world, 30);
    EXPECT_TRUE(testing::HaltedWhileSliding(trajectory, 1, testing::Obstruction::Wall("left"), {12, 30}, 0.05));
    // Before it reached the wall it was not against it.
    const ::testing::AssertionResult early =
        testing::HaltedWhileSliding(trajectory, 1, testing::Obstruction::Wall("left"), {1, 30}, 0.05);
    ASSERT_FALSE(early);
    EXPECT_TRUE(Says(early, "round 1: robot 1 is not against the left wall: its surface is 0.4"));
  }
  // Head-on: halted, but it does not slide.
  {
    const std::vector<Pose> poses{{1.0, 3.0, std::numbers::pi}};
    World world(test::Def(), poses, test::Everyone({0.1, 0.0}));
    const testing::Trajectory trajectory = RunRecorded(world, 30);
    const ::testing::AssertionResult stuck =
        testing::HaltedWhileSliding(trajectory, 1, testing::Obstruction::Wall("left"), {12, 30}, 0.05);
    ASSERT_FALSE(stuck);
    EXPECT_TRUE(Says(stuck, "round 13: robot 1 slid 0"));
    EXPECT_TRUE(Says(stuck, "along the left wall (wanted at least 0.05 per round"));
  }
}

TEST(TestingHaltedWhileSliding, AlongARobotAndIntoOne) {
  // Robot 1 meets resting robot 2 off-centre (0.1 to the side): it halts against it and slides round it.
  const std::vector<Pose> poses{{4.0, 5.1, 0.0}, {5.0, 5.0, 0.0}};
  World world(test::Def(), poses, test::Commands({{0.1, 0.0}, {0.0, 0.0}}));
  const testing::Trajectory trajectory = RunRecorded(world, 12);
  EXPECT_TRUE(testing::HaltedWhileSliding(trajectory, 1, testing::Obstruction::Robot(2), {9, 10}, 0.02));
  // Robot 1 slides off robot 2 after a few rounds: no longer against it.
  const ::testing::AssertionResult later =
      testing::HaltedWhileSliding(trajectory, 1, testing::Obstruction::Robot(2), {9, 12}, 0.02);
  EXPECT_FALSE(later);
  EXPECT_TRUE(Says(later, "robot 2"));
}

TEST(TestingNotShoved, HoldsAtDefaultFrictionAndNamesThePusherWhenItDoesNot) {
  PushScene held;
  EXPECT_TRUE(testing::NotShoved(*held.world, held.trajectory, 2, {0, 60}));
  PushScene slippery(0.5);
  const ::testing::AssertionResult shoved = testing::NotShoved(*slippery.world, slippery.trajectory, 2, {0, 60});
  ASSERT_FALSE(shoved);
  EXPECT_TRUE(Says(shoved, "robot 2 was moved"));
  EXPECT_TRUE(Says(shoved, "from (5.5, 5) by round 1"));
  EXPECT_TRUE(Says(shoved, "touching it then: robot 1 (since round 13, centres 0.2"));
}

TEST(TestingAssertions, FailAGoogleTestExpectationWithTheirMessage) {
  PushScene scene;
  EXPECT_NONFATAL_FAILURE(EXPECT_TRUE(testing::ContactBegan(*scene.world, scene.trajectory, 1, 2, {20, 30})),
                          "began touching in round(s) 13");
  EXPECT_NONFATAL_FAILURE(EXPECT_TRUE(testing::NoOverlap(scene.trajectory, 0.0)), "robots 1 and 2 overlap");
}

}  // namespace
}  // namespace bristle
