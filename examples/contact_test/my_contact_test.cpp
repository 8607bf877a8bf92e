// SPDX-License-Identifier: MIT
// What a downstream user writes: a scripted robot drives into the wall and into a
// resting robot, and the test checks the contact log and the halted motion.
#include <gtest/gtest.h>

#include <bristle/behaviors/scripted.h>
#include <bristle/engine/world.h>

#include <cmath>
#include <numbers>

namespace {

bristle::ControllerFactory Script(double speed) {
  return [speed](const bristle::ControllerContext& context) -> std::unique_ptr<bristle::Controller> {
    // Robot 1 drives; every other robot stands.
    const double v = context.uid == 1 ? speed : 0.0;
    return std::make_unique<bristle::ScriptedController>(std::vector<bristle::ScriptStep>{{1, {v, 0.0}}});
  };
}

TEST(MyContacts, RobotStopsAtTheLeftWallAndTheLogSaysSo) {
  const std::vector<bristle::Pose> poses{{1.0, 5.0, std::numbers::pi}};
  bristle::World world(bristle::WorldDef{}, poses, Script(0.1));
  for (int round = 0; round < 30; ++round) world.Step();
  EXPECT_NEAR(world.Robots()[0].x, 0.125, 0.01);
  ASSERT_EQ(world.Contacts().Events().size(), 1U);
  EXPECT_EQ(world.Contacts().Events()[0].kind, bristle::ContactKind::Wall);
  EXPECT_EQ(world.Contacts().Events()[0].wall, bristle::WallSide::Left);
}

TEST(MyContacts, RestingRobotIsNotShoved) {
  const std::vector<bristle::Pose> poses{{4.0, 5.0, 0.0}, {5.0, 5.0, 0.0}};
  bristle::World world(bristle::WorldDef{}, poses, Script(0.1));
  for (int round = 0; round < 60; ++round) world.Step();
  EXPECT_LE(std::abs(world.Robots()[1].x - 5.0), 0.02);
  EXPECT_EQ(world.Contacts().RobotRobot(), 1);
}

}  // namespace
