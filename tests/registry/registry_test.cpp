// SPDX-License-Identifier: MIT
// The registry holds each behavior with its evaluator, main metric and scenario rules; added
// behaviors load, build and run like shipped ones; a taken name is a clear error.
#include "bristle/registry/registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "bristle/scenarios/scenario.h"
#include "bristle/scenarios/setup.h"
#include "bristle/studies/sweep.h"

namespace bristle {
namespace {

// Drives straight at `speed` and counts its rounds: a behavior of the test's own.
class Straight final : public Controller {
 public:
  explicit Straight(double speed) : m_speed(speed) {}
  Decision Decide(const Perception& p) override {
    (void)p;
    ++m_rounds;
    return {{m_speed, 0.0}, Status::Searching};
  }
  std::vector<std::pair<std::string, std::int64_t>> Counters() const override { return {{"rounds", m_rounds}}; }

 private:
  double m_speed;
  std::int64_t m_rounds = 0;
};

BehaviorInfo StraightInfo(const std::string& name) {
  return {name,
          "drives straight",
          {{"speed", ParamType::Real, 0.05, 0.0, 0.1, {}, "step per round (room units)"}},
          [](const ControllerContext& context, const Params& params) -> std::unique_ptr<Controller> {
            (void)context;
            return std::make_unique<Straight>(params.Real("speed"));
          }};
}

// Success once round `round` is reached: an evaluator whose verdict the test knows in advance.
class RoundEvaluator final : public Evaluator {
 public:
  explicit RoundEvaluator(std::int64_t round) : m_round(round) {}
  void OnRound(const World& world) override { m_reached = world.Round() >= m_round; }
  bool WantsStop() const override { return m_reached; }
  Outcome Result() const override {
    Outcome outcome;
    outcome.success = m_reached;
    if (m_reached) outcome.success_round = m_round;
    outcome.metrics = {{"reached", m_reached ? 1.0 : 0.0}};
    return outcome;
  }

