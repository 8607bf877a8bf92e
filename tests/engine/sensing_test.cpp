// SPDX-License-Identifier: MIT
// Distance readings: Gaussian noise with the scenario's sigma, a pure function of
// (seed, round, observer, target), an optional range served by a grid.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <map>

#include "bristle/engine/noise.h"
#include "bristle/engine/world.h"
#include "test_support.h"

namespace bristle {
namespace {

TEST(Noise, GaussianMeanAndStandardDeviationMatchSigma) {
  SensingDef sensing;
  sensing.sigma = 0.1;
  constexpr int kSamples = 200000;
  Eigen::ArrayXd samples(kSamples);
  for (int i = 0; i < kSamples; ++i) {
    samples[i] = NoisyDistance(sensing, 5.0, ReadingKey(42, i / 100, static_cast<std::uint32_t>(i % 100), 7), 14.0) - 5.0;
  }
  const double mean = samples.mean();
  const double sd = std::sqrt((samples - mean).square().sum() / (kSamples - 1));
  EXPECT_NEAR(mean, 0.0, 4.0 * 0.1 / std::sqrt(kSamples));  // 4 standard errors
  EXPECT_NEAR(sd, 0.1, 0.002);
  // Tails as a normal distribution has them: about 4.55% beyond 2 sigma.
  const double beyond = (samples.abs() > 0.2).cast<double>().mean();
  EXPECT_NEAR(beyond, 0.0455, 0.003);
}

TEST(Noise, ReadingsAreClampedAtZero) {
  SensingDef sensing;
  sensing.sigma = 1.0;
  int clamped = 0;
  for (std::uint32_t i = 0; i < 10000; ++i) {
    const double reading = NoisyDistance(sensing, 0.3, ReadingKey(1, 1, i, 2), 14.0);
    ASSERT_GE(reading, 0.0);
    clamped += reading == 0.0 ? 1 : 0;
  }
  EXPECT_GT(clamped, 1000);  // P(N(0.3, 1) < 0) = 38%
}

TEST(Noise, SigmaZeroIsExact) {
  const SensingDef sensing;
  EXPECT_EQ(NoisyDistance(sensing, 3.25, ReadingKey(9, 9, 9, 9), 14.0), 3.25);
}

TEST(Noise, KeysDependOnEveryInput) {
  const std::uint64_t base = ReadingKey(1, 2, 3, 4);
  EXPECT_NE(base, ReadingKey(2, 2, 3, 4));
  EXPECT_NE(base, ReadingKey(1, 3, 3, 4));
  EXPECT_NE(base, ReadingKey(1, 2, 4, 4));
  EXPECT_NE(base, ReadingKey(1, 2, 3, 5));
  EXPECT_NE(ReadingKey(1, 2, 3, 4), ReadingKey(1, 2, 4, 3)) << "observer and target are not symmetric";
  EXPECT_EQ(base, ReadingKey(1, 2, 3, 4));
}

// Reads every neighbour (forward or reverse order, optionally twice) and stores the readings.
class Reader final : public Controller {
 public:
  Reader(std::map<std::pair<std::int64_t, Uid>, double>& out, bool reverse, bool twice)
      : m_out(out), m_reverse(reverse), m_twice(twice) {}
  Decision Decide(const Perception& p) override {
    const std::size_t n = p.NeighborCount();
    for (std::size_t k = 0; k < n; ++k) {
      const Uid target = p.NeighborAt(m_reverse ? n - 1 - k : k);
      const double first = *p.Distance(target);
      if (m_twice) {
        EXPECT_EQ(first, *p.Distance(target)) << "same round, same pair, same reading";
      }
      m_out[{p.Round() * 1000 + p.Self(), target}] = first;
    }
    return {{0.05, 0.1}, Status::Searching};
  }

