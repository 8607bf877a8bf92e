// SPDX-License-Identifier: MIT
// com_rendezvous: leader election, stopping and restarting, with hand-made perceptions.
#include <gtest/gtest.h>

#include "bristle/api/forwarding_perception.h"
#include "bristle/api/static_perception.h"
#include "bristle/behaviors/com_rendezvous.h"
#include "bristle/behaviors/registry.h"
#include "bristle/behaviors/wire.h"

namespace bristle {
namespace {

ComRendezvousConfig Config(int n, const std::string& variant = "robust") {
  ControllerContext context;
  context.robot_count = n;
  const BehaviorInfo* info = FindBehavior("com_rendezvous");
  return MakeComRendezvousConfig(context, ResolveParams(info->params, {{"variant", variant}}));
}

Message Broadcast(Uid sender, bool stopped, float sum) {
  Message m;
  m.sender = sender;
  m.Append(static_cast<std::uint8_t>(WireKind::Centroid));
  m.Append(static_cast<std::uint8_t>((stopped ? 1U : 0U) | 2U));
  m.Append(sum);
  return m;
}

StaticPerception Readings(Uid self, std::map<Uid, double> distances) {
  StaticPerception p;
  p.self = self;
  p.robot_count = static_cast<int>(distances.size() + 1);
  p.distances = std::move(distances);
  return p;
}

TEST(ComRendezvous, ThresholdScalesWithSqrtNInRobustOnly) {
  EXPECT_NEAR(Config(16).stop_mean_distance, 1.0, 1e-12);
  EXPECT_NEAR(Config(25).stop_mean_distance, 1.25, 1e-12);
  EXPECT_NEAR(Config(25, "literal").stop_mean_distance, 1.0, 1e-12);
  EXPECT_NEAR(Config(25).seeker.min_depth, 0.05 * 24, 1e-12);
  EXPECT_DOUBLE_EQ(Config(25, "literal").seeker.min_depth, 0.0);
}

TEST(ComRendezvous, BroadcastsItsSumAndElectsTheLowestSum) {
  ComRendezvousController robot(2, 4, Config(4));
  StaticPerception p = Readings(2, {{1, 3.0}, {3, 3.0}, {4, 3.0}});
  const auto message = robot.Communicate(p);
  ASSERT_TRUE(message.has_value());
  EXPECT_EQ(message->size, 6);
  EXPECT_FLOAT_EQ(*message->Read<float>(2), 9.0F);
  // Robot 4's sum is the lowest: it is the leader; robot 2 is searching.
  p.inbox = {Broadcast(1, false, 12.0F), Broadcast(3, false, 10.0F), Broadcast(4, false, 8.5F)};
  const Decision decision = robot.Decide(p);
  EXPECT_EQ(robot.ElectedLeader(), 4u);
  EXPECT_EQ(decision.status, Status::Searching);
  // Now robot 2's own sum (9) is the lowest.
  ComRendezvousController other(2, 4, Config(4));
  other.Communicate(p);
  p.inbox = {Broadcast(1, false, 12.0F), Broadcast(3, false, 10.0F), Broadcast(4, false, 9.5F)};
  EXPECT_EQ(other.Decide(p).status, Status::Leader);
  EXPECT_EQ(other.ElectedLeader(), 2u);
}

TEST(ComRendezvous, TiesGoToTheLowerUid) {
  ComRendezvousController robot(3, 3, Config(3));
  StaticPerception p = Readings(3, {{1, 2.0}, {2, 2.0}});
  robot.Communicate(p);  // own sum 4
  p.inbox = {Broadcast(1, false, 4.0F), Broadcast(2, false, 4.0F)};
  robot.Decide(p);
  EXPECT_EQ(robot.ElectedLeader(), 1u);
}

TEST(ComRendezvous, LeaderStopsBelowThresholdThenNeighboursByTouch) {
  // n = 4, threshold 0.25 * 2 = 0.5: mean distance 0.3 stops the leader.
  ComRendezvousController leader(1, 4, Config(4));
  StaticPerception p = Readings(1, {{2, 0.3}, {3, 0.3}, {4, 0.3}});
  leader.Communicate(p);
  p.inbox = {Broadcast(2, false, 1.2F), Broadcast(3, false, 1.2F), Broadcast(4, false, 1.2F)};
  const Decision stop = leader.Decide(p);
  EXPECT_EQ(stop.status, Status::Leader);
  EXPECT_DOUBLE_EQ(stop.command.speed, 0.0);
  EXPECT_TRUE(leader.Stopped());
  // A robot touching the stopped leader stops and is close, once its touch window
  // (touch_window rounds of readings) is full.
  const ComRendezvousConfig config = Config(4);
  ASSERT_EQ(config.touch_window, 12);
  ComRendezvousController touching(2, 4, config);
  StaticPerception q = Readings(2, {{1, 0.26}, {3, 0.5}, {4, 0.5}});
  q.inbox = {Broadcast(1, true, 0.9F), Broadcast(3, false, 1.3F), Broadcast(4, false, 1.3F)};
  for (int round = 1; round < config.touch_window; ++round) {
    touching.Communicate(q);
    EXPECT_EQ(touching.Decide(q).status, Status::Searching) << "round " << round;
  }
  touching.Communicate(q);
  EXPECT_EQ(touching.Decide(q).status, Status::Close);
  // The stopped robot restarts when the leader's mean distance rises well above the threshold.
  StaticPerception r = Readings(2, {{1, 3.0}, {3, 3.0}, {4, 3.0}});
  touching.Communicate(r);
  r.inbox = {Broadcast(1, true, 6.5F), Broadcast(3, false, 7.0F), Broadcast(4, false, 7.0F)};
  EXPECT_EQ(touching.Decide(r).status, Status::Searching);
  EXPECT_FALSE(touching.Stopped());
}

TEST(ComRendezvous, RobustTouchIgnoresOccasionalNoisyTouches) {
  // The stopped leader is really 0.45 away; every third reading is a noisy 0.2. The
  // window median stays at 0.45, so the robust robot keeps searching, while the literal
  // one (one reading) stops on the first low reading.
  for (const std::string variant : {"robust", "literal"}) {
    ComRendezvousController robot(2, 4, Config(4, variant));
    bool stopped = false;
    for (int round = 0; round < 30 && !stopped; ++round) {
      StaticPerception p = Readings(2, {{1, round % 3 == 2 ? 0.2 : 0.45}, {3, 0.5}, {4, 0.5}});
      p.inbox = {Broadcast(1, true, 0.9F), Broadcast(3, false, 1.3F), Broadcast(4, false, 1.3F)};
      robot.Communicate(p);
      robot.Decide(p);
      stopped = robot.Stopped();
    }
    EXPECT_EQ(stopped, variant == "literal") << variant;
  }
}

// Counts the distance readings a controller asks for (the engine's ReadingsTaken, by hand).
class CountingPerception final : public ForwardingPerception {
 public:
  explicit CountingPerception(StaticPerception& inner) : ForwardingPerception(inner) {}
  int Reads() const { return m_reads; }
  std::optional<double> Distance(Uid target) const override {
    ++m_reads;
    return Inner().Distance(target);
  }