 private:
  std::int64_t m_round;
  bool m_reached = false;
};

Outcome RunScenarioText(const std::string& text, std::int64_t* rounds = nullptr) {
  const Scenario scenario = ParseScenario(text, "test.toml");
  std::unique_ptr<World> world = BuildWorld(scenario);
  std::unique_ptr<Evaluator> evaluator = MakeEvaluator(scenario.behavior, scenario.params, scenario.world);
  Observer* observers[] = {evaluator.get()};
  const std::int64_t ran = RunRounds(*world, scenario.rounds, observers);
  if (rounds != nullptr) *rounds = ran;
  return evaluator->Result();
}

double MetricOf(const Outcome& outcome, const std::string& name) {
  for (const auto& [key, value] : outcome.metrics) {
    if (key == name) return value;
  }
  return std::nan("");
}

TEST(Registry, ShippedBehaviorsComeFirstWithTheirEvaluatorsAndMainMetrics) {
  const auto& entries = RegisteredBehaviors();
  ASSERT_GE(entries.size(), Behaviors().size());
  for (std::size_t i = 0; i < Behaviors().size(); ++i) EXPECT_EQ(entries[i].info.name, Behaviors()[i].name);
  for (const char* name : {"rendezvous_leader", "follow_leader", "circle", "com_rendezvous"}) {
    const BehaviorEntry* entry = FindRegistered(name);
    ASSERT_NE(entry, nullptr) << name;
    EXPECT_TRUE(static_cast<bool>(entry->evaluator)) << name;
    EXPECT_FALSE(entry->main_metric.empty()) << name;
    EXPECT_EQ(MainMetric(name), entry->main_metric);
  }
  EXPECT_FALSE(static_cast<bool>(FindRegistered("scripted")->evaluator));
  EXPECT_EQ(MainMetric("scripted"), "");
  // Only the circle asks for the potential field P by default.
  for (const BehaviorEntry& entry : entries) EXPECT_EQ(entry.field.enabled_by_default, entry.info.name == "circle");
}

TEST(Registry, CircleFieldRuleDrawsTheRingItSteersFor) {
  const Scenario robust = ParseScenario("behavior.name = \"circle\"\nbehavior.params.radius = 2.5\n", "c.toml");
  ASSERT_EQ(robust.world.beacons.size(), 1u);
  EXPECT_DOUBLE_EQ(robust.world.beacons[0].ring_radius, 2.5);
  EXPECT_DOUBLE_EQ(robust.world.beacons[0].ring_band, robust.params.Real("wide_band"));
  const Scenario literal =
      ParseScenario("behavior.name = \"circle\"\nbehavior.params.variant = \"literal\"\n", "c.toml");
  EXPECT_DOUBLE_EQ(literal.world.beacons[0].ring_band, literal.params.Real("band"));
  EXPECT_THROW(ParseScenario("behavior.name = \"circle\"\nfield.radius = 2\n", "c.toml"), ScenarioError);
  // No other behavior gets the field unless the file asks for it.
  EXPECT_TRUE(ParseScenario("behavior.name = \"com_rendezvous\"\n", "d.toml").world.beacons.empty());
}

TEST(Registry, PlainExtraBehaviorLoadsRunsAndGetsGenericMetricsWithNoCriterion) {
  AddBehaviors(std::vector<BehaviorInfo>{StraightInfo("test_straight")});
  const BehaviorEntry* entry = FindRegistered("test_straight");
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(&RegisteredBehaviors().back(), entry);
  std::int64_t rounds = 0;
  const Outcome outcome = RunScenarioText(
      "behavior.name = \"test_straight\"\nbehavior.params.speed = 0.02\nrobots = 3\nrounds = 40\n", &rounds);
  EXPECT_EQ(rounds, 40);  // no criterion, so nothing stops the run early
  EXPECT_FALSE(outcome.has_criterion);
  EXPECT_FALSE(outcome.success);
  EXPECT_FALSE(outcome.success_round.has_value());
  // Three robots, 40 rounds each: the counter sums over the swarm.
  EXPECT_DOUBLE_EQ(MetricOf(outcome, "counter_rounds_total"), 3.0 * 40.0);
  // 0.02 per round in free space (a wall may stop a robot short, never push it further).
  EXPECT_GT(MetricOf(outcome, "path_length_mean"), 0.0);
  EXPECT_LE(MetricOf(outcome, "path_length_max"), 40 * 0.02 * 1.001);  // Box2D floats
  EXPECT_FALSE(std::isnan(MetricOf(outcome, "contacts_robot_robot")));
  EXPECT_EQ(MainMetric("test_straight"), "");
}

TEST(Registry, ExtraBehaviorWithEvaluatorIsJudgedByIt) {
  BehaviorEntry entry{StraightInfo("test_judged"),
                      [](const Params& params, const WorldDef& world) {
                        (void)params;
                        (void)world;
                        return std::unique_ptr<Evaluator>(std::make_unique<RoundEvaluator>(7));
                      },
                      "reached",
                      {},
                      {}};
  AddBehaviors(std::vector<BehaviorEntry>{entry});
  std::int64_t rounds = 0;
  const Outcome outcome = RunScenarioText("behavior.name = \"test_judged\"\nrobots = 2\nrounds = 50\n", &rounds);
  EXPECT_TRUE(outcome.has_criterion);
  EXPECT_TRUE(outcome.success);
  EXPECT_EQ(outcome.success_round, 7);
  EXPECT_EQ(rounds, 7);  // the evaluator's WantsStop ends the run
  EXPECT_EQ(MainMetric("test_judged"), "reached");
}

TEST(Registry, NameClashWithAShippedBehaviorIsAClearErrorAndAddsNothing) {
  const std::size_t before = RegisteredBehaviors().size();
  try {
    AddBehaviors(std::vector<BehaviorInfo>{StraightInfo("test_fresh"), StraightInfo("circle")});
    FAIL() << "a second 'circle' was accepted";
  } catch (const RegistryError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("'circle' is already registered"), std::string::npos) << message;
    EXPECT_NE(message.find("shipped with Bristle"), std::string::npos) << message;
  }
  EXPECT_EQ(RegisteredBehaviors().size(), before);
  EXPECT_EQ(FindRegistered("test_fresh"), nullptr);  // all or none
  EXPECT_THROW(AddBehaviors(std::vector<BehaviorInfo>{StraightInfo("test_twice"), StraightInfo("test_twice")}),
               RegistryError);
  EXPECT_THROW(AddBehaviors(std::vector<BehaviorInfo>{StraightInfo("")}), RegistryError);
  BehaviorInfo no_factory = StraightInfo("test_nofactory");
  no_factory.make = nullptr;
  EXPECT_THROW(AddBehaviors(std::vector<BehaviorInfo>{no_factory}), RegistryError);
  EXPECT_EQ(RegisteredBehaviors().size(), before);
}

TEST(Registry, UnknownBehaviorErrorListsAddedOnes) {
  AddBehaviors(std::vector<BehaviorInfo>{StraightInfo("test_listed")});
  try {
    ParseScenario("behavior.name = \"test_listd\"\n", "u.toml");
    FAIL() << "an unknown behavior loaded";
  } catch (const ScenarioError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("test_listed"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace bristle
