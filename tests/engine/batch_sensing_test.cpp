// SPDX-License-Identifier: MIT
// The batch senses (Perception::Neighbors, Perception::NeighborDistances): the same UIDs and
// the same bits as NeighborAt and Distance call by call, in every sensing setup, with the same
// reading counts and reading log; a short buffer gets what fits; wrappers govern the defaults.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <string>
#include <vector>

#include "bristle/api/forwarding_perception.h"
#include "bristle/api/static_perception.h"
#include "bristle/engine/world.h"
#include "test_support.h"

namespace bristle {
namespace {

// Compares the batch senses with the per-call ones in Communicate and in Decide, every round.
class BatchChecker final : public Controller {
 public:
  explicit BatchChecker(int& checked) : m_checked(checked) {}
  std::optional<Message> Communicate(const Perception& perception) override {
    Check(perception);
    return std::nullopt;
  }
  Decision Decide(const Perception& perception) override {
    Check(perception);
    return {{0.08, 0.12}, Status::Searching};
  }

 private:
  void Check(const Perception& perception) {
    const std::size_t count = perception.NeighborCount();
    m_uids.assign(count + 2, 0);
    m_distances.assign(count + 2, -1.0);
    ASSERT_EQ(perception.Neighbors(m_uids), count);
    ASSERT_EQ(perception.NeighborDistances(m_distances), count);
    for (std::size_t i = 0; i < count; ++i) {
      ASSERT_EQ(m_uids[i], perception.NeighborAt(i)) << "robot " << perception.Self() << ", neighbour " << i;
      const std::optional<double> single = perception.Distance(m_uids[i]);
      if (single) {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(m_distances[i]), std::bit_cast<std::uint64_t>(*single))
            << "robot " << perception.Self() << " reading robot " << m_uids[i] << " in round " << perception.Round();
      } else {
        ASSERT_TRUE(std::isnan(m_distances[i])) << "a dropped reading is NaN";
      }
      ++m_checked;
    }
    // Nothing is written past NeighborCount().
    EXPECT_EQ(m_uids[count], 0U);
    EXPECT_EQ(m_distances[count + 1], -1.0);
  }
  int& m_checked;
  std::vector<Uid> m_uids;
  std::vector<double> m_distances;
};

struct SensingCase {
  std::string name;
  WorldDef def;
};

std::vector<SensingCase> SensingCases() {
  std::vector<SensingCase> setups;
  const auto add = [&](const std::string& name, auto change) {
    WorldDef def = test::Def();
    def.seed = 5;
    change(def);
    setups.push_back({name, def});
  };
  add("all_pairs_noise_free", [](WorldDef&) {});
  add("range", [](WorldDef& def) { def.sensing.range = 2.5; });
  add("range_noise", [](WorldDef& def) {
    def.sensing.range = 2.5;
    def.sensing.sigma = 0.1;
  });
  add("gaussian", [](WorldDef& def) { def.sensing.sigma = 0.1; });
  add("log_normal", [](WorldDef& def) {
    def.sensing.noise = NoiseKind::LogNormal;
    def.sensing.sigma = 0.2;
  });
  add("outliers", [](WorldDef& def) {
    def.sensing.noise = NoiseKind::Outlier;
    def.sensing.sigma = 0.05;
    def.sensing.outlier_fraction = 0.2;
  });
  add("gaussian_ziggurat", [](WorldDef& def) {
    def.sensing.sigma = 0.1;
    def.sensing.normal_sampler = NormalSampler::Ziggurat;
  });
  add("range_noise_ziggurat", [](WorldDef& def) {
    def.sensing.range = 2.5;
    def.sensing.sigma = 0.3;
    def.sensing.normal_sampler = NormalSampler::Ziggurat;
  });
  add("outliers_ziggurat", [](WorldDef& def) {
    def.sensing.noise = NoiseKind::Outlier;
    def.sensing.sigma = 0.05;
    def.sensing.outlier_fraction = 0.2;
    def.sensing.normal_sampler = NormalSampler::Ziggurat;
  });
  add("ziggurat_bits_dropout", [](WorldDef& def) {
    def.sensing.sigma = 0.1;
    def.sensing.bits = 6;
    def.sensing.dropout = 0.2;
    def.sensing.normal_sampler = NormalSampler::Ziggurat;
  });
  add("dropout", [](WorldDef& def) { def.sensing.dropout = 0.3; });
  add("bits", [](WorldDef& def) { def.sensing.bits = 6; });
  add("period", [](WorldDef& def) {
    def.sensing.period = 3;
    def.sensing.sigma = 0.05;
  });
  add("max_neighbors", [](WorldDef& def) { def.sensing.max_neighbors = 4; });
  add("dead_sensors", [](WorldDef& def) {
    def.faults.dead_sensors = {2, 7};
    def.faults.dead_sensor_round = 3;
  });
  return setups;
}

TEST(BatchSensing, MatchesPerCallReadingsBitForBitInEverySensingSetup) {
  for (const SensingCase& setup : SensingCases()) {
    SCOPED_TRACE(setup.name);
    int checked = 0;
    const auto poses = RandomPlacement(setup.def, 12, 3);
    World world(setup.def, poses, [&](const ControllerContext&) { return std::make_unique<BatchChecker>(checked); });
    for (int round = 0; round < 6; ++round) world.Step();
    EXPECT_GT(checked, 12 * 6) << "some readings were compared";
  }
}

// Reads every neighbour once a round, in one batch or call by call.
class SumReader final : public Controller {
 public:
  explicit SumReader(bool batch) : m_batch(batch) {}
  Decision Decide(const Perception& perception) override {
    if (m_batch) {
      m_distances.resize(perception.NeighborCount());
      perception.NeighborDistances(m_distances);
    } else {
      for (std::size_t i = 0; i < perception.NeighborCount(); ++i) (void)perception.Distance(perception.NeighborAt(i));
    }
    return {{0.08, 0.12}, Status::Searching};
  }

