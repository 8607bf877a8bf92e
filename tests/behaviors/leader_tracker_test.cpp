// SPDX-License-Identifier: MIT
// The range-only leader tracker against exact kinematics: both robots drive arcs along the
// mid-round heading, as the engine does, and the tracker sees only d_iL and the two commands.
#include "bristle/behaviors/leader_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace bristle {
namespace {

struct Pose {
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;
  void Drive(const Command& command) {
    const double mid = heading + 0.5 * command.turn;
    x += command.speed * std::cos(mid);
    y += command.speed * std::sin(mid);
    heading += command.turn;
  }
};

double Wrap(double angle) { return std::remainder(angle, 2.0 * std::numbers::pi); }

// The leader's pose in the follower's frame, as the tracker should estimate it.
LeaderEstimate Truth(const Pose& follower, const Pose& leader) {
  const double dx = leader.x - follower.x;
  const double dy = leader.y - follower.y;
  const double c = std::cos(follower.heading);
  const double s = std::sin(follower.heading);
  LeaderEstimate truth;
  truth.x = static_cast<float>(c * dx + s * dy);
  truth.y = static_cast<float>(-s * dx + c * dy);
  truth.heading = static_cast<float>(Wrap(leader.heading - follower.heading));
  return truth;
}

// Runs `rounds` rounds: the leader circles at half speed, the follower weaves at full speed.
void Drive(LeaderTracker& tracker, Pose& follower, Pose& leader, int rounds, double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  const Command leaderCommand{0.05, 0.05 / 1.5};
  for (int round = 0; round < rounds; ++round) {
    const Command own{0.1, 0.12 * std::sin(round / 15.0)};
    follower.Drive(own);
    leader.Drive(leaderCommand);
    tracker.Predict(own, leaderCommand);
    const double range = std::hypot(leader.x - follower.x, leader.y - follower.y) + (sigma > 0.0 ? noise(rng) : 0.0);
    tracker.Update(range);
    tracker.Reseed(range);
  }
}

void ExpectNear(const LeaderEstimate& estimate, const LeaderEstimate& truth, double position, double heading) {
  EXPECT_NEAR(estimate.x, truth.x, position);
  EXPECT_NEAR(estimate.y, truth.y, position);
  EXPECT_NEAR(Wrap(estimate.heading - truth.heading), 0.0, heading);
}

TEST(LeaderTracker, StartsOnTheFirstReading) {
  LeaderTracker tracker(LeaderTrackerConfig{});
  EXPECT_FALSE(tracker.Started());
  tracker.Predict({0.1, 0.0}, {0.05, 0.0});  // nothing to move yet
  tracker.Update(2.0);
  EXPECT_TRUE(tracker.Started());
  EXPECT_NEAR(std::hypot(tracker.Best().x, tracker.Best().y), 2.0, 1e-5);
  tracker.Reset();
  EXPECT_FALSE(tracker.Started());
}

TEST(LeaderTracker, FindsTheLeadersPoseFromDistancesAndMotions) {
  LeaderTracker tracker(LeaderTrackerConfig{});
  Pose follower{0.0, 0.0, 0.3};
  Pose leader{2.0, 1.0, 2.0};
  std::mt19937_64 rng(1);
  tracker.Update(std::hypot(leader.x - follower.x, leader.y - follower.y));
  Drive(tracker, follower, leader, 150, 0.0, rng);
  const LeaderEstimate estimate = tracker.Best();
  ExpectNear(estimate, Truth(follower, leader), 0.1, 0.15);
  EXPECT_LT(estimate.heading_sd, 0.35);
}

TEST(LeaderTracker, ToleratesNoisyReadings) {
  LeaderTrackerConfig config;
  config.range_sigma = 0.1F;
  LeaderTracker tracker(config);
  Pose follower{0.0, 0.0, -1.0};
  Pose leader{-1.5, 2.0, 0.5};
  std::mt19937_64 rng(7);
  tracker.Update(std::hypot(leader.x - follower.x, leader.y - follower.y));
  Drive(tracker, follower, leader, 300, 0.1, rng);
  ExpectNear(tracker.Best(), Truth(follower, leader), 0.3, 0.35);
}

TEST(LeaderTracker, RecoversWhenTheFollowerIsKnockedRound) {
  LeaderTracker tracker(LeaderTrackerConfig{});
  Pose follower{0.0, 0.0, 0.0};
  Pose leader{1.5, -1.0, 1.0};
  std::mt19937_64 rng(3);
  tracker.Update(std::hypot(leader.x - follower.x, leader.y - follower.y));
  Drive(tracker, follower, leader, 150, 0.0, rng);
  ExpectNear(tracker.Best(), Truth(follower, leader), 0.1, 0.15);
  follower.heading += 2.0;  // a collision the motion model does not know
  Drive(tracker, follower, leader, 300, 0.0, rng);
  ExpectNear(tracker.Best(), Truth(follower, leader), 0.1, 0.15);
}

}  // namespace
}  // namespace bristle
