// SPDX-License-Identifier: MIT
// Noise models beyond Gaussian, constrained sensors and radios, and hardware faults:
// each changes readings, deliveries or motion exactly as documented in defs.h.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "bristle/engine/noise.h"
#include "bristle/engine/world.h"
#include "test_support.h"

namespace bristle {
namespace {
using test::kDeg;

TEST(NoiseModels, LogNormalIsMultiplicative) {
  SensingDef sensing;
  sensing.noise = NoiseKind::LogNormal;
  sensing.sigma = 0.2;
  Eigen::ArrayXd logs(50000);
  for (int i = 0; i < logs.size(); ++i) {
    const double truth = 1.0 + (i % 7);
    logs[i] = std::log(NoisyDistance(sensing, truth, ReadingKey(5, i, 1, 2), 14.0) / truth);
  }
  EXPECT_NEAR(logs.mean(), 0.0, 0.005);
  EXPECT_NEAR(std::sqrt((logs - logs.mean()).square().mean()), 0.2, 0.004);
}

TEST(NoiseModels, OutliersReplaceTheDocumentedFraction) {
  SensingDef sensing;
  sensing.noise = NoiseKind::Outlier;
  sensing.sigma = 0.01;
  sensing.outlier_fraction = 0.1;
  int far = 0;
  constexpr int kSamples = 50000;
  for (int i = 0; i < kSamples; ++i) {
    const double reading = NoisyDistance(sensing, 5.0, ReadingKey(5, i, 1, 2), 14.0);
    ASSERT_GE(reading, 0.0);
    ASSERT_LE(reading, 14.0);
    far += std::abs(reading - 5.0) > 0.1 ? 1 : 0;
  }
  // An outlier lands within 0.1 of the truth with probability 0.2 / 14, so about 9.86% are far.
  EXPECT_NEAR(far / static_cast<double>(kSamples), 0.1 * (1.0 - 0.2 / 14.0), 0.004);
}

TEST(Quantization, ReadingsSnapToTheDocumentedLevels) {
  EXPECT_DOUBLE_EQ(Quantize(3.3, 0, 10.0), 3.3);
  // 2 bits over [0, 3]: levels 0, 1, 2, 3.
  EXPECT_DOUBLE_EQ(Quantize(1.4, 2, 3.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantize(1.6, 2, 3.0), 2.0);
  EXPECT_DOUBLE_EQ(Quantize(7.0, 2, 3.0), 3.0) << "beyond full scale reads full scale";
  EXPECT_DOUBLE_EQ(Quantize(-1.0, 2, 3.0), 0.0);
  SensingDef sensing;
  sensing.bits = 8;
  const double step = 10.0 / 255.0;
  const double reading = NoisyDistance(sensing, 4.321, 1, 10.0);
  EXPECT_NEAR(reading / step, std::round(reading / step), 1e-9);
  EXPECT_LE(std::abs(reading - 4.321), step / 2.0 + 1e-12);
}

// Records the first neighbour's reading, the neighbour count and the inbox each round.
struct Log {
  std::vector<std::optional<double>> first;
  std::vector<std::size_t> neighbors;
  std::vector<std::size_t> inbox;
};

class Recorder final : public Controller {
 public:
  Recorder(Log& log, Command command) : m_log(log), m_command(command) {}
  std::optional<Message> Communicate(const Perception&) override {
    Message m;
    m.size = 1;
    return m;
  }
  Decision Decide(const Perception& p) override {
    m_log.first.push_back(p.Distance(p.Self() == 1 ? 2 : 1));
    m_log.neighbors.push_back(p.NeighborCount());
    m_log.inbox.push_back(p.InboxSize());
    return {m_command, Status::Scripted};
  }

 private:
  Log& m_log;
  Command m_command;
};

// A world of `poses` where every robot records into logs[uid - 1].
std::unique_ptr<World> Build(const WorldDef& def, const std::vector<Pose>& poses, std::vector<Log>& logs,
                             Command command = {0.1, 0.0}) {
  logs.assign(poses.size(), {});
  return std::make_unique<World>(def, poses, [&logs, command](const ControllerContext& c) -> std::unique_ptr<Controller> {
    return std::make_unique<Recorder>(logs[c.uid - 1], command);
  });
}

TEST(SensorPeriod, ReadingsRepeatBetweenRefreshes) {
  WorldDef def;
  def.sensing.sigma = 0.05;
  def.sensing.period = 3;
  const std::vector<Pose> poses{{2.0, 5.0, 0.0}, {8.0, 5.0, std::numbers::pi}};
  std::vector<Log> logs;
  auto world = Build(def, poses, logs);
  for (int round = 0; round < 7; ++round) world->Step();
  const auto& r = logs[0].first;
  EXPECT_EQ(r[0], r[1]);
  EXPECT_EQ(r[1], r[2]);
  EXPECT_NE(r[2], r[3]) << "round 4 refreshes";
  EXPECT_EQ(r[3], r[4]);
  EXPECT_EQ(r[4], r[5]);
  EXPECT_NE(r[5], r[6]);
  // The robots approach at 0.2 per round: a refresh three rounds later reads about 0.6 less.
  EXPECT_NEAR(*r[0] - *r[3], 0.6, 0.25);
}

TEST(SensorLimits, MaxNeighborsKeepsTheNearest) {
  WorldDef def;
  def.sensing.max_neighbors = 2;
  const std::vector<Pose> poses{{1.0, 1.0, 0.0}, {1.5, 1.0, 0.0}, {2.5, 1.0, 0.0}, {4.0, 1.0, 0.0}, {1.0, 1.6, 0.0}};
  std::vector<Uid> seen;
  World world(def, poses, [&](const ControllerContext& c) -> std::unique_ptr<Controller> {
    return std::make_unique<test::LambdaController>([&, uid = c.uid](const Perception& p) {
      if (uid == 1) {
        for (std::size_t k = 0; k < p.NeighborCount(); ++k) seen.push_back(p.NeighborAt(k));
        EXPECT_FALSE(p.Distance(4).has_value()) << "robot 4 is not among the 2 nearest";
        EXPECT_TRUE(p.Distance(5).has_value());
      }
      return Command{};
    });
  });
  world.Step();
  EXPECT_EQ(seen, (std::vector<Uid>{2, 5}));
}

TEST(SensorFaults, DropoutRemovesTheDocumentedShare) {
  WorldDef def;
  def.sensing.dropout = 0.25;
  const auto poses = RandomPlacement(def, 10, 2);
  int asked = 0;
  int missing = 0;
  World world(def, poses, [&](const ControllerContext&) -> std::unique_ptr<Controller> {
    return std::make_unique<test::LambdaController>([&](const Perception& p) {
      for (std::size_t k = 0; k < p.NeighborCount(); ++k) {
        ++asked;
        missing += p.Distance(p.NeighborAt(k)).has_value() ? 0 : 1;
      }
      return Command{};
    });
  });
  for (int round = 0; round < 100; ++round) world.Step();
  EXPECT_EQ(asked, 100 * 10 * 9);
  EXPECT_NEAR(missing / static_cast<double>(asked), 0.25, 0.025);
}

TEST(SensorFaults, DeadSensorGivesNothingFromItsRound) {
  WorldDef def;
  def.beacons.push_back({"P", 5.0, 5.0, 0.0, 0.0});
  def.faults.dead_sensors = {1};
  def.faults.dead_sensor_round = 3;
  const std::vector<Pose> poses{{2.0, 5.0, 0.0}, {8.0, 5.0, 0.0}};
  std::vector<Log> logs;
  auto world = Build(def, poses, logs, {});
  for (int round = 0; round < 4; ++round) world->Step();
  EXPECT_TRUE(logs[0].first[1].has_value());
  EXPECT_FALSE(logs[0].first[2].has_value());
  EXPECT_EQ(logs[0].neighbors[2], 0U);
  EXPECT_TRUE(logs[1].first[3].has_value()) << "the other robot still reads";
}

TEST(RadioFaults, LossDropsTheDocumentedShareOfDeliveries) {
  WorldDef def;
  def.radio.loss = 0.3;
  const auto poses = RandomPlacement(def, 10, 4);
  std::vector<Log> logs;
  auto world = Build(def, poses, logs, {});
  for (int round = 0; round < 100; ++round) world->Step();
  double delivered = 0.0;
  for (const Log& log : logs) {
    for (const std::size_t n : log.inbox) delivered += static_cast<double>(n);
  }
  EXPECT_NEAR(delivered / (100.0 * 10.0 * 9.0), 0.7, 0.03);
}

TEST(RadioFaults, DeadRadioNeitherSendsNorReceives) {
  WorldDef def;
  def.faults.dead_radios = {2};
  def.faults.dead_radio_round = 2;
  const auto poses = RandomPlacement(def, 3, 4);
  std::vector<Log> logs;
  auto world = Build(def, poses, logs, {});
  world->Step();
  world->Step();
  EXPECT_EQ(logs[0].inbox, (std::vector<std::size_t>{2, 1}));
  EXPECT_EQ(logs[1].inbox, (std::vector<std::size_t>{2, 0}));
  EXPECT_EQ(world->BytesSentBy(2), 1U) << "only round 1 went on the air";
}

TEST(ActuationFaults, StuckRobotHoldsStillFromItsRound) {
  WorldDef def;
  def.faults.stuck = {1};
  def.faults.stuck_round = 5;
  const std::vector<Pose> poses{{2.0, 5.0, 0.0}, {2.0, 2.0, 0.0}};
  World world(def, poses, test::Everyone({0.1, 0.0}));
  for (int round = 0; round < 4; ++round) world.Step();
  const double x = world.Robots()[0].x;
  for (int round = 0; round < 10; ++round) world.Step();
  EXPECT_NEAR(x, 2.4, 0.01);
  EXPECT_NEAR(world.Robots()[0].x, x, 1e-4);
  EXPECT_NEAR(world.Robots()[1].x, 3.4, 0.01);
}

TEST(ActuationFaults, BiasesAreDrawnOncePerRobotAndNoiseEveryRound) {
  WorldDef def;
  def.faults.speed_bias = 0.2;
  def.faults.turn_bias = 2.0 * kDeg;
  std::vector<Pose> poses;
  for (int i = 0; i < 6; ++i) poses.push_back({1.0 + i * 1.5, 1.0, 90.0 * kDeg});
  World world(def, poses, test::Everyone({0.05, 0.0}));
  for (int round = 0; round < 10; ++round) world.Step();
  // A constant per-robot turn offset bends each path by a constant amount per round.
  std::vector<double> headings;
  for (const RobotState& robot : world.Robots()) headings.push_back(robot.heading);
  world.Step();
  for (std::size_t i = 0; i < headings.size(); ++i) {
    const double per_round = std::remainder(world.Robots()[i].heading - headings[i], 2.0 * std::numbers::pi);
    EXPECT_NEAR(per_round, (headings[i] - 90.0 * kDeg) / 10.0, 0.05 * kDeg) << "robot " << i + 1;
  }
  double spread = 0.0;
  for (std::size_t i = 1; i < headings.size(); ++i) spread = std::max(spread, std::abs(headings[i] - headings[0]));
  EXPECT_GT(spread, 1.0 * kDeg) << "robots must differ";

  WorldDef noisy;
  noisy.faults.turn_noise = 3.0 * kDeg;
  const std::vector<Pose> one{{5.0, 5.0, 0.0}};
  World a(noisy, one, test::Everyone({0.05, 0.0}));
  World b(noisy, one, test::Everyone({0.05, 0.0}));
  std::vector<double> steps;
  for (int round = 0; round < 20; ++round) {
    const double before = a.Robots()[0].heading;
    a.Step();
    b.Step();
    steps.push_back(std::remainder(a.Robots()[0].heading - before, 2.0 * std::numbers::pi));
  }
  EXPECT_EQ(a.StateHash(), b.StateHash()) << "actuation noise is seeded";
  const Eigen::Map<const Eigen::ArrayXd> s(steps.data(), static_cast<Eigen::Index>(steps.size()));
  EXPECT_GT(std::sqrt((s - s.mean()).square().mean()), 1.0 * kDeg);
}

TEST(Faults, UnknownUidsInFaultListsAreDefinitionErrors) {
  WorldDef def;
  def.faults.stuck = {3};
  const std::vector<Pose> poses{{2.0, 5.0, 0.0}, {2.0, 2.0, 0.0}};
  try {
    World world(def, poses, test::Everyone({}));
    FAIL();
  } catch (const DefinitionError& error) {
    EXPECT_EQ(error.Key(), "faults.stuck");
  }
}

}  // namespace
}  // namespace bristle
