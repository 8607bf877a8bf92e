// SPDX-License-Identifier: MIT
// rendezvous_leader with hand-made perceptions.
#include <gtest/gtest.h>

#include <cmath>

#include "bristle/api/static_perception.h"
#include "bristle/behaviors/registry.h"
#include "bristle/behaviors/rendezvous_leader.h"
#include "bristle/behaviors/wire.h"

namespace bristle {
namespace {

RendezvousLeaderConfig Config(const std::string& variant) {
  ControllerContext context;
  context.uid = 2;
  context.robot_count = 15;
  const BehaviorInfo* info = FindBehavior("rendezvous_leader");
  return MakeRendezvousLeaderConfig(context, ResolveParams(info->params, {{"variant", variant}}));
}

StaticPerception Reading(std::int64_t round, double toLeader) {
  StaticPerception p;
  p.self = 2;
  p.round = round;
  p.robot_count = 15;
  p.distances = {{1, toLeader}};
  return p;
}

TEST(RendezvousLeader, TurnsUntilTheMinimumThenCorrectsThenGoesStraight) {
  RendezvousLeaderController robot(2, Config("robust"));
  const double limit = RobotLimits{}.max_turn;
  // While turning at full speed the leader distance falls faster, then slower: the
  // derivative passes its minimum (-0.09) one round before the last reading.
  const double d[] = {5.0, 4.97, 4.90, 4.81, 4.74};
  for (int i = 0; i < 4; ++i) {
    const Decision decision = robot.Decide(Reading(i + 1, d[i]));
    EXPECT_DOUBLE_EQ(decision.command.turn, limit);
    EXPECT_GT(decision.command.speed, 0.0);  // a car turns while moving forward
    EXPECT_EQ(decision.status, Status::Searching);
  }
  EXPECT_DOUBLE_EQ(robot.Decide(Reading(5, d[4])).command.turn, -limit);  // the short correction
  EXPECT_DOUBLE_EQ(robot.Decide(Reading(6, 4.64)).command.turn, 0.0);      // then straight
  EXPECT_EQ(robot.Seeker().CurrentPhase(), DerivativeSeeker::Phase::Straight);
}

TEST(RendezvousLeader, StopsInsideTheStopRadiusAfterConfirmation) {
  const RendezvousLeaderConfig config = Config("robust");
  EXPECT_NEAR(config.stop_radius, PackingRadius(15, 0.25, 0.5), 1e-12);
  RendezvousLeaderController robot(2, config);
  EXPECT_EQ(robot.Decide(Reading(1, config.stop_radius - 0.01)).status, Status::Searching);  // first of two
  const Decision decision = robot.Decide(Reading(2, config.stop_radius - 0.02));
  EXPECT_EQ(decision.status, Status::Stopped);
  EXPECT_DOUBLE_EQ(decision.command.speed, 0.0);
  // Stopped for good, whatever comes later.
  EXPECT_EQ(robot.Decide(Reading(3, 3.0)).status, Status::Stopped);

  RendezvousLeaderController literal(2, Config("literal"));
  EXPECT_EQ(literal.Decide(Reading(1, config.stop_radius - 0.01)).status, Status::Stopped);
}

TEST(RendezvousLeader, RobustStopsOnTouchingAStoppedRobotOnlyNearTheGoal) {
  const RendezvousLeaderConfig config = Config("robust");
  Message stopped;
  stopped.sender = 3;
  stopped.Append(static_cast<std::uint8_t>(WireKind::Rendezvous));
  stopped.Append(std::uint8_t{1});
  auto touching = [&](std::int64_t round, double toLeader) {
    StaticPerception p = Reading(round, toLeader);
    p.distances[3] = 0.26;  // within 0.02 of contact
    p.inbox = {stopped};
    return p;
  };
  RendezvousLeaderController near(2, config);
  near.Decide(touching(1, 1.1 * config.stop_radius));
  EXPECT_EQ(near.Decide(touching(2, 1.1 * config.stop_radius)).status, Status::Stopped);
  RendezvousLeaderController far(2, config);
  far.Decide(touching(1, 3.0));
  EXPECT_EQ(far.Decide(touching(2, 3.0)).status, Status::Searching);
}

// One search cycle ending against the crowd's edge: turn until the minimum (found on the
// fifth reading), correct, then one straight round with no progress (a restart). Only the
// restart round may show a touch on stopped robot 3. Returns the last decision.
Decision BlockedCycle(RendezvousLeaderController& robot, std::int64_t& round, double edge, bool touch) {
  Message stopped;
  stopped.sender = 3;
  stopped.Append(static_cast<std::uint8_t>(WireKind::Rendezvous));
  stopped.Append(std::uint8_t{1});
  for (const double d : {edge + 0.26, edge + 0.23, edge + 0.16, edge + 0.07, edge}) robot.Decide(Reading(++round, d));
  EXPECT_EQ(robot.Seeker().CurrentPhase(), DerivativeSeeker::Phase::Straight);
  StaticPerception blocked = Reading(++round, edge);  // derivative 0: no progress
  if (touch) {
    blocked.distances[3] = 0.255;
    blocked.inbox = {stopped};
  }
  return robot.Decide(blocked);
}

RendezvousLeaderConfig RobustWith(const std::string& key, ParamValue value) {
  ControllerContext context;
  context.uid = 2;
  context.robot_count = 15;
  const BehaviorInfo* info = FindBehavior("rendezvous_leader");
  return MakeRendezvousLeaderConfig(context, ResolveParams(info->params, {{"variant", std::string("robust")}, {key, value}}));
}

TEST(RendezvousLeader, RobustStopsWhenBlockedTwiceRunningAtTheCrowdsEdge) {
  const RendezvousLeaderConfig config = Config("robust");
  // Past the touch bound (1.2 x stop radius = 0.82), inside the blocked bound (1.35 x = 0.92).
  const double edge = 1.27 * config.stop_radius;
  ASSERT_GT(edge, config.touch_goal_factor * config.stop_radius);
  ASSERT_LT(edge, config.blocked_touch_factor * config.stop_radius);
  {
    RendezvousLeaderController robot(2, config);
    std::int64_t round = 0;
    EXPECT_EQ(BlockedCycle(robot, round, edge, true).status, Status::Searching);  // first time through
    EXPECT_EQ(robot.Seeker().Restarts(), 1);
    const Decision second = BlockedCycle(robot, round, edge, true);
    EXPECT_EQ(second.status, Status::Stopped);  // second time through
    EXPECT_DOUBLE_EQ(second.command.speed, 0.0);
    EXPECT_TRUE(robot.Stopped());
  }
  {
    // Switched off alone: the robot keeps circling and pushing.
    RendezvousLeaderController robot(2, RobustWith("blocked_touch_factor", 0.0));
    std::int64_t round = 0;
    for (int i = 0; i < 3; ++i) EXPECT_EQ(BlockedCycle(robot, round, edge, true).status, Status::Searching);
  }
  {
    // A restart without a touch starts the count again.
    RendezvousLeaderController robot(2, config);
    std::int64_t round = 0;
    BlockedCycle(robot, round, edge, true);
    BlockedCycle(robot, round, edge, false);
    EXPECT_EQ(BlockedCycle(robot, round, edge, true).status, Status::Searching);
    EXPECT_EQ(BlockedCycle(robot, round, edge, true).status, Status::Stopped);
  }
  {
    // Blocked twice, but not at the same place (d_iL 0.05 apart, more than touch_gap): a noisy
    // reading, not the crowd's edge, so the count starts again.
    RendezvousLeaderController robot(2, config);
    std::int64_t round = 0;
    BlockedCycle(robot, round, edge, true);
    EXPECT_EQ(BlockedCycle(robot, round, edge - 0.05, true).status, Status::Searching);
    EXPECT_EQ(BlockedCycle(robot, round, edge - 0.05 + 0.01, true).status, Status::Stopped);
  }
  {
    // Blocked beyond the bound: no stop.
    RendezvousLeaderController robot(2, config);
    std::int64_t round = 0;
    const double far = 1.4 * config.stop_radius;
    for (int i = 0; i < 3; ++i) EXPECT_EQ(BlockedCycle(robot, round, far, true).status, Status::Searching);
  }
  {
    // Literal: the rule is off (and literal has no touch stop).
    RendezvousLeaderController robot(2, Config("literal"));
    std::int64_t round = 0;
    for (int i = 0; i < 3; ++i) EXPECT_EQ(BlockedCycle(robot, round, edge, true).status, Status::Searching);
    EXPECT_DOUBLE_EQ(Config("literal").blocked_touch_factor, 0.0);
  }
}

// Drives a robot from Turning to a straight run that closes in 0.1 a round, then feeds
// one reading with no progress (the same d_iL). Returns the restarts that round added.
std::int64_t RestartsOnABlockedRound(const RendezvousLeaderConfig& config, bool touch) {
  Message stopped;
  stopped.sender = 3;
  stopped.Append(static_cast<std::uint8_t>(WireKind::Rendezvous));
  stopped.Append(std::uint8_t{1});
  RendezvousLeaderController robot(2, config);
  std::int64_t round = 0;
  // Turning on a circle: d_iL = 3 + 0.5 cos(0.35 t) has a derivative minimum every turn.
  for (int i = 0; i < 60 && robot.Seeker().CurrentPhase() != DerivativeSeeker::Phase::Straight; ++i) {
    ++round;
    robot.Decide(Reading(round, 3.0 + 0.5 * std::cos(0.35 * static_cast<double>(round))));
  }
  EXPECT_EQ(robot.Seeker().CurrentPhase(), DerivativeSeeker::Phase::Straight);
  // Straight in to the crowd's edge, past the touch bound and inside the blocked bound.
  const double edge = 1.27 * config.stop_radius;
  // It slows the last rounds (pushing into the crowd), so even the median's lagged value is
  // inside the blocked bound by then.
  double d = edge + 0.8;
  for (int i = 0; i < 7; ++i) robot.Decide(Reading(++round, d -= 0.1));
  for (int i = 0; i < 10; ++i) robot.Decide(Reading(++round, d -= 0.01));
  EXPECT_NEAR(d, edge, 1e-9);
  EXPECT_EQ(robot.Seeker().CurrentPhase(), DerivativeSeeker::Phase::Straight);
  const std::int64_t before = robot.Seeker().Restarts();
  StaticPerception blocked = Reading(++round, d);  // pressed against the crowd: no progress
  if (touch) {
    blocked.distances[3] = 0.255;
    blocked.inbox = {stopped};
  }
  EXPECT_EQ(robot.Decide(blocked).status, Status::Searching);
  return robot.Seeker().Restarts() - before;
}

TEST(RendezvousLeader, WithAFilterABlockedRunAgainstAStoppedRobotEndsOnTheRawReading) {
  // The median (window 9) still falls the round the robot is blocked, so its rate alone would
  // keep the robot pushing the crowd outward for 4 more rounds on every loop (at sigma 0 the
  // median filter failed 5/20 random-leader seeds, see docs/behaviors.md).
  const RendezvousLeaderConfig median = RobustWith("filter", std::string("median"));
  EXPECT_EQ(RestartsOnABlockedRound(median, true), 1);
  EXPECT_EQ(RestartsOnABlockedRound(median, false), 0);  // no touch: the filter decides
  // Without a filter the raw reading is the seeker's signal: it restarts either way.
  EXPECT_EQ(RestartsOnABlockedRound(Config("robust"), true), 1);
  EXPECT_EQ(RestartsOnABlockedRound(Config("robust"), false), 1);
}

TEST(RendezvousLeader, LeaderStandsStillAndMissingReadingDoesNotCrash) {
  RendezvousLeaderController leader(1, Config("robust"));
  StaticPerception p;
  const Decision decision = leader.Decide(p);
  EXPECT_EQ(decision.status, Status::Leader);
  EXPECT_DOUBLE_EQ(decision.command.speed, 0.0);
  RendezvousLeaderController follower(2, Config("robust"));
  StaticPerception blind;
  blind.self = 2;
  EXPECT_EQ(follower.Decide(blind).status, Status::Searching);
}

TEST(RendezvousLeader, LiteralIsSilentRobustSendsTwoBytes) {
  RendezvousLeaderController literal(2, Config("literal"));
  RendezvousLeaderController robust(2, Config("robust"));
  EXPECT_FALSE(literal.Communicate(Reading(1, 2.0)).has_value());
  const auto message = robust.Communicate(Reading(1, 2.0));
  ASSERT_TRUE(message.has_value());
  EXPECT_EQ(message->size, 2);
}

}  // namespace
}  // namespace bristle
