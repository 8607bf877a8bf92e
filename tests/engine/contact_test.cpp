// SPDX-License-Identifier: MIT
// Contacts (paper II.B): motion into an obstruction halts, motion along it and rotation go on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "bristle/engine/world.h"
#include "test_support.h"

namespace bristle {
namespace {
using test::kDeg;

constexpr double kRadius = 0.125;

// A robot driving at the left wall (x = 0) with `incidence_deg` between its heading and the wall's inward normal.
struct SlideCase {
  double incidence_deg;
};
class WallSlide : public ::testing::TestWithParam<SlideCase> {};

TEST_P(WallSlide, HaltsIntoTheWallAndKeepsTheComponentAlongIt) {
  const double incidence = GetParam().incidence_deg * kDeg;
  // Heading pi means straight at x = 0; rotating by the incidence angle turns it towards +y.
  const double heading = std::numbers::pi - incidence;
  // At 90 degrees the robot starts brushing the wall, so it slides along it in contact.
  const double start_x = GetParam().incidence_deg >= 90.0 ? kRadius + 0.002 : 0.6;
  const std::vector<Pose> poses{{start_x, 5.0, heading}};
  World world(test::Def(), poses, test::Everyone({0.1, 0.0}));
  for (int round = 0; round < 20; ++round) world.Step();
  const RobotState before = world.Robots()[0];
  for (int round = 0; round < 10; ++round) {
    world.Step();
    ASSERT_GE(world.Robots()[0].x, kRadius - 0.01) << "into the wall";
  }
  const RobotState& after = world.Robots()[0];
  const double along = (after.y - before.y) / 10.0;
  const double expected = 0.1 * std::sin(incidence);
  EXPECT_NEAR(after.x, kRadius, 0.01) << "resting against the wall";
  // Coulomb friction (0.1) against the wall costs at most about 10% of the along-wall speed.
  EXPECT_GE(along, 0.85 * expected - 1e-4);
  EXPECT_LE(along, expected + 1e-4);
  EXPECT_NEAR(after.heading, before.heading, 0.5 * kDeg) << "contact must not spin the robot";
}

INSTANTIATE_TEST_SUITE_P(Incidence, WallSlide, ::testing::Values(SlideCase{0.0}, SlideCase{45.0}, SlideCase{90.0}));

TEST(Contact, RobotAgainstAWallCanStillTurn) {
  const std::vector<Pose> poses{{0.6, 5.0, std::numbers::pi}};
  World world(test::Def(), poses, test::Everyone({0.1, 10.0 * kDeg}));
  for (int round = 0; round < 5; ++round) world.Step();
  const double heading = world.Robots()[0].heading;
  world.Step();
  EXPECT_NEAR(std::remainder(world.Robots()[0].heading - heading, 2.0 * std::numbers::pi), 10.0 * kDeg, 1.0 * kDeg);
}

TEST(Contact, CornerHoldsARobotDrivingIntoIt) {
  const std::vector<Pose> poses{{1.0, 1.0, -135.0 * kDeg}};
  World world(test::Def(), poses, test::Everyone({0.1, 0.0}));
  for (int round = 0; round < 40; ++round) world.Step();
  const RobotState& robot = world.Robots()[0];
  EXPECT_NEAR(robot.x, kRadius, 0.01);
  EXPECT_NEAR(robot.y, kRadius, 0.01);
  EXPECT_GE(robot.x, kRadius - 0.01);
  EXPECT_GE(robot.y, kRadius - 0.01);
}

TEST(Contact, HeadOnRobotsStopWithoutPassingOrOverlapping) {
  const std::vector<Pose> poses{{4.0, 5.0, 0.0}, {6.0, 5.0, std::numbers::pi}};
  World world(test::Def(), poses, test::Everyone({0.1, 0.0}));
  for (int round = 0; round < 40; ++round) {
    world.Step();
    ASSERT_LT(world.Robots()[0].x, world.Robots()[1].x) << "robots passed through each other";
  }
  const auto robots = world.Robots();
  EXPECT_NEAR(robots[1].x - robots[0].x, 0.25, 0.01);
  EXPECT_NEAR(robots[0].y, 5.0, 0.01);
  EXPECT_NEAR(robots[1].y, 5.0, 0.01);
  EXPECT_LE(test::WorstOverlap(world), 0.01);
}

TEST(Contact, GlancingRobotsSlidePastEachOther) {
  // Offset by 0.15 < diameter: they touch, deflect and go on.
  const std::vector<Pose> poses{{4.0, 5.0, 0.0}, {6.0, 5.15, std::numbers::pi}};
  World world(test::Def(), poses, test::Everyone({0.1, 0.0}));
  for (int round = 0; round < 40; ++round) world.Step();
  const auto robots = world.Robots();
  EXPECT_GT(robots[0].x, 6.0) << "robot 1 should have got past";
  EXPECT_LT(robots[1].x, 4.0) << "robot 2 should have got past";
  EXPECT_GE(world.Contacts().RobotRobot(), 1);
  EXPECT_LE(test::WorstOverlap(world), 0.01);
}

// A robot driving into a resting robot from behind, from the side and head-on for 50 rounds.
struct PushCase {
  double pusher_x, pusher_y, pusher_heading_deg;
};
class RestingPush : public ::testing::TestWithParam<PushCase> {};

TEST_P(RestingPush, DefaultFrictionHoldsTheRestingRobot) {
  const PushCase c = GetParam();
  const std::vector<Pose> poses{{5.0, 5.0, 0.0}, {c.pusher_x, c.pusher_y, c.pusher_heading_deg * kDeg}};
  World world(test::Def(), poses, test::Commands({{0.0, 0.0}, {0.1, 0.0}}));
  // The pusher starts 0.35 from contact: 4 rounds to arrive, then 50 rounds of pushing.
  for (int round = 0; round < 54; ++round) world.Step();
  const RobotState& rest = world.Robots()[0];
  EXPECT_LE(std::hypot(rest.x - 5.0, rest.y - 5.0), 0.02);
  EXPECT_GE(world.Contacts().RobotRobot(), 1) << "the pusher never arrived";
}

INSTANTIATE_TEST_SUITE_P(Directions, RestingPush,
                         ::testing::Values(PushCase{4.4, 5.0, 0.0}, PushCase{5.0, 4.4, 90.0}, PushCase{5.6, 5.0, 180.0}));

TEST(Contact, GroundFrictionBelowOneLetsARobotShoveAnother) {
  WorldDef def = test::Def();
  def.physics.ground_friction = 0.5;
  const std::vector<Pose> poses{{5.0, 5.0, 0.0}, {4.4, 5.0, 0.0}};
  World world(def, poses, test::Commands({{0.0, 0.0}, {0.1, 0.0}}));
  for (int round = 0; round < 54; ++round) world.Step();
  EXPECT_GT(world.Robots()[0].x - 5.0, 1.0) << "a weak hold must give way";
}

TEST(Contact, NoTunnellingThroughWallsAtFullSpeed) {
  std::vector<Pose> poses;
  for (int i = 0; i < 8; ++i) poses.push_back({0.5 + i * 1.2, 0.5 + i * 1.2, i * 45.0 * kDeg});
  World world(test::Def(), poses, test::Everyone({0.1, 0.0}));
  for (int round = 0; round < 200; ++round) {
    world.Step();
    ASSERT_TRUE(test::AllInside(world)) << "round " << world.Round();
    ASSERT_LE(test::WorstOverlap(world), 0.02) << "round " << world.Round();
  }
}

// Drives for `drive_rounds`, then stands still so that contacts resolve.
class DriveThenStop final : public Controller {
 public:
  DriveThenStop(Command drive, std::int64_t drive_rounds) : m_drive(drive), m_driveRounds(drive_rounds) {}
  Decision Decide(const Perception& perception) override {
    return {perception.Round() <= m_driveRounds ? m_drive : Command{}, Status::Scripted};
  }

