// SPDX-License-Identifier: MIT
// physics.regions: the room is several Box2D worlds (vertical strips) stepped in parallel. Robots
// that can meet within a round are stepped in one world, contacts a move between worlds carries
// along are continued in the log, and the result is the same bits on any thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bristle/engine/world.h"
#include "room_physics.h"
#include "test_support.h"

namespace bristle {
namespace {
using test::kDeg;

WorldDef RegionsDef(int regions) {
  WorldDef def;
  def.physics.regions = regions;
  return def;
}

// The contact events between robots `uid` and `other`.
int EventsBetween(const World& world, Uid uid, Uid other) {
  int events = 0;
  for (const ContactEvent& event : world.Contacts().Events()) {
    if (event.kind == ContactKind::Robot && event.a == std::min(uid, other) && event.b == std::max(uid, other))
      ++events;
  }
  return events;
}

// The contact events of robot `uid` with any wall.
int WallEvents(const World& world, Uid uid) {
  int events = 0;
  for (const ContactEvent& event : world.Contacts().Events()) {
    if (event.kind == ContactKind::Wall && event.a == uid) ++events;
  }
  return events;
}

TEST(Regions, RobotsStartInTheWorldOfTheirStrip) {
  const WorldDef def = RegionsDef(2);
  const std::vector<Pose> poses{{2.0, 5.0, 0.0}, {7.0, 5.0, 0.0}, {4.9, 1.0, 0.0}};
  detail::RoomPhysics room;
  room.Populate(def, poses);
  ASSERT_EQ(room.Regions(), 2U);
  EXPECT_EQ(room.RegionOf(0), 0U);
  EXPECT_EQ(room.RegionOf(1), 1U);
  EXPECT_EQ(room.RegionOf(2), 0U);
  // Four walls each, and every robot with its control body in its own world.
  EXPECT_EQ(room.Box2d(0).GetBodyCount(), 4 + 2 * 2);
  EXPECT_EQ(room.Box2d(1).GetBodyCount(), 4 + 2 * 1);
  EXPECT_EQ(room.JointCount(), 3U);
}

// 0.3 apart across the strip edge, so they can meet within the round: one world takes both (a tie
// of wishes goes to the lower region).
TEST(Regions, RobotsThatCanMeetAreSteppedInOneWorld) {
  const WorldDef def = RegionsDef(2);
  const std::vector<Pose> poses{{4.9, 5.0, 0.0}, {5.2, 5.0, 180.0 * kDeg}};
  detail::RoomPhysics room;
  room.Populate(def, poses);
  ASSERT_NE(room.RegionOf(0), room.RegionOf(1));
  const std::vector<Command> commands{{0.1, 0.0}, {0.1, 0.0}};
  for (int round = 0; round < 5; ++round) {
    room.Round(def.physics, commands);
    EXPECT_EQ(room.RegionOf(0), 0U);
    EXPECT_EQ(room.RegionOf(1), 0U);
  }
  EXPECT_EQ(room.Migrations(), 1U);
  EXPECT_EQ(room.RegionMisses(), 0U);
  // Driving head-on, they halt at each other rather than pass through.
  EXPECT_GE(room.PoseOf(1).x - room.PoseOf(0).x, 0.25 - 0.01);
}

// A robot stays in its world while within kStripHysteresis (0.5) of its strip, and moves beyond it.
TEST(Regions, ARobotMovesWorldOnlyWellPastItsStripEdge) {
  for (const int rounds : {4, 7}) {
    WorldDef def = RegionsDef(2);
    const std::vector<Pose> poses{{5.1, 5.0, 180.0 * kDeg}};
    World world(def, poses, [rounds](const ControllerContext&) -> std::unique_ptr<Controller> {
      return std::make_unique<test::LambdaController>([rounds](const Perception& p) {
        return Command{p.Round() <= rounds ? 0.1 : 0.0, 0.0};
      });
    });
    for (int round = 0; round < 12; ++round) world.Step();
    EXPECT_NEAR(world.Robots()[0].x, 5.1 - 0.1 * rounds, 0.01);
    EXPECT_EQ(world.Migrations(), rounds == 4 ? 0U : 1U) << "x = " << world.Robots()[0].x;
  }
}

// A lone robot driving straight across the strip edge changes worlds with its exact pose: with
// nothing to touch, its path is the one-world path to the bit, every round. (Its velocities are
// copied too, but a lone robot does not show it: the drive restores the commanded velocity within
// the first substep either way.)
TEST(Regions, ALoneRobotCrossingAStripEdgeFollowsTheOneWorldPathToTheBit) {
  for (const bool lazy : {false, true}) {
    std::vector<std::uint64_t> hashes[2];
    std::uint64_t migrations[2] = {0, 0};
    for (const int regions : {1, 2}) {
      WorldDef def = RegionsDef(regions);
      def.physics.lazy_joints = lazy;
      const std::vector<Pose> poses{{4.0, 5.0, 0.0}};
      World world(def, poses, test::Everyone({0.1, 0.0}));
      for (int round = 0; round < 30; ++round) {
        world.Step();
        hashes[regions - 1].push_back(world.StateHash());
      }
      migrations[regions - 1] = world.Migrations();
    }
    EXPECT_EQ(hashes[0], hashes[1]) << "lazy " << lazy;
    EXPECT_EQ(migrations[1], 1U) << "it crossed x = 5.5 once";
  }
}

// A robot slides along the bottom wall (heading 3 degrees into it) from strip 0 into strip 1: it
// changes world with its wall contact touching, and the log keeps one contact, as in one world.
TEST(Regions, AWallContactCarriedIntoAnotherWorldIsContinued) {
  for (const int regions : {1, 2}) {
    WorldDef def = RegionsDef(regions);
    const std::vector<Pose> poses{{3.5, 0.125, -3.0 * kDeg}};
    World world(def, poses, test::Everyone({0.1, 0.0}));
    for (int round = 0; round < 30; ++round) world.Step();
    EXPECT_GT(world.Robots()[0].x, 5.6) << "regions " << regions;
    EXPECT_EQ(WallEvents(world, 1), 1) << "regions " << regions;
    EXPECT_EQ(world.Contacts().OpenCount(), 1U) << "regions " << regions;
    EXPECT_EQ(world.Migrations(), regions == 1 ? 0U : 1U);
  }
}

// A (uid 1) pushes B (uid 2), standing, in strip 0; C, D and E drive in from strip 1. When the five
// can meet, three want world 1 and two world 0: A and B move with their contact touching, which
// the log continues (one A-B contact, still open, as in one world).
TEST(Regions, ARobotContactCarriedIntoAnotherWorldIsContinued) {
  for (const int regions : {1, 2}) {
    WorldDef def = RegionsDef(regions);
    const std::vector<Pose> poses{{4.0, 5.0, 0.0},
                                  {4.25, 5.0, 0.0},
                                  {5.2, 5.0, 180.0 * kDeg},
                                  {5.2, 5.3, 180.0 * kDeg},
                                  {5.2, 4.7, 180.0 * kDeg}};
    const std::vector<Command> commands{{0.1, 0.0}, {0.0, 0.0}, {0.1, 0.0}, {0.1, 0.0}, {0.1, 0.0}};
    World world(def, poses, test::Commands(commands));
    for (int round = 0; round < 6; ++round) world.Step();
    EXPECT_EQ(EventsBetween(world, 1, 2), 1) << "regions " << regions;
    for (const ContactEvent& event : world.Contacts().Events()) {
      if (event.kind == ContactKind::Robot && event.a == 1 && event.b == 2) {
        EXPECT_EQ(event.end_round, -1) << "regions " << regions;
        EXPECT_EQ(event.begin_round, 1) << "regions " << regions;
      }
    }
    EXPECT_NEAR(world.Robots()[1].x, 4.25, 0.02) << "B was shoved, regions " << regions;
    EXPECT_EQ(world.Migrations(), regions == 1 ? 0U : 2U);
  }
}

// A free margin of -0.19 lets the split join only robots 0.26 apart: two robots driving head-on
// across the strip edge come within a round of each other unjoined, pass into each other in two
// worlds, and the next round counts the miss (and joins them, so Box2D pushes them apart).
TEST(Regions, AMissIsCounted) {
  for (const double margin : {0.05, -0.19}) {
    const WorldDef def = RegionsDef(2);
    const std::vector<Pose> poses{{4.5, 5.0, 0.0}, {5.45, 5.0, 180.0 * kDeg}};
    detail::RoomPhysics room;
    room.Populate(def, poses);
    room.SetFreeMargin(margin);
    const std::vector<Command> commands{{0.1, 0.0}, {0.1, 0.0}};
    for (int round = 0; round < 10; ++round) room.Round(def.physics, commands);
    if (margin > 0.0) {
      EXPECT_EQ(room.RegionMisses(), 0U);
    } else {
      EXPECT_GE(room.RegionMisses(), 1U);
    }
  }
}

// A dense crowd (300 robots in a 12 x 12 room) driving arcs: robots change worlds, none is missed, and one thread or
// two (regions 2 and 3) give the same bits and the same contact log.
TEST(Regions, SameBitsOnOneThreadOrTwo) {
  for (const int regions : {2, 3}) {
    std::vector<std::uint64_t> hashes[2];
    std::vector<ContactEvent> logs[2];
    std::uint64_t migrations[2] = {0, 0};
    for (const int threads : {1, 2}) {
      WorldDef def = RegionsDef(regions);
      def.threads = threads;
      def.room_size = 12.0;
      const auto poses = RandomPlacement(def, 300, 5);
      World world(def, poses, [](const ControllerContext& context) -> std::unique_ptr<Controller> {
        return std::make_unique<test::FixedController>(Command{0.1, (context.uid % 7 - 3.0) * kDeg});
      });
      for (int round = 0; round < 80; ++round) {
        world.Step();
        hashes[threads - 1].push_back(world.StateHash());
      }
      const auto events = world.Contacts().Events();
      logs[threads - 1].assign(events.begin(), events.end());
      migrations[threads - 1] = world.Migrations();
      EXPECT_EQ(world.RegionMisses(), 0U);
      EXPECT_LT(test::WorstOverlap(world), 0.03);
    }
    EXPECT_EQ(hashes[0], hashes[1]) << "regions " << regions;
    ASSERT_EQ(logs[0].size(), logs[1].size()) << "regions " << regions;
    for (std::size_t k = 0; k < logs[0].size(); ++k) {
      EXPECT_EQ(logs[0][k].a, logs[1][k].a);
      EXPECT_EQ(logs[0][k].b, logs[1][k].b);
      EXPECT_EQ(logs[0][k].kind, logs[1][k].kind);
      EXPECT_EQ(logs[0][k].wall, logs[1][k].wall);
      EXPECT_EQ(logs[0][k].begin_round, logs[1][k].begin_round);
      EXPECT_EQ(logs[0][k].end_round, logs[1][k].end_round);
      EXPECT_EQ(logs[0][k].peak_impulse, logs[1][k].peak_impulse);
      EXPECT_EQ(logs[0][k].x, logs[1][k].x);
      EXPECT_EQ(logs[0][k].y, logs[1][k].y);
      EXPECT_EQ(logs[0][k].approach_speed, logs[1][k].approach_speed);
    }
    EXPECT_GT(migrations[0], 0U) << "the crowd never changed worlds, so the test shows nothing";
    EXPECT_EQ(migrations[0], migrations[1]);
  }
}

}  // namespace
}  // namespace bristle
