// SPDX-License-Identifier: MIT
// Hardware budgets: a run of a scenario with every controller wrapped in a probe, and an
// observer that tallies readings and messages after every round.
#include "bristle/studies/budget.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif
#include <cmath>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "bristle/api/forwarding_perception.h"
#include "bristle/api/params.h"
#include "bristle/engine/observer.h"
#include "bristle/registry/registry.h"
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
    if (m_meter != nullptr) {
      m_meter->Pause();
      m_meter->EndCall(false);
    }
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
    if (m_meter != nullptr) {
      m_meter->Pause();
      m_meter->EndCall(true);
    }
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

// A time stamp in ticks: the CPU's time-stamp counter where there is one (a nanosecond clock reads in
// steps of 10 ns or more on a virtual machine, longer than a small Decide), else the steady clock in ns.
std::uint64_t Ticks() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_lfence();  // keep the reading in order with the work it brackets
  return __rdtsc();
#else
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
#endif
}

// Times controller calls in ticks, around another meter (which may be null): its own readings come
// before the inner meter resumes and after it pauses, so they never count as the inner's work.
// Ticks become nanoseconds by the steady clock's length of the whole run.
class CallClock final : public WorkMeter {
 public:
  explicit CallClock(WorkMeter* inner)
      : m_inner(inner),
        m_overhead(TickOverhead()),
        m_wallStart(std::chrono::steady_clock::now()),
        m_tickStart(Ticks()) {}

  void BeginCall() override {
    if (m_inner != nullptr) m_inner->BeginCall();
    m_call = 0.0;
  }
  void Resume() override {
    m_start = Ticks();
    if (m_inner != nullptr) m_inner->Resume();
  }
  void Pause() override {
    if (m_inner != nullptr) m_inner->Pause();
    m_call += static_cast<double>(Ticks() - m_start) - m_overhead;
  }
  void EndCall(bool decide) override {
    if (m_inner != nullptr) m_inner->EndCall(decide);
    m_roundAll += m_call;
    if (!decide) return;
    m_roundSum += m_call;
    ++m_roundCalls;
    ++m_calls;
  }
  // Closes a round: its mean Decide time. One call is often shorter than the clock's step (10-20 ns
  // on a virtual machine); a round's mean over n calls is not, since steps fall at random offsets.
  void EndRound() {
    if (m_roundCalls == 0) return;
    m_decide.push_back(std::max(0.0, m_roundSum / static_cast<double>(m_roundCalls)));
    m_all.push_back(std::max(0.0, m_roundAll / static_cast<double>(m_roundCalls)));
    m_roundSum = 0.0;
    m_roundAll = 0.0;
    m_roundCalls = 0;
  }

  void Fill(ComputeStats& stats) {
    const double wall_ns =
        std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - m_wallStart).count();
    const double ticks = static_cast<double>(Ticks() - m_tickStart);
    const double ns_per_tick = ticks > 0.0 ? wall_ns / ticks : 1.0;
    stats.decide_calls = m_calls;
    stats.decide_rounds = m_decide.size();
    stats.clock_overhead_ns = m_overhead * ns_per_tick;
    if (m_decide.empty()) return;
    stats.decide_ns_median = Percentile(m_decide, 0.5) * ns_per_tick;
    stats.decide_ns_p10 = Percentile(m_decide, 0.1) * ns_per_tick;
    stats.decide_ns_p90 = Percentile(m_decide, 0.9) * ns_per_tick;
    stats.ns_per_robot_round = Percentile(m_all, 0.5) * ns_per_tick;
  }

 private:
  static double Percentile(std::vector<double>& values, double q) {
    const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + k, values.end());
    return values[static_cast<std::size_t>(k)];
  }

  // The median of many back-to-back readings: what an empty timed stretch measures (ticks).
  static double TickOverhead() {
    std::vector<std::uint64_t> samples(2001);
    for (std::uint64_t& sample : samples) {
      const std::uint64_t a = Ticks();
      sample = Ticks() - a;
    }
    std::nth_element(samples.begin(), samples.begin() + 1000, samples.end());
    return static_cast<double>(samples[1000]);
  }

  WorkMeter* m_inner;
  double m_overhead;
  std::chrono::steady_clock::time_point m_wallStart;
  std::uint64_t m_tickStart;
  std::uint64_t m_start = 0;
  double m_call = 0.0;
  double m_roundSum = 0.0;
  double m_roundAll = 0.0;
  std::uint64_t m_roundCalls = 0;
  std::uint64_t m_calls = 0;
  std::vector<double> m_decide;  // per round: mean ticks per Decide call
  std::vector<double> m_all;     // per round: Communicate + Decide ticks per robot
};

// Closes the clock's round after every round of the world.
class RoundCloser final : public Observer {
 public:
  explicit RoundCloser(CallClock& clock) : m_clock(clock) {}
  void OnRound(const World& world) override {
    (void)world;
    m_clock.EndRound();
  }

