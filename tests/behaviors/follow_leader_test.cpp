// SPDX-License-Identifier: MIT
// follow_leader: the transitive close set and loss propagation, with hand-made perceptions.
#include <gtest/gtest.h>

#include <cmath>

#include "bristle/api/static_perception.h"
#include "bristle/behaviors/follow_leader.h"
#include "bristle/behaviors/registry.h"

namespace bristle {
namespace {

FollowLeaderConfig Config(int n, const std::map<std::string, ParamValue, std::less<>>& given = {}) {
  ControllerContext context;
  context.robot_count = n;
  const BehaviorInfo* info = FindBehavior("follow_leader");
  return MakeFollowLeaderConfig(context, ResolveParams(info->params, given));
}

// One round of a small swarm: every robot broadcasts, then every robot decides on the
// same inbox, exactly as the engine's round does.
struct Swarm {
  std::map<Uid, std::unique_ptr<FollowLeaderController>> robots;
  std::map<Uid, std::map<Uid, double>> distances;  // symmetric readings
  std::int64_t round = 0;
  std::map<Uid, Decision> Step() {
    ++round;
    std::vector<Message> inbox;
    std::map<Uid, StaticPerception> perceptions;
    for (auto& [uid, robot] : robots) {
      StaticPerception& p = perceptions[uid];
      p.self = uid;
      p.round = round;
      p.robot_count = static_cast<int>(robots.size());
      p.distances = distances[uid];
      if (auto message = robot->Communicate(p)) {
        message->sender = uid;
        inbox.push_back(*message);
      }
    }
    std::map<Uid, Decision> decisions;
    for (auto& [uid, robot] : robots) {
      perceptions[uid].inbox = inbox;
      decisions[uid] = robot->Decide(perceptions[uid]);
    }
    return decisions;
  }
  void Set(Uid a, Uid b, double d) {
    distances[a][b] = d;
    distances[b][a] = d;
  }
};

Swarm MakeSwarm(int n) {
  Swarm swarm;
  const FollowLeaderConfig config = Config(n);
  for (Uid uid = 1; uid <= static_cast<Uid>(n); ++uid) {
    swarm.robots[uid] = std::make_unique<FollowLeaderController>(uid, config);
    for (Uid other = 1; other <= static_cast<Uid>(n); ++other) {
      if (other != uid) swarm.distances[uid][other] = 5.0;
    }
  }
  return swarm;
}

TEST(FollowLeader, LeaderDrivesItsCourseAndBroadcastsItsMotion) {
  Swarm swarm = MakeSwarm(2);
  const auto decisions = swarm.Step();
  EXPECT_EQ(decisions.at(1).status, Status::Leader);
  EXPECT_NEAR(decisions.at(1).command.speed, 0.05, 1e-12);
  EXPECT_NEAR(decisions.at(1).command.turn, 0.05 / 1.5, 1e-12);
  EXPECT_EQ(decisions.at(2).status, Status::Searching);
}

TEST(FollowLeader, CloseIsTransitiveAndCloseRobotsCopyTheLeader) {
  // 1 leader; 2 next to it; 3 next to 2 only; 4 far from everyone.
  Swarm swarm = MakeSwarm(4);
  swarm.Set(1, 2, 0.4);
  swarm.Set(2, 3, 0.3);
  swarm.Set(1, 3, 0.7);
  swarm.Step();                        // the leader's first broadcast goes out in round 2
  auto decisions = swarm.Step();
  EXPECT_EQ(decisions.at(2).status, Status::Close);
  EXPECT_EQ(swarm.robots[2]->Hop(), 1);
  decisions = swarm.Step();            // 3 hears that 2 is close
  EXPECT_EQ(decisions.at(3).status, Status::Close);
  EXPECT_EQ(swarm.robots[3]->Hop(), 2);
  EXPECT_EQ(swarm.robots[3]->Parent(), 2u);
  EXPECT_EQ(decisions.at(4).status, Status::Searching);
  // Close robots move exactly as the leader broadcast.
  EXPECT_NEAR(decisions.at(3).command.speed, 0.05, 1e-6);
  EXPECT_NEAR(decisions.at(3).command.turn, 0.05 / 1.5, 1e-6);
}

TEST(FollowLeader, LossPropagatesDownTheChain) {
  Swarm swarm = MakeSwarm(4);
  swarm.Set(1, 2, 0.4);
  swarm.Set(2, 3, 0.3);
  swarm.Set(3, 4, 0.3);
  for (int i = 0; i < 4; ++i) swarm.Step();
  ASSERT_TRUE(swarm.robots[4]->Close());
  swarm.Set(1, 2, 2.0);  // 2 loses the leader
  auto decisions = swarm.Step();
  EXPECT_FALSE(swarm.robots[2]->Close());
  decisions = swarm.Step();
  EXPECT_FALSE(swarm.robots[3]->Close());
  decisions = swarm.Step();
  EXPECT_FALSE(swarm.robots[4]->Close());
  EXPECT_EQ(decisions.at(4).status, Status::Searching);
  EXPECT_GE(swarm.robots[4]->Counters()[2].second, 1);  // a drop was counted
}

TEST(FollowLeader, TwoRobotsCannotKeepEachOtherClose) {
  Swarm swarm = MakeSwarm(3);
  swarm.Set(1, 2, 0.4);
  swarm.Set(1, 3, 0.5);
  swarm.Set(2, 3, 0.3);
  for (int i = 0; i < 3; ++i) swarm.Step();
  ASSERT_TRUE(swarm.robots[2]->Close());
  ASSERT_TRUE(swarm.robots[3]->Close());
  // Both lose the leader in the same round; each still sees the other broadcasting "close".
  swarm.Set(1, 2, 3.0);
  swarm.Set(1, 3, 3.0);
  for (int i = 0; i < 4; ++i) swarm.Step();
  EXPECT_FALSE(swarm.robots[2]->Close());
  EXPECT_FALSE(swarm.robots[3]->Close());
}

TEST(FollowLeader, ALongerLoopDiesOutWithinTheHopLimit) {
  Swarm swarm = MakeSwarm(5);
  // 2, 3, 4, 5 in a ring of links; only 2 sees the leader.
  swarm.Set(1, 2, 0.4);
  swarm.Set(2, 3, 0.3);
  swarm.Set(3, 4, 0.3);
  swarm.Set(4, 5, 0.3);
  swarm.Set(5, 2, 0.3);
  for (int i = 0; i < 5; ++i) swarm.Step();
  for (Uid uid = 2; uid <= 5; ++uid) ASSERT_TRUE(swarm.robots[uid]->Close()) << uid;
  swarm.Set(1, 2, 3.0);
  for (int i = 0; i < 12; ++i) swarm.Step();
  for (Uid uid = 2; uid <= 5; ++uid) EXPECT_FALSE(swarm.robots[uid]->Close()) << uid;
}

TEST(FollowLeader, CoursesAreDeadReckonedInTheStartFrame) {
  CourseConfig waypoints;
  waypoints.kind = CourseConfig::Kind::Waypoints;
  waypoints.speed = 0.05;
  waypoints.waypoints = {{1.0, 0.0}, {1.0, 1.0}};
  Course course(waypoints);
  for (int i = 0; i < 10; ++i) course.Next();
  EXPECT_NEAR(course.X(), 0.5, 1e-9);  // it starts at the origin facing +x, the first waypoint
  EXPECT_NEAR(course.Y(), 0.0, 1e-9);
  EXPECT_EQ(course.Leg(), 0u);
  for (int i = 0; i < 10; ++i) course.Next();
  EXPECT_EQ(course.Leg(), 1u);  // first waypoint reached, now driving to the second
  EXPECT_GT(course.Heading(), 0.5);  // turned left towards (1, 1)
  CourseConfig program;
  program.kind = CourseConfig::Kind::Program;
  program.program = {{2.0, 0.05, 0.0}, {1.0, 0.02, 5.0}};
  Course loop(program);
  EXPECT_NEAR(loop.Next().speed, 0.05, 1e-12);
  EXPECT_NEAR(loop.Next().speed, 0.05, 1e-12);
  const Command third = loop.Next();
  EXPECT_NEAR(third.speed, 0.02, 1e-12);
  EXPECT_NEAR(third.turn, 5.0 * 3.14159265358979 / 180.0, 1e-9);
  EXPECT_NEAR(loop.Next().speed, 0.05, 1e-12);  // the program loops
}

TEST(FollowLeader, RejectsMalformedCourses) {
  EXPECT_THROW(Config(3, {{"course", std::string("waypoints")}, {"waypoints", ParamTable{}}}), ParamError);
  EXPECT_THROW(Config(3, {{"program", ParamTable{{1.0, 0.1}}}}), ParamError);
}

}  // namespace
}  // namespace bristle