 private:
  mutable int m_reads = 0;
};

TEST(ComRendezvous, RobustReadsEachNeighbourOnceARound) {
  // Communicate reads all three for D_i; Decide's touch windows reuse those readings.
  ComRendezvousController robot(2, 4, Config(4));
  StaticPerception senses = Readings(2, {{1, 0.26}, {3, 0.5}, {4, 0.5}});
  senses.inbox = {Broadcast(1, true, 0.9F), Broadcast(3, false, 1.3F), Broadcast(4, false, 1.3F)};
  CountingPerception p(senses);
  for (int round = 1; round <= 12; ++round) {
    senses.round = round;
    robot.Communicate(p);
    robot.Decide(p);
    EXPECT_EQ(p.Reads(), 3 * round) << "round " << round;
  }
  // The windows were fed the reused readings: after 12 rounds of 0.26 the robot touches the stopped leader.
  EXPECT_TRUE(robot.Stopped());
  // A Decide without this round's Communicate reads for itself.
  senses.round = 13;
  robot.Decide(p);
  EXPECT_EQ(p.Reads(), 3 * 12 + 3);
  // A robot missing one reading still reads (and feeds) the others once a round, and sends no sum.
  ComRendezvousController partial(2, 4, Config(4));
  StaticPerception partial_senses = Readings(2, {{1, 0.26}, {3, 0.5}});
  partial_senses.robot_count = 4;
  CountingPerception q(partial_senses);
  const auto message = partial.Communicate(q);
  ASSERT_TRUE(message.has_value());
  EXPECT_EQ(*message->Read<std::uint8_t>(1) & 2U, 0U);
  partial.Decide(q);
  EXPECT_EQ(q.Reads(), 2);
}

TEST(ComRendezvous, MissingReadingsOrMessagesDoNotCrash) {
  ComRendezvousController robot(2, 4, Config(4));
  StaticPerception p = Readings(2, {{1, 1.0}});  // two robots unreadable: no comparable D_i
  const auto message = robot.Communicate(p);
  ASSERT_TRUE(message.has_value());
  EXPECT_EQ(*message->Read<std::uint8_t>(1) & 2U, 0U);  // says it has no sum
  Message junk;
  junk.sender = 3;
  junk.Append(std::uint8_t{0xD1});  // truncated
  p.inbox = {junk};
  EXPECT_EQ(robot.Decide(p).status, Status::Searching);
}

// With a range, a window of far readings of a robot out of range is dropped when the windows need
// room, and rebuilt full of far readings when the robot is read again: the touch test must come
// out as if the window had been kept. Robot 2 reads robot 1 far for 12 rounds, then robot 1 is out
// of range while 38 others pass by (their windows fill the planes, so robot 1's is dropped), then
// robot 1 is back, touching and stopped. The median of 12 then turns near at its 7th near
// reading, as with the kept window of 12 far ones; a rebuilt empty window would wait for 12.
TEST(ComRendezvous, ADroppedWindowOfFarReadingsComesBackAsIfKept) {
  constexpr int kN = 40;
  const ComRendezvousConfig config = Config(kN);
  ASSERT_EQ(config.touch_window, 12);
  ComRendezvousController robot(2, kN, config);
  StaticPerception p;
  p.self = 2;
  p.robot_count = kN;
  std::int64_t round = 0;
  auto step = [&](std::map<Uid, double> distances, std::vector<Message> inbox) {
    p.round = ++round;
    p.distances = std::move(distances);
    p.inbox = std::move(inbox);
    robot.Communicate(p);
    return robot.Decide(p);
  };
  for (int k = 0; k < 12; ++k) step({{1, 0.8}}, {});
  for (Uid first = 3; first + 2 <= kN; first += 3) {  // three passers-by a round, each read once
    step({{first, 0.8}, {first + 1, 0.8}, {first + 2, 0.8}}, {});
  }
  std::map<Uid, double> everyone{{1, 0.26}};
  std::vector<Message> inbox{Broadcast(1, true, 20.0F)};
  for (Uid other = 3; other <= kN; ++other) {
    everyone[other] = 0.8;
    inbox.push_back(Broadcast(other, false, 40.0F));
  }
  for (int near = 1; near < 7; ++near) {
    EXPECT_EQ(step(everyone, inbox).status, Status::Searching) << "near reading " << near;
  }
  EXPECT_EQ(step(everyone, inbox).status, Status::Close) << "the 7th near reading makes the median near";
}

// Robots that come into range with lower UIDs open their windows before an older one, so its
// readings move along the planes (and move again when the planes grow): they must move as a whole.
// A stopped robot read far for 6 rounds, then near, while two far passers-by a round arrive
// ahead of it: its window holds 6 far and 6 near readings in round 12 (median not near) and is
// touched in round 13, at its 7th near reading. A window that lost its far readings would be
// touched a round early.
TEST(ComRendezvous, AWindowKeepsItsReadingsWhileOthersOpenWindowsBeforeIt) {
  constexpr int kN = 40;
  constexpr Uid kStopped = 39;
  ComRendezvousConfig config = Config(kN);
  ASSERT_EQ(config.touch_window, 12);
  config.touch_goal_factor = 0.0;  // a touch counts without a complete D_i (this robot reads only some)
  ComRendezvousController robot(2, kN, config);
  StaticPerception p;
  p.self = 2;
  p.robot_count = kN;
  std::map<Uid, double> distances;
  std::vector<Message> passers;  // their broadcasts, in sender order
  Uid next = 3;
  for (std::int64_t round = 1; round <= 13; ++round) {
    distances[kStopped] = round <= 6 ? 0.8 : 0.26;
    for (int k = 0; k < 2; ++k, ++next) {  // 27 windows by round 13: the planes grow past 16
      distances[next] = 0.8;
      passers.push_back(Broadcast(next, false, 40.0F));
    }
    p.round = round;
    p.distances = distances;
    p.inbox = passers;
    p.inbox.push_back(Broadcast(kStopped, true, 20.0F));  // the highest UID: last in sender order
    robot.Communicate(p);
    const Status status = robot.Decide(p).status;
    if (round < 13) {
      EXPECT_EQ(status, Status::Searching) << "round " << round << ": not 7 near readings in a full window yet";
    } else {
      EXPECT_EQ(status, Status::Close) << "the 7th near reading makes the full window's median near";
    }
  }
}

}  // namespace
}  // namespace bristle