 private:
  CallClock& m_clock;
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
    const double robot_rounds =
        static_cast<double>(m_robots) * static_cast<double>(std::max<std::int64_t>(m_rounds, 1));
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
  return
      [factory = std::move(factory), &stats, meter](const ControllerContext& context) -> std::unique_ptr<Controller> {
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
  CallClock clock(meter);
  try {
    world = std::make_unique<World>(world_def, poses,
                                    MakeProbedFactory(MakeControllerFactory(scenario), report.probe, &clock));
  } catch (const DefinitionError& error) {
    throw scenario.ErrorAt(error.Key(), error.what());
  } catch (const ParamError& error) {
    throw scenario.ErrorAt("behavior.params." + error.Key(), error.what());
  }
  std::unique_ptr<Evaluator> evaluator = MakeEvaluator(scenario.behavior, scenario.params, scenario.world);
  BudgetObserver tally(scenario.robots, FixedLeader(scenario));
  world->RecordReadings(true);
  RoundCloser closer(clock);
  std::vector<Observer*> observers{evaluator.get(), &tally, &closer};
  report.rounds = RunRounds(*world, scenario.rounds, observers);
  const Outcome outcome = evaluator->Result();
  report.has_criterion = outcome.has_criterion;
  report.success = outcome.success;
  report.success_round = outcome.success_round;
  tally.Fill(report);
  clock.Fill(report.compute);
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
  json["success"] = report.has_criterion ? nlohmann::json(report.success) : nlohmann::json();
  json["success_round"] = report.success_round ? nlohmann::json(*report.success_round) : nlohmann::json();
  json["sensing"] = {{"readings_per_robot_round", report.readings_mean},
                     {"readings_max", report.readings_max},
                     {"leader_readings_per_robot_round", report.leader_readings_mean},
                     {"beacon_readings_per_robot_round", report.beacon_readings_mean},
                     {"other_readings_per_robot_round", report.other_readings_mean},
                     {"other_readings_max", report.other_readings_max},
                     {"requests_per_robot_round", report.requests_mean},
                     {"targets", report.targets}};
  json["radio"] = {
      {"bytes_per_robot_round", report.bytes_mean},           {"bytes_peak", report.bytes_peak},
      {"messages_per_round", report.messages_per_round},      {"messages_peak", report.messages_peak},
      {"channel_bytes_per_round", report.channel_bytes_mean}, {"channel_bytes_peak", report.channel_bytes_peak}};
  const ProbeStats& probe = report.probe;
  json["memory"] = {{"state_bytes_first_round_max",
                     probe.state_reported ? nlohmann::json(probe.state_bytes_first_max) : nlohmann::json()},
                    {"state_bytes_min", probe.state_reported ? OptionalJson(probe.state_bytes_min) : nlohmann::json()},
                    {"state_bytes_max", probe.state_reported ? OptionalJson(probe.state_bytes_max) : nlohmann::json()}};
  json["calls"] = {{"communicate", probe.communicate_calls}, {"decide", probe.decide_calls}};
  const ComputeStats& compute = report.compute;
  json["compute"] = {
      {"threads", 1},
      {"decide_calls_timed", compute.decide_calls},
      {"decide_rounds", compute.decide_rounds},
      {"decide_ns_median", compute.decide_ns_median},
      {"decide_ns_p10", compute.decide_ns_p10},
      {"decide_ns_p90", compute.decide_ns_p90},
      {"ns_per_robot_round", compute.ns_per_robot_round},
      {"clock_overhead_ns", compute.clock_overhead_ns},
      {"instructions_per_robot_round",
       compute.instructions_per_robot_round ? nlohmann::json(*compute.instructions_per_robot_round) : nlohmann::json()},
      {"instructions_counter",
       compute.instructions_counter.empty() ? nlohmann::json() : nlohmann::json(compute.instructions_counter)}};
  return json;
}

std::string BudgetText(const BudgetReport& report) {
  const ProbeStats& probe = report.probe;
  const std::string state =
      probe.state_reported && probe.state_bytes_max
          ? fmt::format("{} .. {} bytes per robot", *probe.state_bytes_min, *probe.state_bytes_max)
          : std::string("not reported by the behavior");
  std::string text =
      fmt::format("{} ({}, n = {}, sigma = {}, seed {}): {} after {} rounds\n", report.scenario, report.behavior,
                  report.robots, report.sigma, report.seed,
                  !report.has_criterion ? std::string("no criterion")
                  : report.success      ? fmt::format("success at round {}", report.success_round.value_or(-1))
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
  const ComputeStats& compute = report.compute;
  text += fmt::format(
      "  compute   {:.1f} ns per Decide (median over {} rounds of the round's mean, one thread; 10-90% {:.1f} .. "
      "{:.1f} ns)\n",
      compute.decide_ns_median, compute.decide_rounds, compute.decide_ns_p10, compute.decide_ns_p90);
  text += fmt::format(
      "            {:.1f} ns per robot per round (median; Communicate + Decide, sensor calls excluded); {}\n",
      compute.ns_per_robot_round,
      compute.instructions_per_robot_round
          ? fmt::format("{:.0f} instructions per robot-round ({})", *compute.instructions_per_robot_round,
                        compute.instructions_counter)
          : std::string("instructions not counted (needs valgrind)"));
  return text;
}

}  // namespace bristle