 private:
  bool m_batch;
  std::vector<double> m_distances;
};

TEST(BatchSensing, CountsAndLogsReadingsAsPerCallUseDoes) {
  for (const SensingCase& setup : SensingCases()) {
    SCOPED_TRACE(setup.name);
    const auto poses = RandomPlacement(setup.def, 12, 3);
    World batch(setup.def, poses, [](const ControllerContext&) { return std::make_unique<SumReader>(true); });
    World single(setup.def, poses, [](const ControllerContext&) { return std::make_unique<SumReader>(false); });
    for (int round = 0; round < 6; ++round) {
      // The log is on in odd rounds only: the plain path (no log) must count as the logged one.
      batch.RecordReadings(round % 2 == 1);
      single.RecordReadings(round % 2 == 1);
      batch.Step();
      single.Step();
      ASSERT_EQ(batch.ReadingsTaken(), single.ReadingsTaken()) << "round " << round + 1;
      const auto a = batch.LastReadings();
      const auto b = single.LastReadings();
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k].observer, b[k].observer);
        EXPECT_EQ(a[k].target, b[k].target);
        EXPECT_EQ(std::bit_cast<std::uint64_t>(a[k].value), std::bit_cast<std::uint64_t>(b[k].value));
      }
    }
    EXPECT_GT(batch.ReadingsTaken(), 0U);
    EXPECT_EQ(batch.StateHash(), single.StateHash());
  }
}

TEST(BatchSensing, AShortBufferGetsTheFirstReadingsAndTheFullCount) {
  WorldDef def = test::Def();
  const auto poses = RandomPlacement(def, 6, 2);
  bool checked = false;
  World world(def, poses, [&](const ControllerContext&) {
    return std::make_unique<test::LambdaController>([&](const Perception& p) {
      std::vector<Uid> uids(2, 0);
      std::vector<double> distances(2, -1.0);
      EXPECT_EQ(p.Neighbors(uids), 5U);
      EXPECT_EQ(p.NeighborDistances(distances), 5U);
      EXPECT_EQ(uids[0], p.NeighborAt(0));
      EXPECT_EQ(uids[1], p.NeighborAt(1));
      EXPECT_EQ(distances[1], *p.Distance(p.NeighborAt(1)));
      EXPECT_EQ(p.NeighborDistances({}), 5U) << "an empty buffer still gets the count";
      checked = true;
      return Command{};
    });
  });
  world.Step();
  EXPECT_TRUE(checked);
}

// A wrapper that changes Distance: the batch default must take its readings from the override.
class Offset final : public ForwardingPerception {
 public:
  using ForwardingPerception::ForwardingPerception;
  std::optional<double> Distance(Uid target) const override {
    const auto inner = Inner().Distance(target);
    return inner ? std::optional<double>(*inner + 1.0) : std::nullopt;
  }
  Uid NeighborAt(std::size_t i) const override { return Inner().NeighborAt(NeighborCount() - 1 - i); }
};

TEST(BatchSensing, DefaultsGoThroughAWrappersOverrides) {
  StaticPerception inner;
  inner.robot_count = 4;
  inner.distances = {{2, 0.5}, {3, 1.5}, {4, 2.5}};
  const Offset wrapped(inner);
  std::vector<Uid> uids(3);
  std::vector<double> distances(3);
  EXPECT_EQ(wrapped.Neighbors(uids), 3U);
  EXPECT_EQ(wrapped.NeighborDistances(distances), 3U);
  EXPECT_EQ(uids, (std::vector<Uid>{4, 3, 2}));
  EXPECT_EQ(distances, (std::vector<double>{3.5, 2.5, 1.5}));
}

}  // namespace
}  // namespace bristle
