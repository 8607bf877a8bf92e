// SPDX-License-Identifier: MIT
// physics.adaptive_substeps: a robot nothing can touch within the round moves in closed form by
// the same drive Box2D would apply, and one that is touched after all is handed back to Box2D.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bristle/engine/world.h"
#include "room_physics.h"
#include "test_support.h"

namespace bristle {
namespace {
using test::kDeg;

// A lone robot near the room's centre on a changing command: full speed and turns both ways, a
// slow stretch and a stop, so the closed form meets every case of the drive.
Command ChangingCommand(int round) {
  switch (round % 4) {
    case 0:
      return {0.1, 10.0 * kDeg};
    case 1:
      return {0.05, -5.0 * kDeg};
    case 2:
      return {0.0, 0.0};
    default:
      return {0.1, 3.0 * kDeg};
  }
}

std::unique_ptr<World> LoneRobot(bool adaptive) {
  WorldDef def;
  def.physics.adaptive_substeps = adaptive;
  const std::vector<Pose> poses{{5.0, 5.0, 0.3}};
  return std::make_unique<World>(def, poses, [](const ControllerContext&) -> std::unique_ptr<Controller> {
    auto round = std::make_shared<int>(0);
    return std::make_unique<test::LambdaController>([round](const Perception&) { return ChangingCommand((*round)++); });
  });
}

TEST(AdaptiveSubsteps, LoneRobotFliesTheDefaultStepsPath) {
  const auto stepped = LoneRobot(false);
  const auto flown = LoneRobot(true);
  for (int round = 1; round <= 200; ++round) {
    stepped->Step();
    flown->Step();
    const RobotState& a = stepped->Robots()[0];
    const RobotState& b = flown->Robots()[0];
    // Float rounding only: Box2D warm-starts the joint's impulse, the closed form takes its sum.
    ASSERT_NEAR(a.x, b.x, 1e-5) << "round " << round;
    ASSERT_NEAR(a.y, b.y, 1e-5) << "round " << round;
    ASSERT_NEAR(std::remainder(a.heading - b.heading, 2.0 * std::numbers::pi), 0.0, 1e-5) << "round " << round;
  }
  EXPECT_EQ(flown->FreeRobotRounds(), 200U) << "the robot never came near a wall, so it flew every round";
  EXPECT_EQ(flown->AdaptiveMisses(), 0U);
  EXPECT_EQ(stepped->FreeRobotRounds(), 0U) << "off by default";
}

TEST(AdaptiveSubsteps, OnlyRobotsNothingCanReachFly) {
  WorldDef def;
  def.physics.adaptive_substeps = true;
  // A pair 0.3 apart (they could meet within a round), a robot alone in the middle, and one 0.2
  // from a wall.
  const std::vector<Pose> poses{{2.0, 2.0, 0.0}, {2.3, 2.0, 0.0}, {6.0, 6.0, 0.0}, {9.8, 5.0, 0.0}};
  World world(def, poses, test::Everyone({0.1, 0.0}));
  world.Step();
  EXPECT_EQ(world.FreeRobotRounds(), 1U);
  EXPECT_EQ(world.AdaptiveMisses(), 0U);
}

// Robots A and C drive side by side (close enough to be stepped by Box2D); B stands in A's way.
// A free margin of -0.19 (the free test then only asks for 0.26 between centres) makes B fly in
// the round A reaches it: the touch wakes B, which is counted as a miss and stepped from then
// on, so A halts at B instead of passing through it.
TEST(AdaptiveSubsteps, AMissIsCountedAndBox2dTakesTheRobotOver) {
  WorldDef def;
  def.physics.adaptive_substeps = true;
  const std::vector<Pose> poses{{3.0, 5.0, 0.0}, {3.0, 5.255, 0.0}, {3.5, 5.0, 0.0}};  // A, C, B
  detail::RoomPhysics room;
  room.Populate(def, poses);
  room.SetFreeMargin(-0.19);
  const std::vector<Command> commands{{0.1, 0.0}, {0.1, 0.0}, {0.0, 0.0}};
  for (int round = 0; round < 10; ++round) room.Round(def.physics, commands);
  EXPECT_GE(room.AdaptiveMisses(), 1U);
  const Pose a = room.PoseOf(0);
  const Pose b = room.PoseOf(2);
  EXPECT_LT(a.x, b.x) << "A passed through B";
  EXPECT_GE(b.x - a.x, 0.25 - 0.01) << "A overlaps B";
  EXPECT_NEAR(b.x, 3.5, 0.02) << "B, standing, was shoved";
}

TEST(AdaptiveSubsteps, ResultsDoNotDependOnTheThreadCount) {
  WorldDef def;
  def.physics.adaptive_substeps = true;
  def.threads = 1;
  def.sensing.range = 1.0;
  const std::vector<Pose> poses = RandomPlacement(def, 150, 7);
  auto wander = [](const ControllerContext& context) -> std::unique_ptr<Controller> {
    return std::make_unique<test::FixedController>(Command{0.1, (static_cast<double>(context.uid % 7) - 3.0) * kDeg});
  };
  World one(def, poses, wander);
  def.threads = 2;
  World two(def, poses, wander);
  for (int round = 0; round < 60; ++round) {
    one.Step();
    two.Step();
  }
  EXPECT_EQ(one.StateHash(), two.StateHash());
  EXPECT_GT(one.FreeRobotRounds(), 0U);
  EXPECT_EQ(one.FreeRobotRounds(), two.FreeRobotRounds());
  EXPECT_EQ(one.AdaptiveMisses(), 0U);
}

}  // namespace
}  // namespace bristle
