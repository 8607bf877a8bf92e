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

TEST(AdaptiveSubsteps, LoneRobotFliesTheDefaultStepsPath) {
  WorldDef def;
  const auto stepped = test::LoneChangingRobot(def);
  def.physics.adaptive_substeps = true;
  const auto flown = test::LoneChangingRobot(def);
  // Float rounding only: Box2D warm-starts the joint's impulse, the closed form takes its sum.
  test::ExpectSamePath(*stepped, *flown, 200, 1e-5);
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
