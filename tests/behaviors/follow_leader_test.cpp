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

using Given = std::map<std::string, ParamValue, std::less<>>;

// The chain-mechanics tests below place robots at fixed distances, where no robot makes a straight
// approach; they switch the robust join test off to see the paper's transitive rule alone.
const Given kAnyJoin = {{"join_angle_deg", 0.0}};

Swarm MakeSwarm(int n, const Given& given = {}) {
  Swarm swarm;
  const FollowLeaderConfig config = Config(n, given);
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
  Swarm swarm = MakeSwarm(4, kAnyJoin);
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
  Swarm swarm = MakeSwarm(4, kAnyJoin);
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
  Swarm swarm = MakeSwarm(5, kAnyJoin);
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

// ---- robust join test: a chain join only from a straight chase from behind ------------------
// 1 is the leader; 2 sits directly close (0.4); 3 searches on d_13 far from everyone, then comes
// within link distance of 2 while d_13 is still 2.5 or more, so it could only join through 2.
// The leader broadcasts speed 0.05, so a chase from straight behind closes at 0.1 - 0.05 = 0.05
// and the default 60 degrees allow closing rates from join_min_closing 0.03 to 0.1 - 0.05 cos 60 = 0.075.
struct JoinScene {
  Swarm swarm;
  double toLeader = 3.0;
  explicit JoinScene(const Given& given = {}) : swarm(MakeSwarm(3, given)) {
    swarm.Set(1, 2, 0.4);
    swarm.Set(1, 3, toLeader);
  }
  // One round with robot 3 at `d13` from the leader.
  std::map<Uid, Decision> At(double d13) {
    toLeader = d13;
    swarm.Set(1, 3, d13);
    return swarm.Step();
  }
  // Drives 3's search to its straight phase: falling d_13 with a minimum of its rate, then a
  // straight run closing at `closing` per round. Ends with 3 straight, history of that rate.
  void StraightRunClosingAt(double closing) {
    At(3.0);
    At(2.96);  // ds -0.04
    At(2.90);  // ds -0.06
    At(2.85);  // ds -0.05: rose while negative, previous deeper than min_depth -> minimum
    ASSERT_EQ(swarm.robots[3]->Seeker().CurrentPhase(), DerivativeSeeker::Phase::Straight);
    At(2.85 - closing);
    ASSERT_EQ(swarm.robots[3]->Seeker().CurrentPhase(), DerivativeSeeker::Phase::Straight);
  }
  // 3 comes within link distance of 2 in the next round, still closing at `closing`.
  Decision TouchTheChain(double closing) {
    swarm.Set(2, 3, 0.3);
    return At(toLeader - closing).at(3);
  }
};

TEST(FollowLeader, AStraightChaseFromBehindJoinsThroughTheChain) {
  JoinScene scene;
  scene.StraightRunClosingAt(0.05);
  const Decision decision = scene.TouchTheChain(0.05);
  EXPECT_EQ(decision.status, Status::Close);
  EXPECT_EQ(scene.swarm.robots[3]->Hop(), 2);
  EXPECT_NEAR(decision.command.speed, 0.05, 1e-6);  // copies the leader from now on
}

TEST(FollowLeader, AHeadOnApproachDoesNotJoinThroughTheChain) {
  // Closing at 0.14: heading at a leader that comes towards it (gamma about 145 degrees off its back).
  JoinScene scene;
  scene.StraightRunClosingAt(0.14);
  EXPECT_EQ(scene.TouchTheChain(0.14).status, Status::Searching);
  EXPECT_FALSE(scene.swarm.robots[3]->Close());
  // Without the join test the same robot joins with that heading.
  JoinScene paper(kAnyJoin);
  paper.StraightRunClosingAt(0.14);
  EXPECT_EQ(paper.TouchTheChain(0.14).status, Status::Close);
}

TEST(FollowLeader, ARobotThatBarelyClosesDoesNotJoinThroughTheChain) {
  // Closing at 0.01: blocked in the crowd, or moving across the line of sight, at any heading.
  JoinScene scene;
  scene.StraightRunClosingAt(0.01);
  EXPECT_EQ(scene.TouchTheChain(0.01).status, Status::Searching);
  JoinScene open(Given{{"join_min_closing", 0.0}});
  open.StraightRunClosingAt(0.01);
  EXPECT_EQ(open.TouchTheChain(0.01).status, Status::Close);
}

TEST(FollowLeader, ATurningRobotDoesNotJoinThroughTheChain) {
  // Still in its first turn (no minimum yet), so its heading says nothing about the leader.
  JoinScene scene;
  scene.At(3.0);
  scene.At(2.95);
  ASSERT_EQ(scene.swarm.robots[3]->Seeker().CurrentPhase(), DerivativeSeeker::Phase::Turning);
  EXPECT_EQ(scene.TouchTheChain(0.05).status, Status::Searching);
  JoinScene paper(kAnyJoin);
  paper.At(3.0);
  paper.At(2.95);
  EXPECT_EQ(paper.TouchTheChain(0.05).status, Status::Close);
}

TEST(FollowLeader, TheJoinTestGatesNeitherDirectJoinsNorRobotsAlreadyClose) {
  JoinScene scene;
  scene.At(3.0);
  // Directly close (d_13 < close_distance) while turning: the paper's rule, no test.
  EXPECT_EQ(scene.At(0.5).at(3).status, Status::Close);
  EXPECT_EQ(scene.swarm.robots[3]->Hop(), 1);
  // Then held through 2 at a standstill relative to the leader: it stays close.
  scene.swarm.Set(2, 3, 0.3);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(scene.At(0.9).at(3).status, Status::Close);
  EXPECT_EQ(scene.swarm.robots[3]->Hop(), 2);
}

TEST(FollowLeader, TheLiteralVariantHasNoJoinTest) {
  JoinScene scene(Given{{"variant", std::string("literal")}});
  scene.At(3.0);
  scene.At(2.95);
  EXPECT_EQ(scene.TouchTheChain(0.05).status, Status::Close);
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