 private:
  Command m_drive;
  std::int64_t m_driveRounds;
};

TEST(ContactStress, FourHundredRobotsPackedInTheRoomStayValid) {
  const WorldDef def = test::Def();
  const auto poses = RandomPlacement(def, 400, 7);
  World world(def, poses, [](const ControllerContext& context) -> std::unique_ptr<Controller> {
    // Mixed turns so that robots cross each other's paths.
    return std::make_unique<DriveThenStop>(Command{0.1, ((context.uid % 7) - 3.0) * 3.0 * kDeg}, 200);
  });
  double worst_driving = 0.0;
  for (int round = 0; round < 200; ++round) {
    world.Step();
    ASSERT_TRUE(test::AllInside(world)) << "round " << world.Round();
    worst_driving = std::max(worst_driving, test::WorstOverlap(world));
  }
  // While 400 robots push into each other, transient overlaps stay a few hundredths.
  EXPECT_LE(worst_driving, 0.04);
  for (int round = 0; round < 10; ++round) world.Step();
  EXPECT_LE(test::WorstOverlap(world), 0.01) << "overlap after contacts resolve";
  EXPECT_EQ(world.Robots().size(), 400U);
}

TEST(ContactStress, FiftyRobotsDrivingAtOneCornerStayValid) {
  std::vector<Pose> poses;
  for (int i = 0; i < 50; ++i) {
    const double x = 1.0 + (i % 10) * 0.8;
    const double y = 5.0 + (i / 10) * 0.8;
    poses.push_back({x, y, std::atan2(-y, -x)});
  }
  World world(test::Def(), poses, [](const ControllerContext&) -> std::unique_ptr<Controller> {
    return std::make_unique<DriveThenStop>(Command{0.1, 0.0}, 300);
  });
  for (int round = 0; round < 300; ++round) {
    world.Step();
    ASSERT_TRUE(test::AllInside(world)) << "round " << world.Round();
    ASSERT_LE(test::WorstOverlap(world), 0.04) << "round " << world.Round();
  }
  for (int round = 0; round < 10; ++round) world.Step();
  EXPECT_LE(test::WorstOverlap(world), 0.01);
  // The pile reached the corner.
  double nearest = 1e9;
  for (const RobotState& robot : world.Robots()) nearest = std::min(nearest, std::hypot(robot.x, robot.y));
  EXPECT_LT(nearest, 0.2);
}

TEST(ContactEvents, WallContactBeginsAndEndsInTheExpectedRounds) {
  // Edge at 1.0 - 0.125 = 0.875 from the wall at 0.1 per round: touches during round 9.
  // From round 20 it turns away (heading pi -> pi/2 over 9 rounds) and leaves the wall.
  const std::vector<Pose> poses{{1.0, 5.0, std::numbers::pi}};
  World world(test::Def(), poses, [](const ControllerContext&) -> std::unique_ptr<Controller> {
    return std::make_unique<test::LambdaController>([](const Perception& p) {
      return p.Round() < 20 ? Command{0.1, 0.0} : Command{0.1, -10.0 * kDeg};
    });
  });
  for (int round = 0; round < 40; ++round) world.Step();
  const auto events = world.Contacts().Events();
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].kind, ContactKind::Wall);
  EXPECT_EQ(events[0].wall, WallSide::Left);
  EXPECT_EQ(events[0].a, 1U);
  EXPECT_EQ(events[0].begin_round, 9);
  EXPECT_GE(events[0].end_round, 20);
  EXPECT_LE(events[0].end_round, 30);
  EXPECT_GT(events[0].peak_impulse, 0.0);
  EXPECT_EQ(world.Contacts().RobotWall(), 1);
  EXPECT_EQ(world.Contacts().CountFor(1), 1);
  EXPECT_EQ(world.Contacts().OpenCount(), 0U);
}

