// SPDX-License-Identifier: MIT
// Multi-threaded phases give the same bits as one thread.
#include <gtest/gtest.h>

#include <cmath>

#include "bristle/engine/world.h"
#include "test_support.h"

namespace bristle {
namespace {
using test::kDeg;

// Reads every readable neighbour, broadcasts the nearest distance, steers by what it hears.
class Busy final : public Controller {
 public:
  explicit Busy(Uid fail_at = 0) : m_failAt(fail_at) {}
  std::optional<Message> Communicate(const Perception& p) override {
    double nearest = 1e9;
    for (std::size_t k = 0; k < p.NeighborCount(); ++k) {
      if (const auto d = p.Distance(p.NeighborAt(k))) nearest = std::min(nearest, *d);
    }
    m_nearest = nearest;
    Message m;
    m.Append(static_cast<float>(nearest));
    return m;
  }
  Decision Decide(const Perception& p) override {
    if (p.Self() == m_failAt && p.Round() == 3) return {{std::nan(""), 0.0}, Status::Searching};
    double heard = 0.0;
    for (std::size_t i = 0; i < p.InboxSize(); ++i) heard += *p.InboxAt(i).Read<float>(0);
    const double turn = std::fmod(heard * 7.0 + m_nearest * 13.0, 20.0) - 10.0;
    return {{0.1, turn * kDeg}, m_nearest < 0.4 ? Status::Close : Status::Searching};
  }

 private:
  Uid m_failAt;
  double m_nearest = 0.0;
};

struct RunDigest {
  std::vector<std::uint64_t> hashes;
  std::uint64_t readings = 0;
  std::uint64_t bytes = 0;
  std::int64_t contacts = 0;
  std::vector<double> last_log;
};

RunDigest RunWith(int threads, double range) {
  WorldDef def = test::Def();
  def.threads = threads;
  def.room_size = 20.0;
  def.sensing.sigma = 0.05;
  def.sensing.range = range;
  def.radio.range = range;
  def.radio.loss = 0.1;
  const auto poses = RandomPlacement(def, 300, 9);
  World world(def, poses, [](const ControllerContext&) -> std::unique_ptr<Controller> { return std::make_unique<Busy>(); });
  world.RecordReadings(true);
  RunDigest digest;
  for (int round = 0; round < 60; ++round) {
    world.Step();
    digest.hashes.push_back(world.StateHash());
  }
  digest.readings = world.ReadingsTaken();
  digest.bytes = world.BytesSent();
  digest.contacts = world.Contacts().RobotRobot();
  for (const ReadingRecord& r : world.LastReadings()) digest.last_log.push_back(r.observer * 1e6 + r.target + r.value);
  return digest;
}

TEST(Threads, PhasesOnSeveralThreadsGiveTheSameBits) {
  for (const double range : {0.0, 2.0}) {
    const RunDigest one = RunWith(1, range);
    const RunDigest three = RunWith(3, range);
    EXPECT_EQ(one.hashes, three.hashes) << "range " << range;
    EXPECT_EQ(one.readings, three.readings);
    EXPECT_EQ(one.bytes, three.bytes);
    EXPECT_EQ(one.contacts, three.contacts);
    EXPECT_EQ(one.last_log, three.last_log);
    EXPECT_GT(one.readings, 0U);
  }
}

TEST(Threads, TheFirstFailingRobotIsReportedWhateverTheThreadCount) {
  for (const int threads : {1, 4}) {
    WorldDef def = test::Def();
    def.threads = threads;
    def.room_size = 20.0;
    const auto poses = RandomPlacement(def, 300, 9);
    // Robots 40 and 250 both fail in round 3; a sequential loop meets robot 40 first.
    World world(def, poses, [](const ControllerContext& c) -> std::unique_ptr<Controller> {
      return std::make_unique<Busy>(c.uid == 40 || c.uid == 250 ? c.uid : 0);
    });
    world.Step();
    world.Step();
    try {
      world.Step();
      FAIL() << "round 3 must fail";
    } catch (const ControllerError& error) {
      EXPECT_EQ(error.Robot(), 40U) << threads << " threads";
    }
  }
}

}  // namespace
}  // namespace bristle
