// SPDX-License-Identifier: MIT
// Hardware budgets: a run of a scenario with every controller wrapped in a probe, and an
// observer that tallies readings and messages after every round.
#include "bristle/scenarios/budget.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "bristle/api/forwarding_perception.h"
#include "bristle/api/params.h"
#include "bristle/engine/observer.h"
#include "bristle/metrics/evaluators.h"
#include "bristle/scenarios/setup.h"

namespace bristle {
namespace {

// Forwards every sense to the world's perception, pausing the work meter around the sensor
// calls: computing a simulated reading (noise, grids) is the simulator's work, not the robot's.
class MeteredPerception final : public ForwardingPerception {
 public:
  MeteredPerception(const Perception& inner, WorkMeter* meter) : ForwardingPerception(inner), m_meter(meter) {}
  std::optional<double> Distance(Uid target) const override {
    if (m_meter != nullptr) m_meter->Pause();
    const std::optional<double> value = Inner().Distance(target);
    if (m_meter != nullptr) m_meter->Resume();
    return value;
  }
  std::optional<double> BeaconDistance(std::string_view name) const override {
    if (m_meter != nullptr) m_meter->Pause();
    const std::optional<double> value = Inner().BeaconDistance(name);
    if (m_meter != nullptr) m_meter->Resume();
    return value;
  }

 private:
  WorkMeter* m_meter;
};

// One robot's controller behind a probe: counts calls, meters them, samples StateBytes().
class ProbedController final : public Controller {
 public:
  ProbedController(std::unique_ptr<Controller> inner, ProbeStats& stats, WorkMeter* meter)
      : m_inner(std::move(inner)), m_stats(stats), m_meter(meter) {}

  std::optional<Message> Communicate(const Perception& perception) override {
    ++m_stats.communicate_calls;
    const MeteredPerception metered(perception, m_meter);
    if (m_meter != nullptr) {
      m_meter->BeginCall();
      m_meter->Resume();
    }
    std::optional<Message> message = m_inner->Communicate(metered);
    if (m_meter != nullptr) m_meter->Pause();
    return message;
  }

  Decision Decide(const Perception& perception) override {
    ++m_stats.decide_calls;
    const MeteredPerception metered(perception, m_meter);
    if (m_meter != nullptr) {
      m_meter->BeginCall();
      m_meter->Resume();
    }
    const Decision decision = m_inner->Decide(metered);
    if (m_meter != nullptr) m_meter->Pause();
    Sample(perception.Round() == 1);
    return decision;
  }

  std::vector<std::pair<std::string, std::int64_t>> Counters() const override { return m_inner->Counters(); }
  Status InitialStatus() const override { return m_inner->InitialStatus(); }
  std::optional<std::size_t> StateBytes() const override { return m_inner->StateBytes(); }

 private:
  void Sample(bool first_round) {
    const std::optional<std::size_t> bytes = m_inner->StateBytes();
    if (!bytes) {
      m_stats.state_reported = false;
      return;
    }
    m_stats.state_bytes_min = std::min(m_stats.state_bytes_min.value_or(*bytes), *bytes);
    m_stats.state_bytes_max = std::max(m_stats.state_bytes_max.value_or(*bytes), *bytes);
    if (first_round) m_stats.state_bytes_first_max = std::max(m_stats.state_bytes_first_max, *bytes);
  }

  std::unique_ptr<Controller> m_inner;
  ProbeStats& m_stats;
  WorkMeter* m_meter;
};

// Tallies the reading log and the messages of every round.
class BudgetObserver final : public Observer {
 public:
  BudgetObserver(int robots, Uid leader) : m_robots(robots), m_leader(leader) {}

  void OnRound(const World& world) override {
    ++m_rounds;
    // Distinct targets with a value, per observer: asking twice in a round (Communicate, then
    // Decide) gives the same reading, so it is one use of the sensor.
    std::vector<std::set<std::pair<bool, Uid>>> used(static_cast<std::size_t>(m_robots));
    for (const ReadingRecord& record : world.LastReadings()) {
      ++m_requests;
      if (std::isnan(record.value)) continue;
      used[record.observer - 1].insert({record.beacon, record.target});
    }
    for (const auto& targets : used) {
      std::int64_t others = 0;
      for (const auto& [beacon, target] : targets) {
        if (beacon) {
          ++m_beacon;
        } else if (target == m_leader) {
          ++m_leaderReadings;
        } else {
          ++others;
        }
      }
      m_others += others;
      m_othersMax = std::max(m_othersMax, others);
      const auto total = static_cast<std::int64_t>(targets.size());
      m_readings += total;
      m_readingsMax = std::max(m_readingsMax, total);
    }
    std::int64_t channel = 0;
    const auto messages = world.LastMessages();
    for (const Message& message : messages) {
      channel += message.size;
      m_bytesPeak = std::max<std::int64_t>(m_bytesPeak, message.size);
    }
    m_bytes += channel;
    m_channelPeak = std::max(m_channelPeak, channel);
    m_messages += static_cast<std::int64_t>(messages.size());
    m_messagesPeak = std::max(m_messagesPeak, static_cast<std::int64_t>(messages.size()));
  }