TEST(ContactEvents, RobotContactNamesThePairAndStaysOpenWhileTouching) {
  // Gap 2.0 - 0.25 = 1.75 closing at 0.2 per round: touching during round 9.
  const std::vector<Pose> poses{{4.0, 5.0, 0.0}, {6.0, 5.0, std::numbers::pi}, {1.0, 1.0, 0.0}};
  World world(test::Def(), poses, test::Commands({{0.1, 0.0}, {0.1, 0.0}, {0.0, 0.0}}));
  for (int round = 0; round < 20; ++round) world.Step();
  const auto events = world.Contacts().Events();
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].kind, ContactKind::Robot);
  EXPECT_EQ(events[0].a, 1U);
  EXPECT_EQ(events[0].b, 2U);
  EXPECT_EQ(events[0].begin_round, 9);
  EXPECT_EQ(events[0].end_round, -1) << "still pushing against each other";
  EXPECT_EQ(world.Contacts().CountFor(1), 1);
  EXPECT_EQ(world.Contacts().CountFor(2), 1);
  EXPECT_EQ(world.Contacts().CountFor(3), 0);
  EXPECT_EQ(world.Contacts().OpenCount(), 1U);
}

// Robot 1 stands still while four robots drive into it from four sides, push, then turn away one
// at a time (3, 2, 5, 4). Every contact is listed under robot 1 (the lower UID), so its list
// holds four open contacts at once, and each must end in the round its robot leaves: an end
// removes an entry from the middle of the list, not only its last (the test fails if Ended only
// drops the last entry). (In the default step three of them bounce on impact in round 3: a contact
// that begins, ends and begins again in that round, so entries also leave and rejoin the list.)
TEST(ContactEvents, FourContactsOfOneRobotOpenTogetherAndEachEndsWhenItsRobotLeaves) {
  const std::vector<Pose> poses{{5.0, 5.0, 0.0},
                                {5.5, 5.0, std::numbers::pi},
                                {5.0, 5.5, -std::numbers::pi / 2.0},
                                {4.5, 5.0, 0.0},
                                {5.0, 4.5, std::numbers::pi / 2.0}};
  const std::vector<std::int64_t> turn_from{0, 10, 5, 20, 15};  // by robot index; 0: never
  const ControllerFactory factory = [&turn_from](const ControllerContext& context) -> std::unique_ptr<Controller> {
    const std::int64_t from = turn_from.at(context.uid - 1);
    return std::make_unique<test::LambdaController>([from](const Perception& perception) -> Command {
      if (from == 0) return {0.0, 0.0};
      const std::int64_t round = perception.Round();
      if (round < from) return {0.1, 0.0};                     // drive into robot 1 and push
      if (round < from + 18) return {0.0, 10.0 * test::kDeg};  // turn about, still touching
      return {0.1, 0.0};                                       // leave
    });
  };
  World world(test::Def(), poses, factory);
  std::int64_t most_touching = 0;  // robot 1's most open contacts after any round
  for (int round = 1; round <= 45; ++round) {
    world.Step();
    most_touching = std::max(most_touching, world.Contacts().TouchingCount(1));
  }
  EXPECT_EQ(most_touching, 4) << "all four at once";
  std::map<Uid, ContactEvent> last;  // each partner's last contact
  for (const ContactEvent& event : world.Contacts().Events()) {
    EXPECT_EQ(event.kind, ContactKind::Robot);
    EXPECT_EQ(event.a, 1U);
    EXPECT_NE(event.end_round, -1) << "robot " << event.b << ": every contact ended";
    last[event.b] = event;
  }
  ASSERT_EQ(last.size(), 4U);
  for (const Uid b : {2U, 3U, 4U, 5U}) {
    EXPECT_EQ(last[b].begin_round, 3) << "robot " << b;
    // Robot b turns for 18 rounds from turn_from, then drives off: the contact ends that round.
    EXPECT_EQ(last[b].end_round, turn_from[b - 1] + 18) << "robot " << b;
    EXPECT_GT(last[b].peak_impulse, 0.0) << "robot " << b << " pushed";
  }
  EXPECT_EQ(world.Contacts().OpenCount(), 0U);
  EXPECT_EQ(world.Contacts().TouchingCount(1), 0);
}

}  // namespace
}  // namespace bristle
