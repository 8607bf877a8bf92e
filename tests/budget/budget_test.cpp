// SPDX-License-Identifier: MIT
// Hardware budgets: sensing.bits and sensing.period change readings exactly as docs/scenarios.md
// says (through the loader and the world); every behavior refuses a radio cap it cannot meet
// instead of sending more; `bristle budget`'s counts match hand counts on three robots.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bristle/behaviors/com_rendezvous.h"
#include "bristle/behaviors/rendezvous_leader.h"
#include "bristle/studies/budget.h"
#include "bristle/scenarios/scenario.h"
#include "bristle/scenarios/setup.h"

namespace bristle {
namespace {

// Three robots far apart, so no stop or touch rule fires in a few rounds.
constexpr const char* kThreeRobots = R"(
robots = 3
rounds = 5
[[placement.robots]]
x = 2.0
y = 2.0
[[placement.robots]]
x = 8.0
y = 2.0
heading_deg = 90
[[placement.robots]]
x = 5.0
y = 8.0
heading_deg = 180
)";

Scenario ThreeRobots(const std::string& behavior, std::vector<Override> overrides = {}) {
  overrides.push_back({"behavior.name", "\"" + behavior + "\"", "test"});
  return ParseScenario(kThreeRobots, "three.toml", overrides);
}

double Hypot(double ax, double ay, double bx, double by) { return std::sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay)); }

// Readings of the last round by (observer, target), robots only.
std::map<std::pair<Uid, Uid>, double> RobotReadings(const World& world) {
  std::map<std::pair<Uid, Uid>, double> values;
  for (const ReadingRecord& record : world.LastReadings()) {
    if (!record.beacon) values[{record.observer, record.target}] = record.value;
  }
  return values;
}

// The documented quantizer: 2^bits levels over [0, full scale], nearest level.
double Quantized(double distance, int bits, double full_scale) {
  const double step = full_scale / (std::ldexp(1.0, bits) - 1.0);
  return std::round(distance / step) * step;
}

TEST(SensorKeys, BitsQuantizeOverTheRoomDiagonal) {
  const Scenario scenario = ThreeRobots("com_rendezvous", {{"sensing.bits", "4", "test"}});
  auto world = BuildWorld(scenario);
  world->RecordReadings(true);
  world->Step();
  const auto values = RobotReadings(*world);
  const double full_scale = 10.0 * std::sqrt(2.0);
  const double d12 = Hypot(2, 2, 8, 2);
  const double d13 = Hypot(2, 2, 5, 8);
  ASSERT_EQ(values.size(), 6U);
  EXPECT_DOUBLE_EQ(values.at({1, 2}), Quantized(d12, 4, full_scale));
  EXPECT_DOUBLE_EQ(values.at({1, 3}), Quantized(d13, 4, full_scale));
  EXPECT_DOUBLE_EQ(values.at({2, 3}), Quantized(Hypot(8, 2, 5, 8), 4, full_scale));
  // 15 steps of 0.943: 6 reads as 6 steps (5.657), 6.708 as 7 steps (6.600).
  EXPECT_NEAR(values.at({1, 2}), 6.0 * full_scale / 15.0, 1e-12);
  EXPECT_NEAR(values.at({1, 3}), 7.0 * full_scale / 15.0, 1e-12);
}

TEST(SensorKeys, BitsQuantizeOverTheSensingRange) {
  const Scenario scenario =
      ThreeRobots("com_rendezvous", {{"sensing.bits", "3", "test"}, {"sensing.range", "6.5", "test"}});
  auto world = BuildWorld(scenario);
  world->RecordReadings(true);
  world->Step();
  const auto values = RobotReadings(*world);
  // 7 steps of 6.5/7: 6 reads as 6 steps; 6.708 is beyond the range and cannot be read at all.
  EXPECT_NEAR(values.at({1, 2}), 6.0 * 6.5 / 7.0, 1e-12);
  const auto beyond = values.find({1, 3});
  EXPECT_TRUE(beyond == values.end() || std::isnan(beyond->second)) << "robot 3 is out of range for robot 1";
}

