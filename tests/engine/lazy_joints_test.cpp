// SPDX-License-Identifier: MIT
// physics.lazy_joints: a robot is tied to its control body by its friction joint only while Box2D
// has a contact for it; without one it is driven in closed form, and must never touch anything.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "bristle/engine/world.h"
#include "room_physics.h"
#include "test_support.h"

namespace bristle {
namespace {
using test::kDeg;

TEST(LazyJoints, LoneRobotDrivesTheJointsPath) {
  WorldDef def;
  const auto jointed = test::LoneChangingRobot(def);
  def.physics.lazy_joints = true;
  const auto lazy = test::LoneChangingRobot(def);
  // Float rounding only: Box2D warm-starts the joint's impulse, the closed form takes its sum.
  test::ExpectSamePath(*jointed, *lazy, 200, 1e-5);
}

// The robots (fixture tags are index + 1) tied to a control body now.
std::vector<std::uintptr_t> JointedRobots(detail::RoomPhysics& room) {
  std::vector<std::uintptr_t> robots;
  for (b2Joint* joint = room.Box2d().GetJointList(); joint != nullptr; joint = joint->GetNext()) {
    robots.push_back(joint->GetBodyB()->GetFixtureList()->GetUserData().pointer - 1);
  }
  std::sort(robots.begin(), robots.end());
  return robots;
}

TEST(LazyJoints, OnlyRobotsAboutToTouchSomethingHaveAJoint) {
  WorldDef def;
  def.physics.lazy_joints = true;
  // Robots 0 and 1 0.26 apart (a gap of 0.01); 2 and 3 0.29 apart (0.04: Box2D has a contact
  // for them, as their fattened boxes overlap, but they cannot touch within a substep); 4 alone in
  // the middle; 5 0.135 from a wall (a gap of 0.01).
  const std::vector<Pose> poses{{2.0, 2.0, 0.0},  {2.26, 2.0, 0.0}, {4.0, 4.0, 0.0},
                                {4.29, 4.0, 0.0}, {6.0, 6.0, 0.0},  {9.865, 5.0, 0.0}};
  detail::RoomPhysics room;
  room.Populate(def, poses);
  EXPECT_EQ(room.JointCount(), 0U) << "lazy joints are made in the first substep";
  const std::vector<Command> standing(poses.size(), Command{0.0, 0.0});
  room.Round(def.physics, standing);
  EXPECT_EQ(room.Box2d().GetContactCount(), 3) << "the two pairs and robot 5 with its wall";
  EXPECT_EQ(JointedRobots(room), (std::vector<std::uintptr_t>{0, 1, 5}));
  EXPECT_EQ(room.LazyMisses(), 0U);

  WorldDef jointed_def;
  detail::RoomPhysics jointed;
  jointed.Populate(jointed_def, poses);
  EXPECT_EQ(jointed.JointCount(), poses.size()) << "every robot has its joint by default";
}

// 150 robots wander in a 6 x 6 room for 120 rounds, meeting each other and the walls: joints are
// made and dropped as contacts come and go, and no robot without one ever touches anything.
TEST(LazyJoints, JointsComeAndGoInACrowdAndNoJointlessRobotTouches) {
  WorldDef def;
  def.room_size = 6.0;
  def.physics.lazy_joints = true;
  const std::vector<Pose> poses = RandomPlacement(def, 150, 11);
  std::vector<Command> commands;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    commands.push_back({0.1, (static_cast<double>(i % 9) - 4.0) * kDeg});
  }
  detail::RoomPhysics room;
  room.Populate(def, poses);
  std::size_t fewest = poses.size();
  std::size_t most = 0;
  int touching_rounds = 0;
  for (int round = 0; round < 120; ++round) {
    room.Round(def.physics, commands);
    fewest = std::min(fewest, room.JointCount());
    most = std::max(most, room.JointCount());
    bool touching = false;
    for (const b2Contact* c = room.Box2d().GetContactList(); c != nullptr; c = c->GetNext())
      touching |= c->IsTouching();
    touching_rounds += touching ? 1 : 0;
  }
  EXPECT_EQ(room.LazyMisses(), 0U);
  EXPECT_GT(touching_rounds, 100) << "the crowd must collide for the test to mean anything";
  EXPECT_LT(fewest, most) << "joints were made and dropped";
  EXPECT_GT(fewest, 0U);
  EXPECT_LT(most, poses.size()) << "some robot was always free of contacts";
}

}  // namespace
}  // namespace bristle
