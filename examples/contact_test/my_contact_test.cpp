// SPDX-License-Identifier: MIT
// What a downstream user writes: a scripted robot drives into the wall, along it and into a
// resting robot, and the tests check the contact log and the motion with bristle::testing.
#include <gtest/gtest.h>

#include <bristle/behaviors/scripted.h>
#include <bristle/engine/world.h>
#include <bristle/testing/contacts.h>

#include <cmath>
#include <numbers>

namespace {

namespace bt = bristle::testing;

bristle::ControllerFactory Script(double speed) {
  return [speed](const bristle::ControllerContext& context) -> std::unique_ptr<bristle::Controller> {
    // Robot 1 drives; every other robot stands.
    const double v = context.uid == 1 ? speed : 0.0;
    return std::make_unique<bristle::ScriptedController>(std::vector<bristle::ScriptStep>{{1, {v, 0.0}}});
  };
}

// Runs `world` for `rounds` rounds and returns every robot's trajectory from round 0.
bt::Trajectory RunRecorded(bristle::World& world, std::int64_t rounds) {
  bt::Trajectory trajectory;
  bristle::Observer* observers[] = {&trajectory};
  bristle::RunRounds(world, rounds, observers);
  return trajectory;
}

TEST(MyContacts, RobotStopsAtTheLeftWallAndTheLogSaysSo) {
  const std::vector<bristle::Pose> poses{{1.0, 5.0, std::numbers::pi}};
  bristle::World world(bristle::WorldDef{}, poses, Script(0.1));
  const bt::Trajectory trajectory = RunRecorded(world, 30);
  // 0.875 to go at 0.1 per round: the contact begins in round 9.
  EXPECT_TRUE(bt::WallContactBegan(world, trajectory, 1, "left", {8, 10}));
  EXPECT_TRUE(bt::NoOverlap(trajectory, 0.01));
  EXPECT_NEAR(world.Robots()[0].x, 0.125, 0.01);
  ASSERT_EQ(world.Contacts().Events().size(), 1U);
  EXPECT_NEAR(world.Contacts().Events()[0].y, 5.0, 0.01);  // where it touched
}

TEST(MyContacts, RobotAtAnAngleHaltsAgainstTheWallAndSlidesAlongIt) {
  const std::vector<bristle::Pose> poses{{0.6, 2.0, 0.75 * std::numbers::pi}};
  bristle::World world(bristle::WorldDef{}, poses, Script(0.1));
  const bt::Trajectory trajectory = RunRecorded(world, 30);
  // 0.1 sin 45 = 0.07 per round along the wall once it is there (round 7 on).
  EXPECT_TRUE(bt::HaltedWhileSliding(trajectory, 1, bt::Obstruction::Wall("left"), {10, 30}, 0.05));
}

TEST(MyContacts, RestingRobotIsNotShoved) {
  const std::vector<bristle::Pose> poses{{4.0, 5.0, 0.0}, {5.0, 5.0, 0.0}};
  bristle::World world(bristle::WorldDef{}, poses, Script(0.1));
  const bt::Trajectory trajectory = RunRecorded(world, 60);
  EXPECT_TRUE(bt::ContactBegan(world, trajectory, 1, 2, {7, 9}));
  EXPECT_TRUE(bt::NotShoved(world, trajectory, 2, {0, 60}, 0.02));
  EXPECT_TRUE(bt::NoOverlap(trajectory, 0.01));
  EXPECT_EQ(world.Contacts().RobotRobot(), 1);
}

}  // namespace