TEST(SensorKeys, PeriodRepeatsTheLastReadingUntilTheNextRefresh) {
  const Scenario scenario =
      ThreeRobots("com_rendezvous", {{"sensing.period", "3", "test"}, {"sensing.sigma", "0.05", "test"}});
  auto world = BuildWorld(scenario);
  world->RecordReadings(true);
  std::vector<std::map<std::pair<Uid, Uid>, double>> rounds;
  std::vector<double> true12;
  for (int round = 1; round <= 4; ++round) {
    true12.push_back(world->TrueDistance(1, 2));  // at the start of the round: this round's sensing snapshot
    world->Step();
    rounds.push_back(RobotReadings(*world));
  }
  ASSERT_GT(std::abs(true12[3] - true12[0]), 0.01) << "the robots must move, or the test proves nothing";
  for (const auto& [pair, value] : rounds[0]) {
    EXPECT_EQ(rounds[1].at(pair), value) << "round 2 repeats round 1's reading exactly";
    EXPECT_EQ(rounds[2].at(pair), value) << "round 3 repeats round 1's reading exactly";
    EXPECT_NE(rounds[3].at(pair), value) << "round 4 is a fresh reading";
  }
}

TEST(SensorKeys, PeriodRefreshReadsTheRefreshRoundsPositions) {
  const Scenario scenario = ThreeRobots("com_rendezvous", {{"sensing.period", "2", "test"}});
  auto world = BuildWorld(scenario);
  world->RecordReadings(true);
  const double start = world->TrueDistance(1, 2);
  world->Step();
  EXPECT_DOUBLE_EQ(RobotReadings(*world).at({1, 2}), start);
  world->Step();
  EXPECT_DOUBLE_EQ(RobotReadings(*world).at({1, 2}), start) << "round 2 still sees round 1's snapshot";
  const double third = world->TrueDistance(1, 2);
  ASSERT_NE(third, start);
  world->Step();
  EXPECT_NEAR(RobotReadings(*world).at({1, 2}), third, 1e-12) << "round 3 refreshes from the positions after round 2";
}

// Each behavior's smallest message (bytes), from docs/behaviors.md; circle checks its cap when built.
struct CapCase {
  const char* scenario;
  std::size_t needs;
};

class RadioCap : public ::testing::TestWithParam<CapCase> {};