 private:
  std::map<std::pair<std::int64_t, Uid>, double>& m_out;
  bool m_reverse;
  bool m_twice;
};

std::map<std::pair<std::int64_t, Uid>, double> ReadAll(const WorldDef& def, bool reverse, bool twice, int rounds = 5) {
  std::map<std::pair<std::int64_t, Uid>, double> readings;
  const auto poses = RandomPlacement(def, 12, 3);
  World world(def, poses, [&](const ControllerContext&) -> std::unique_ptr<Controller> {
    return std::make_unique<Reader>(readings, reverse, twice);
  });
  for (int round = 0; round < rounds; ++round) world.Step();
  return readings;
}

TEST(Sensing, QueryOrderAndRepetitionChangeNothing) {
  WorldDef def;
  def.sensing.sigma = 0.1;
  const auto forward = ReadAll(def, false, false);
  const auto backward = ReadAll(def, true, true);
  ASSERT_EQ(forward.size(), 5U * 12U * 11U);
  EXPECT_EQ(forward, backward);
}

TEST(Sensing, NoisyReadingsScatterAroundTheTruth) {
  WorldDef def;
  def.sensing.sigma = 0.05;
  def.seed = 11;
  const auto poses = RandomPlacement(def, 10, 5);
  std::vector<double> errors;
  World* world_ptr = nullptr;
  World world(def, poses, [&](const ControllerContext&) -> std::unique_ptr<Controller> {
    return std::make_unique<test::LambdaController>([&](const Perception& p) {
      for (std::size_t k = 0; k < p.NeighborCount(); ++k) {
        const Uid target = p.NeighborAt(k);
        errors.push_back(*p.Distance(target) - world_ptr->TrueDistance(p.Self(), target));
      }
      return Command{};
    });
  });
  world_ptr = &world;
  for (int round = 0; round < 200; ++round) world.Step();
  const Eigen::Map<const Eigen::ArrayXd> e(errors.data(), static_cast<Eigen::Index>(errors.size()));
  EXPECT_NEAR(e.mean(), 0.0, 4.0 * 0.05 / std::sqrt(static_cast<double>(errors.size())));
  EXPECT_NEAR(std::sqrt((e - e.mean()).square().mean()), 0.05, 0.002);
}

TEST(Sensing, DifferentSeedsGiveDifferentNoise) {
  WorldDef a;
  a.sensing.sigma = 0.1;
  WorldDef b = a;
  b.seed = 2;
  EXPECT_NE(ReadAll(a, false, false, 1), ReadAll(b, false, false, 1));
}

TEST(Sensing, RangeLimitsReadableRobotsExactly) {
  WorldDef def;
  def.sensing.range = 2.0;
  const auto poses = RandomPlacement(def, 60, 8);
  World* world_ptr = nullptr;
  int checked = 0;
  World world(def, poses, [&](const ControllerContext&) -> std::unique_ptr<Controller> {
    return std::make_unique<test::LambdaController>([&](const Perception& p) {
      // Brute force: every robot within range, ascending UID.
      std::vector<Uid> expected;
      for (Uid other = 1; other <= static_cast<Uid>(p.RobotCount()); ++other) {
        if (other != p.Self() && world_ptr->TrueDistance(p.Self(), other) <= 2.0) expected.push_back(other);
      }
      std::vector<Uid> got;
      for (std::size_t k = 0; k < p.NeighborCount(); ++k) got.push_back(p.NeighborAt(k));
      EXPECT_EQ(got, expected);
      for (Uid other = 1; other <= static_cast<Uid>(p.RobotCount()); ++other) {
        if (other == p.Self()) continue;
        EXPECT_EQ(p.Distance(other).has_value(), world_ptr->TrueDistance(p.Self(), other) <= 2.0);
      }
      ++checked;
      return Command{0.1, 0.05};
    });
  });
  world_ptr = &world;
  for (int round = 0; round < 20; ++round) world.Step();
  EXPECT_EQ(checked, 20 * 60);
}

TEST(Sensing, RangeLargerThanTheRoomEqualsUnlimited) {
  WorldDef unlimited;
  unlimited.sensing.sigma = 0.1;
  WorldDef ranged = unlimited;
  ranged.sensing.range = 20.0;  // the room's diagonal is 14.1
  EXPECT_EQ(ReadAll(unlimited, false, false), ReadAll(ranged, false, false));
}

TEST(Sensing, BeaconsAreReadByNameAndUnknownNamesAreAbsent) {
  WorldDef def;
  def.beacons.push_back({"P", 5.0, 5.0, 3.0, 1.0});
  const std::vector<Pose> poses{{2.0, 5.0, 0.0}, {8.0, 9.0, 0.0}};
  std::vector<double> readings;
  World world(def, poses, [&](const ControllerContext&) -> std::unique_ptr<Controller> {
    return std::make_unique<test::LambdaController>([&](const Perception& p) {
      readings.push_back(*p.BeaconDistance("P"));
      EXPECT_FALSE(p.BeaconDistance("Q").has_value());
      EXPECT_FALSE(p.Distance(p.Self()).has_value()) << "a robot does not read itself";
      EXPECT_FALSE(p.Distance(99).has_value());
      return Command{};
    });
  });
  world.RecordReadings(true);
  world.Step();
  ASSERT_EQ(readings.size(), 2U);
  EXPECT_NEAR(readings[0], 3.0, 1e-6);
  EXPECT_NEAR(readings[1], 5.0, 1e-6);
  // The log holds every request for an existing target (out-of-range ones as NaN);
  // asking for oneself, an unknown UID or an unknown beacon is not a reading.
  const auto log = world.LastReadings();
  ASSERT_EQ(log.size(), 2U);
  EXPECT_TRUE(log[0].beacon);
  EXPECT_EQ(log[0].observer, 1U);
  EXPECT_NEAR(log[0].value, 3.0, 1e-6);
  EXPECT_EQ(world.ReadingsTaken(), 2U);
}

}  // namespace
}  // namespace bristle
