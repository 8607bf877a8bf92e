// SPDX-License-Identifier: MIT
// Free motion follows the commanded unicycle arc; commands are clamped; NaN is rejected.
#include <gtest/gtest.h>

#include <cmath>

#include "bristle/engine/world.h"
#include "test_support.h"

namespace bristle {
namespace {
using test::kDeg;

struct ArcCase {
  double speed;
  double turn_deg;
};

class OneRoundArc : public ::testing::TestWithParam<ArcCase> {};

TEST_P(OneRoundArc, MatchesKinematicArcWithinTolerance) {
  const ArcCase c = GetParam();
  const Pose start{5.0, 5.0, 30.0 * kDeg};
  const std::vector<Pose> poses{start};
  World world(test::Def(), poses, test::Everyone({c.speed, c.turn_deg * kDeg}));
  world.Step();
  const RobotState& robot = world.Robots()[0];
  const double w = c.turn_deg * kDeg;
  // Exact unicycle arc over one round: chord of length 2 (v / w) sin(w / 2) at heading + w / 2.
  const double chord = std::abs(w) < 1e-12 ? c.speed : 2.0 * c.speed / w * std::sin(w / 2.0);
  const double ex = start.x + chord * std::cos(start.heading + w / 2.0);
  const double ey = start.y + chord * std::sin(start.heading + w / 2.0);
  EXPECT_LE(std::hypot(robot.x - ex, robot.y - ey), 0.02 * c.speed) << "position off the arc";
  EXPECT_NEAR(robot.heading, start.heading + w, 0.5 * kDeg) << "heading off the arc";
}

INSTANTIATE_TEST_SUITE_P(Commands, OneRoundArc,
                         ::testing::Values(ArcCase{0.10, 0.0}, ArcCase{0.10, 10.0}, ArcCase{0.10, -10.0},
                                           ArcCase{0.05, 5.0}, ArcCase{0.02, -10.0}));

TEST(Motion, HundredRoundsOfConstantCommandTraceTheAnalyticCircle) {
  const double v = 0.05;
  const double w = 5.0 * kDeg;
  const double radius = v / w;  // 0.573
  const Pose start{5.0, 5.0, 0.0};
  const std::vector<Pose> poses{start};
  World world(test::Def(), poses, test::Everyone({v, w}));
  // Turning left from heading 0, the centre is one radius to the left (+y).
  const double cx = start.x;
  const double cy = start.y + radius;
  double worst = 0.0;
  for (int round = 0; round < 100; ++round) {
    world.Step();
    const RobotState& robot = world.Robots()[0];
    worst = std::max(worst, std::abs(std::hypot(robot.x - cx, robot.y - cy) - radius));
  }
  EXPECT_LE(worst, 0.02 * radius);
}

TEST(Motion, CommandsAreClampedToTheRobotLimits) {
  const std::vector<Pose> poses{{5.0, 5.0, 0.0}, {2.0, 2.0, 0.0}};
  World world(test::Def(), poses, test::Commands({{0.5, 40.0 * kDeg}, {-0.3, -40.0 * kDeg}}));
  world.Step();
  const auto robots = world.Robots();
  EXPECT_DOUBLE_EQ(robots[0].command.speed, 0.10);
  EXPECT_DOUBLE_EQ(robots[0].command.turn, 10.0 * kDeg);
  EXPECT_DOUBLE_EQ(robots[1].command.speed, 0.0);
  EXPECT_DOUBLE_EQ(robots[1].command.turn, -10.0 * kDeg);
  EXPECT_NEAR(robots[0].heading, 10.0 * kDeg, 0.5 * kDeg);
  EXPECT_NEAR(robots[1].heading, -10.0 * kDeg, 0.5 * kDeg);
  // A negative speed is clamped to 0: the robot did not move backwards.
  EXPECT_GE(robots[1].x - 2.0, -1e-6);
}

TEST(Motion, NanCommandIsRejectedWithRobotAndRound) {
  const std::vector<Pose> poses{{5.0, 5.0, 0.0}, {2.0, 2.0, 0.0}};
  World world(test::Def(), poses, test::Commands({{0.1, 0.0}, {std::nan(""), 0.0}}));
  try {
    world.Step();
    FAIL() << "a NaN command must be rejected";
  } catch (const ControllerError& error) {
    EXPECT_EQ(error.Robot(), 2U);
    EXPECT_EQ(error.Round(), 1);
    EXPECT_NE(std::string(error.what()).find("not finite"), std::string::npos);
  }
}

// Largest backward step (along its own heading, room units per round) of a standing robot
// that `pushers` robots drive into from the front at full speed.
double WorstBackStep(const WorldDef& def, int pushers) {
  std::vector<Pose> poses{{5.0, 5.0, 0.0}};
  std::vector<Command> commands{{0.0, 0.0}};
  for (int k = 0; k < pushers; ++k) {
    const double angle = (k - (pushers - 1) / 2.0) * 40.0 * kDeg;
    poses.push_back({5.0 + 0.6 * std::cos(angle), 5.0 + 0.6 * std::sin(angle), angle + std::numbers::pi});
    commands.push_back({0.1, 0.0});
  }
  World world(def, poses, test::Commands(commands));
  double worst = 0.0;
  for (int round = 0; round < 60; ++round) {
    const RobotState before = world.Robots()[0];
    world.Step();
    const RobotState& after = world.Robots()[0];
    worst = std::min(worst, (after.x - before.x) * std::cos(before.heading) + (after.y - before.y) * std::sin(before.heading));
  }
  return -worst;
}

TEST(Motion, NeverMovesBackwardsWhenPushedFromTheFront) {
  const WorldDef def = test::Def();
  EXPECT_LE(WorstBackStep(def, 1), 1e-3) << "one robot driving head-on into its front";
  // Two simultaneous pushers exceed what one solver pass settles at the impact: a
  // documented limit (docs/architecture.md), pinned here so it cannot grow unnoticed.
  EXPECT_LE(WorstBackStep(def, 2), 0.006) << "two robots driving into its front";
  WorldDef firm = def;
  firm.physics.ground_friction = 1.5;
  EXPECT_LE(WorstBackStep(firm, 1), 1e-3) << "the weakest hold the guarantee is documented for";
}

TEST(Motion, WithoutTheRatchetAWeakHoldSlidesBack) {
  // The control case: the ratchet is what keeps the robot from reversing.
  WorldDef def = test::Def();
  def.physics.ground_friction = 0.5;
  def.physics.no_reverse = false;
  EXPECT_GT(WorstBackStep(def, 1), 0.01);
}

TEST(Motion, StandingRobotDoesNotDrift) {
  const std::vector<Pose> poses{{5.0, 5.0, 1.0}};
  World world(test::Def(), poses, test::Everyone({0.0, 0.0}));
  for (int round = 0; round < 100; ++round) world.Step();
  EXPECT_NEAR(world.Robots()[0].x, 5.0, 1e-5);
  EXPECT_NEAR(world.Robots()[0].y, 5.0, 1e-5);
  EXPECT_NEAR(world.Robots()[0].heading, 1.0, 1e-5);
}

}  // namespace
}  // namespace bristle