  void Fill(BudgetReport& report) const {
    const double robot_rounds = static_cast<double>(m_robots) * static_cast<double>(std::max<std::int64_t>(m_rounds, 1));
    const double rounds = static_cast<double>(std::max<std::int64_t>(m_rounds, 1));
    report.readings_mean = static_cast<double>(m_readings) / robot_rounds;
    report.readings_max = m_readingsMax;
    report.leader_readings_mean = static_cast<double>(m_leaderReadings) / robot_rounds;
    report.beacon_readings_mean = static_cast<double>(m_beacon) / robot_rounds;
    report.other_readings_mean = static_cast<double>(m_others) / robot_rounds;
    report.other_readings_max = m_othersMax;
    report.requests_mean = static_cast<double>(m_requests) / robot_rounds;
    report.bytes_mean = static_cast<double>(m_bytes) / robot_rounds;
    report.bytes_peak = m_bytesPeak;
    report.messages_per_round = static_cast<double>(m_messages) / rounds;
    report.messages_peak = m_messagesPeak;
    report.channel_bytes_mean = static_cast<double>(m_bytes) / rounds;
    report.channel_bytes_peak = m_channelPeak;
    report.targets = Targets();
  }

 private:
  // Which robots a hardware sensor must be able to range: the fixed leader, the beacon, and
  // either every other robot (each robot read all n - 1 in some round) or only some of them.
  std::string Targets() const {
    std::vector<std::string> parts;
    if (m_leaderReadings > 0) parts.emplace_back("leader");
    if (m_beacon > 0) parts.emplace_back("beacon");
    if (m_others > 0) {
      const std::int64_t others_possible = m_robots - 1 - (m_leader > 0 ? 1 : 0);
      parts.push_back(m_othersMax >= others_possible
                          ? std::string("all robots")
                          : fmt::format("up to {} of {} other robots", m_othersMax, others_possible));
    }
    if (parts.empty()) return "none";
    std::string text = parts.front();
    for (std::size_t i = 1; i < parts.size(); ++i) text += " + " + parts[i];
    return text;
  }

