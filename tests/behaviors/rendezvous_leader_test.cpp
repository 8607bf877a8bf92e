// SPDX-License-Identifier: MIT
// rendezvous_leader with hand-made perceptions.
#include <gtest/gtest.h>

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
