// SPDX-License-Identifier: MIT
// Physics under stress: a shortened soak, a crowd near jamming and a pile-up in one corner.
// Each must keep every pose finite, every body inside the walls, no pair overlapping by more
// than a tenth of a diameter, and the robot count fixed (the soak command runs the long soak).
#include <gtest/gtest.h>

#include "stress_support.h"

namespace bristle::reliability {
namespace {

void ExpectValid(const WorldCheckReport& report) {
  EXPECT_TRUE(report.Valid()) << report.first_problem;
  EXPECT_EQ(report.non_finite, 0);
  EXPECT_EQ(report.outside, 0);
  EXPECT_EQ(report.overlapping, 0);
  EXPECT_EQ(report.count_changes, 0);
  ::testing::Test::RecordProperty("worst_overlap", std::to_string(report.worst_overlap));
  ::testing::Test::RecordProperty("worst_wall", std::to_string(report.worst_wall));
}

TEST(Stress, ShortSoakOfTwentyCirclingRobots) {
  std::int64_t rounds = 0;
  const WorldCheckReport report = RunChecked(SoakScenario(20, 20'000, 7), &rounds);
  EXPECT_EQ(rounds, 20'000);
  EXPECT_EQ(report.rounds, 20'000);
  ExpectValid(report);
}

TEST(Stress, ThousandRobotsInTheTenByTenRoom) {
  std::int64_t rounds = 0;
  const WorldCheckReport report = RunChecked(CrowdScenario(1000, 150), &rounds);
  EXPECT_EQ(rounds, 150);
  ExpectValid(report);
}

TEST(Stress, FiftyRobotsDrivingIntoOneCorner) {
  std::int64_t rounds = 0;
  const WorldCheckReport report = RunChecked(CornerScenario(50, 1500), &rounds);
  EXPECT_EQ(rounds, 1500);
  ExpectValid(report);
  // The pile really formed: the bodies pressed against each other.
  EXPECT_GT(report.worst_overlap, 0.0);
}

// The checker itself must see a violation: two listed robots closer than a diameter are rejected
// by the engine, so the check is exercised on a world whose walls shrink under the robots instead.
TEST(Stress, CheckerReportsABodyInTheWall) {
  const Scenario scenario = ParseScenario(
      "behavior.name = \"scripted\"\nrobots = 1\nrounds = 1\n[[placement.robots]]\nx = 0.5\ny = 0.5\n", "check.toml");
  std::unique_ptr<World> world = BuildWorld(scenario);
  WorldChecker strict(0.1, -3.0);  // a negative tolerance: any body closer than 3 diameters to a wall is "outside"
  strict.OnStart(*world);
  EXPECT_FALSE(strict.Report().Valid());
  EXPECT_EQ(strict.Report().outside, 1);
}

}  // namespace
}  // namespace bristle::reliability
