// SPDX-License-Identifier: MIT
// Where and how fast contacts happen (contacts.csv x, y, approach_speed), jams, and robots.csv,
// checked against positions and speeds worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "bristle/engine/trace.h"
#include "bristle/engine/world.h"
#include "test_support.h"

namespace bristle {
namespace {
using test::kDeg;

// The skin Box2D keeps around polygons (b2_polygonRadius = 0.01 m) is 0.0025 room units: a wall's
// contact point lies within that of the wall, and a robot touches it that much early.
constexpr double kPointTolerance = 0.01;

TEST(ContactPoint, HeadOnIntoARestingRobot) {
  // Robot 1 drives from x = 4 at 0.1 per round at robot 2 resting at x = 5.5 (same y). The surfaces are
  // 1.5 - 0.25 = 1.25 apart: they meet after 12.5 rounds (in round 13), robot 1's centre at 5.25, the
  // touching point at 5.25 + 0.125 = 5.375, closing at robot 1's full speed 0.1.
  const std::vector<Pose> poses{{4.0, 5.0, 0.0}, {5.5, 5.0, 0.0}};
  World world(test::Def(), poses, test::Commands({{0.1, 0.0}, {0.0, 0.0}}));
  for (int round = 0; round < 20; ++round) world.Step();
  ASSERT_EQ(world.Contacts().Events().size(), 1U);
  const ContactEvent& event = world.Contacts().Events()[0];
  EXPECT_EQ(event.kind, ContactKind::Robot);
  EXPECT_EQ(event.begin_round, 13);
  EXPECT_NEAR(event.x, 5.375, kPointTolerance);
  EXPECT_NEAR(event.y, 5.0, 1e-4);
  EXPECT_NEAR(event.approach_speed, 0.1, 0.005);
}

TEST(ContactPoint, TwoRobotsHeadOnMeetHalfway) {
  // Both drive at 0.1 from x = 4 and x = 6: they meet at x = 5 in round 9 (1.75 / 0.2 = 8.75 rounds), closing at 0.2.
  const std::vector<Pose> poses{{4.0, 5.0, 0.0}, {6.0, 5.0, std::numbers::pi}};
  World world(test::Def(), poses, test::Everyone({0.1, 0.0}));
  for (int round = 0; round < 12; ++round) world.Step();
  ASSERT_EQ(world.Contacts().Events().size(), 1U);
  const ContactEvent& event = world.Contacts().Events()[0];
  EXPECT_EQ(event.begin_round, 9);
  EXPECT_NEAR(event.x, 5.0, 1e-3);
  EXPECT_NEAR(event.y, 5.0, 1e-4);
  EXPECT_NEAR(event.approach_speed, 0.2, 0.01);
}

TEST(ContactPoint, WallAtFortyFiveDegrees) {
  // From (5, 1) heading -45 degrees at 0.1 per round: the robot's lowest point reaches y = 0 when its centre
  // has dropped 0.875, after 0.875 * sqrt(2) = 1.237 of travel (round 13), when x = 5 + 0.875 = 5.875. The
  // normal (vertical) part of its velocity is 0.1 sin 45 = 0.0707.
  const std::vector<Pose> poses{{5.0, 1.0, -45.0 * kDeg}};
  World world(test::Def(), poses, test::Everyone({0.1, 0.0}));
  for (int round = 0; round < 16; ++round) world.Step();
  ASSERT_GE(world.Contacts().Events().size(), 1U);
  const ContactEvent& event = world.Contacts().Events()[0];
  EXPECT_EQ(event.kind, ContactKind::Wall);
  EXPECT_EQ(event.wall, WallSide::Bottom);
  EXPECT_EQ(event.begin_round, 13);
  EXPECT_NEAR(event.x, 5.875, kPointTolerance);
  EXPECT_NEAR(event.y, 0.0, kPointTolerance);
  EXPECT_NEAR(event.approach_speed, 0.1 * std::sin(45.0 * kDeg), 0.005);
}

TEST(ContactPoint, CsvAppendsThePointAndSpeedAfterTheOldColumns) {
  const std::vector<Pose> poses{{1.0, 3.0, std::numbers::pi}};
  World world(test::Def(), poses, test::Everyone({0.1, 0.0}));
  for (int round = 0; round < 12; ++round) world.Step();
  std::ostringstream out;
  WriteContactsCsv(world.Contacts(), out);
  std::istringstream lines(out.str());
  std::string header;
  std::string row;
  std::getline(lines, header);
  std::getline(lines, row);
  EXPECT_EQ(header, "begin_round,end_round,a,b,kind,peak_impulse,x,y,approach_speed");
  // Still touching, so end_round is empty; the point is on the left wall at the robot's y.
  EXPECT_EQ(row.rfind("9,,1,left,wall,", 0), 0U) << row;
  std::vector<std::string> fields;
  std::istringstream split(row);
  for (std::string field; std::getline(split, field, ',');) fields.push_back(field);
  ASSERT_EQ(fields.size(), 9U) << row;
  EXPECT_NEAR(std::stod(fields[6]), 0.0, kPointTolerance);
  EXPECT_NEAR(std::stod(fields[7]), 3.0, 1e-4);
  EXPECT_NEAR(std::stod(fields[8]), 0.1, 0.005);
}

TEST(Jams, ARobotBlockedByARestingRobotIsJammedEveryRoundAfterItArrives) {
  // Robot 1 reaches robot 2 in round 13 (moving 0.05 of its 0.1 then: not jammed); from round 14 on it drives
  // but cannot move: rounds 14..40 are 27 jammed rounds. Robot 2 never drives, so it is never jammed.
  const std::vector<Pose> poses{{4.0, 5.0, 0.0}, {5.5, 5.0, 0.0}};
  World world(test::Def(), poses, test::Commands({{0.1, 0.0}, {0.0, 0.0}}));
  for (int round = 0; round < 40; ++round) world.Step();
  const ContactLog& log = world.Contacts();
  EXPECT_EQ(log.JamRoundsFor(1), 27);
  EXPECT_EQ(log.JamRoundsFor(2), 0);
  EXPECT_EQ(log.JamRounds(), 27);
  EXPECT_EQ(log.TouchingCount(1), 1);
  EXPECT_EQ(log.ContactRoundsFor(1, world.Round()), 27);
  EXPECT_NEAR(world.PathLength(1), 1.25, 0.01);
  EXPECT_NEAR(world.PathLength(2), 0.0, 0.002);
}

TEST(Jams, SlidingAlongAWallStandingStillAndAStuckMotorAreNotJams) {
  // Robot 1 slides along the left wall at 45 degrees (0.07 per round), robot 2 stands against the right wall,
  // robot 3 drives with a stuck motor in open space: none is a jam (moving, not driving, or not touching).
  const std::vector<Pose> poses{{0.6, 2.0, 135.0 * kDeg}, {9.875, 5.0, 0.0}, {5.0, 5.0, 0.0}};
  WorldDef def = test::Def();
  def.faults.stuck = {3};
  World world(def, poses, test::Commands({{0.1, 0.0}, {0.0, 0.0}, {0.1, 0.0}}));
  for (int round = 0; round < 30; ++round) world.Step();
  EXPECT_GE(world.Contacts().CountFor(1), 1);
  EXPECT_EQ(world.Contacts().JamRounds(), 0);
  EXPECT_NEAR(world.Robots()[2].x, 5.0, 1e-4);
}

TEST(Jams, RobotsCsvHasOneRowPerRobotWithItsTotals) {
  const std::vector<Pose> poses{{4.0, 5.0, 0.0}, {5.5, 5.0, 0.0}};
  World world(test::Def(), poses, test::Commands({{0.1, 0.0}, {0.0, 0.0}}));
  for (int round = 0; round < 40; ++round) world.Step();
  std::ostringstream out;
  WriteRobotsCsv(world, out);
  std::istringstream lines(out.str());
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "uid,contacts,contact_rounds,jam_rounds,path_length");
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("1,1,27,27,1.2", 0), 0U) << line;
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("2,1,27,0,", 0), 0U) << line;
  EXPECT_FALSE(std::getline(lines, line));
}

}  // namespace
}  // namespace bristle