TEST_P(RadioCap, BelowWhatTheBehaviorNeedsIsRefusedLoudlyNeverExceeded) {
  const CapCase& c = GetParam();
  for (const std::size_t cap : {std::size_t{0}, std::size_t{1}, c.needs - 1, c.needs, std::size_t{64}}) {
    const Scenario scenario = LoadScenarioFile(
        ShippedScenarioDir() / (std::string(c.scenario) + ".toml"),
        std::vector<Override>{{"radio.max_bytes", std::to_string(cap), "test"}, {"rounds", "30", "test"}});
    if (cap < c.needs) {
      try {
        MeasureBudget(scenario);
        ADD_FAILURE() << c.scenario << " ran with radio.max_bytes = " << cap << " but needs " << c.needs;
      } catch (const std::length_error& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("radio"), std::string::npos) << message;
        EXPECT_NE(message.find(std::to_string(cap)), std::string::npos) << "the message names the cap: " << message;
      }
    } else {
      const BudgetReport report = MeasureBudget(scenario);
      EXPECT_LE(report.bytes_peak, static_cast<std::int64_t>(cap));
      EXPECT_GT(report.bytes_peak, 0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Behaviors, RadioCap,
                         ::testing::Values(CapCase{"fig1_rendezvous_leader", 2}, CapCase{"fig2_follow_leader", 13},
                                           CapCase{"fig3_circle", 14}, CapCase{"fig4_com_rendezvous", 6}),
                         [](const auto& test_info) { return std::string(test_info.param.scenario).substr(0, 4); });

TEST(RadioCap, TheEngineRefusesAnOversizedMessageNamingRobotAndCap) {
  const Scenario scenario = ThreeRobots("com_rendezvous", {{"radio.max_bytes", "6", "test"}});
  // A controller that ignores the cap it was given: the engine must refuse its message.
  const ControllerFactory oversized = [](const ControllerContext&) -> std::unique_ptr<Controller> {
    struct Loud final : Controller {
      std::optional<Message> Communicate(const Perception&) override {
        Message message;
        for (int i = 0; i < 7; ++i) message.Append(static_cast<std::uint8_t>(i));
        return message;
      }
      Decision Decide(const Perception&) override { return {}; }
    };
    return std::make_unique<Loud>();
  };
  World world(scenario.world, InitialPoses(scenario), oversized);
  try {
    world.Step();
    FAIL() << "a 7-byte broadcast under radio.max_bytes = 6 was sent";
  } catch (const ControllerError& error) {
    EXPECT_EQ(error.Robot(), 1U);
    EXPECT_EQ(error.Round(), 1);
    EXPECT_NE(std::string(error.what()).find("radio.max_bytes = 6"), std::string::npos) << error.what();
  }
}

// Hand count, rendezvous_leader (robust): the leader (1) reads nothing; the two followers read
// the leader once a round; all three broadcast [kind, stopped] = 2 bytes every round.
TEST(BudgetCounts, RendezvousLeaderMatchesHandCounts) {
  const BudgetReport report = MeasureBudget(ThreeRobots("rendezvous_leader"));
  ASSERT_EQ(report.rounds, 5);
  EXPECT_DOUBLE_EQ(report.readings_mean, 2.0 / 3.0);
  EXPECT_EQ(report.readings_max, 1);
  EXPECT_DOUBLE_EQ(report.leader_readings_mean, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(report.other_readings_mean, 0.0);
  EXPECT_DOUBLE_EQ(report.requests_mean, 2.0 / 3.0);
  EXPECT_EQ(report.targets, "leader");
  EXPECT_DOUBLE_EQ(report.bytes_mean, 2.0);
  EXPECT_EQ(report.bytes_peak, 2);
  EXPECT_DOUBLE_EQ(report.messages_per_round, 3.0);
  EXPECT_DOUBLE_EQ(report.channel_bytes_mean, 6.0);
  EXPECT_EQ(report.probe.communicate_calls, 15U);
  EXPECT_EQ(report.probe.decide_calls, 15U);
  EXPECT_EQ(report.probe.state_bytes_max, sizeof(RendezvousLeaderController));
}

// Hand count, com_rendezvous: every robot reads both others every round (D_i) and broadcasts
// [kind, flags, D_i float32] = 6 bytes.
TEST(BudgetCounts, ComRendezvousMatchesHandCounts) {
  const BudgetReport report = MeasureBudget(ThreeRobots("com_rendezvous"));
  ASSERT_EQ(report.rounds, 5);
  EXPECT_DOUBLE_EQ(report.readings_mean, 2.0);
  EXPECT_EQ(report.readings_max, 2);
  EXPECT_DOUBLE_EQ(report.leader_readings_mean, 0.0);
  EXPECT_DOUBLE_EQ(report.other_readings_mean, 2.0);
  EXPECT_EQ(report.targets, "all robots");
  EXPECT_DOUBLE_EQ(report.bytes_mean, 6.0);
  EXPECT_EQ(report.bytes_peak, 6);
  EXPECT_DOUBLE_EQ(report.messages_per_round, 3.0);
  EXPECT_EQ(report.messages_peak, 3);
  EXPECT_DOUBLE_EQ(report.channel_bytes_mean, 18.0);
  EXPECT_EQ(report.channel_bytes_peak, 18);
  // The round's reading buffers (readings, their UIDs and their round number) are scratch, not state.
  const std::size_t object =
      sizeof(ComRendezvousController) - sizeof(std::vector<double>) - sizeof(std::vector<Uid>) - sizeof(std::int64_t);
  // From the first round on, both others have a touch window: a UID, a 3-byte entry and 12 readings.
  const std::size_t windows = 2 * (sizeof(Uid) + 3 + 12 * sizeof(double));
  EXPECT_EQ(report.probe.state_bytes_min, object + windows);
  EXPECT_EQ(report.probe.state_bytes_max, object + windows);
}

// A meter sees balanced Resume/Pause pairs, one per controller call plus one per sensor call.
TEST(BudgetCounts, WorkMeterBracketsControllerCallsAndSkipsSensorCalls) {
  struct Tally final : WorkMeter {
    int depth = 0, resumes = 0, worst = 0;
    void Resume() override {
      ++resumes;
      worst = std::max(worst, ++depth);
    }
    void Pause() override { --depth; }
  } tally;
  const BudgetReport report = MeasureBudget(ThreeRobots("rendezvous_leader"), &tally);
  EXPECT_EQ(tally.depth, 0);
  EXPECT_EQ(tally.worst, 1);
  // 30 controller calls and 10 leader readings (2 followers x 5 rounds).
  EXPECT_EQ(tally.resumes, 30 + 10);
  EXPECT_EQ(report.probe.decide_calls, 15U);
}

}  // namespace
}  // namespace bristle