  int m_robots;
  Uid m_leader;
  std::int64_t m_rounds = 0;
  std::int64_t m_readings = 0, m_readingsMax = 0, m_leaderReadings = 0, m_beacon = 0, m_others = 0, m_othersMax = 0;
  std::int64_t m_requests = 0;
  std::int64_t m_bytes = 0, m_bytesPeak = 0, m_channelPeak = 0, m_messages = 0, m_messagesPeak = 0;
};

// The behavior's fixed leader, when it has one (A and B name it; D elects one every round).
Uid FixedLeader(const Scenario& scenario) {
  if (!scenario.params.Has("leader_uid")) return 0;
  return static_cast<Uid>(scenario.params.Int("leader_uid"));
}

nlohmann::json OptionalJson(const std::optional<std::size_t>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json();
}

}  // namespace

ControllerFactory MakeProbedFactory(ControllerFactory factory, ProbeStats& stats, WorkMeter* meter) {
  return [factory = std::move(factory), &stats, meter](const ControllerContext& context) -> std::unique_ptr<Controller> {
    return std::make_unique<ProbedController>(factory(context), stats, meter);
  };
}

BudgetReport MeasureBudget(const Scenario& scenario, WorkMeter* meter) {
  BudgetReport report;
  report.scenario = scenario.name;
  report.behavior = scenario.behavior;
  report.robots = scenario.robots;
  report.sigma = scenario.world.sensing.sigma;
  report.seed = scenario.world.seed;

  const std::vector<Pose> poses = InitialPoses(scenario);
  // The probe's counters and the work meter are per process, not per thread: measure on one thread
  // (threads change no result, only the wall time).
  WorldDef world_def = scenario.world;
  world_def.threads = 1;
  std::unique_ptr<World> world;
  try {
    world = std::make_unique<World>(world_def, poses,
                                    MakeProbedFactory(MakeControllerFactory(scenario), report.probe, meter));
  } catch (const DefinitionError& error) {
    throw scenario.ErrorAt(error.Key(), error.what());
  } catch (const ParamError& error) {
    throw scenario.ErrorAt("behavior.params." + error.Key(), error.what());
  }
  std::unique_ptr<Evaluator> evaluator = MakeEvaluator(scenario.behavior, scenario.params, scenario.world);
  BudgetObserver tally(scenario.robots, FixedLeader(scenario));
  world->RecordReadings(true);
  std::vector<Observer*> observers{evaluator.get(), &tally};
  report.rounds = RunRounds(*world, scenario.rounds, observers);
  const Outcome outcome = evaluator->Result();
  report.success = outcome.success;
  report.success_round = outcome.success_round;
  tally.Fill(report);
  return report;
}

nlohmann::json BudgetJson(const BudgetReport& report) {
  nlohmann::json json;
  json["scenario"] = report.scenario;
  json["behavior"] = report.behavior;
  json["robots"] = report.robots;
  json["noise"] = report.sigma;
  json["seed"] = report.seed;
  json["rounds"] = report.rounds;
  json["success"] = report.success;
  json["success_round"] = report.success_round ? nlohmann::json(*report.success_round) : nlohmann::json();
  json["sensing"] = {{"readings_per_robot_round", report.readings_mean},
                     {"readings_max", report.readings_max},
                     {"leader_readings_per_robot_round", report.leader_readings_mean},
                     {"beacon_readings_per_robot_round", report.beacon_readings_mean},
                     {"other_readings_per_robot_round", report.other_readings_mean},
                     {"other_readings_max", report.other_readings_max},
                     {"requests_per_robot_round", report.requests_mean},
                     {"targets", report.targets}};
  json["radio"] = {{"bytes_per_robot_round", report.bytes_mean},
                   {"bytes_peak", report.bytes_peak},
                   {"messages_per_round", report.messages_per_round},
                   {"messages_peak", report.messages_peak},
                   {"channel_bytes_per_round", report.channel_bytes_mean},
                   {"channel_bytes_peak", report.channel_bytes_peak}};
  const ProbeStats& probe = report.probe;
  json["memory"] = {{"state_bytes_first_round_max", probe.state_reported ? nlohmann::json(probe.state_bytes_first_max)
                                                                          : nlohmann::json()},
                    {"state_bytes_min", probe.state_reported ? OptionalJson(probe.state_bytes_min) : nlohmann::json()},
                    {"state_bytes_max", probe.state_reported ? OptionalJson(probe.state_bytes_max) : nlohmann::json()}};
  json["calls"] = {{"communicate", probe.communicate_calls}, {"decide", probe.decide_calls}};
  return json;
}

std::string BudgetText(const BudgetReport& report) {
  const ProbeStats& probe = report.probe;
  const std::string state = probe.state_reported && probe.state_bytes_max
                                ? fmt::format("{} .. {} bytes per robot", *probe.state_bytes_min, *probe.state_bytes_max)
                                : std::string("not reported by the behavior");
  std::string text = fmt::format("{} ({}, n = {}, sigma = {}, seed {}): {} after {} rounds\n", report.scenario,
                                 report.behavior, report.robots, report.sigma, report.seed,
                                 report.success ? fmt::format("success at round {}", report.success_round.value_or(-1))
                                                : std::string("no success"),
                                 report.rounds);
  text += fmt::format("  sensing   {:.3f} readings per robot per round (max {}); targets: {}\n", report.readings_mean,
                      report.readings_max, report.targets);
  text += fmt::format("            leader {:.3f}, beacon {:.3f}, other robots {:.3f} (max {}); {:.3f} requests\n",
                      report.leader_readings_mean, report.beacon_readings_mean, report.other_readings_mean,
                      report.other_readings_max, report.requests_mean);
  text += fmt::format("  radio     {:.3f} bytes per robot per round (peak {}); {:.2f} messages per round (peak {})\n",
                      report.bytes_mean, report.bytes_peak, report.messages_per_round, report.messages_peak);
  text += fmt::format("            {:.1f} bytes on the air per round (peak {})\n", report.channel_bytes_mean,
                      report.channel_bytes_peak);
  text += fmt::format("  memory    {}\n", state);
  return text;
}

}  // namespace bristle
