// SPDX-License-Identifier: MIT
// Hardware budgets (docs/budgets.md): what one run of a scenario asks of each robot's sensor,
// radio, memory and processor. Sensing and radio are counted from the world's reading log and
// messages; memory from each controller's StateBytes(); work through a WorkMeter that a
// benchmark supplies (instructions counted by perf_event_open or callgrind).
#pragma once

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bristle/engine/world.h"
#include "bristle/scenarios/scenario.h"

namespace bristle {

/// Counts work done inside controller calls; Resume and Pause always come in pairs.
class WorkMeter {
 public:
  virtual ~WorkMeter() = default;
  /// Starts (or continues) counting: a controller call begins, or a sensor call inside it returned.
  virtual void Resume() = 0;
  /// Stops counting: a controller call ended, or it is about to ask the simulated sensor.
  virtual void Pause() = 0;
  /// A controller call (Communicate or Decide) is about to begin; its first Resume follows.
  virtual void BeginCall() {}
  /// The call begun last ended (its last Pause came first); `decide` tells Decide from Communicate.
  virtual void EndCall(bool decide) { (void)decide; }
};

/// What the controllers' own work cost on this machine, measured on one thread with the sensor calls
/// inside Communicate/Decide excluded (they are the simulator's work, not the robot's).
struct ComputeStats {
  std::uint64_t decide_calls = 0;   ///< Decide calls timed
  std::uint64_t decide_rounds = 0;  ///< rounds with Decide calls
  /// Median over rounds of the round's mean wall time per Decide call (ns). Per round, because one call
  /// can be shorter than the clock's step (10-20 ns on a virtual machine); a mean over n calls is not.
  double decide_ns_median = 0.0;
  double decide_ns_p10 = 0.0;       ///< 10th percentile over rounds of the same (ns): the spread's lower end
  double decide_ns_p90 = 0.0;       ///< 90th percentile over rounds (ns): the spread's upper end
  double ns_per_robot_round = 0.0;  ///< median over rounds of Communicate + Decide time per robot (ns)
  double clock_overhead_ns = 0.0;   ///< an empty timed stretch (time-stamp counter), subtracted from every stretch (ns)
  std::optional<double>
      instructions_per_robot_round;  ///< Communicate + Decide instructions per robot-round, when counted
  std::string instructions_counter;  ///< what counted them ("callgrind"), "" when not counted
};

/// Wraps `factory` so that every controller it builds is measured: sensor calls made inside
/// Communicate/Decide are excluded from `meter` (it may be null), calls are counted and
/// StateBytes() is sampled after every Decide into `stats`. `stats` must outlive the world.
struct ProbeStats {
  std::uint64_t communicate_calls = 0;         ///< Communicate calls made
  std::uint64_t decide_calls = 0;              ///< Decide calls made
  std::optional<std::size_t> state_bytes_min;  ///< smallest StateBytes() seen (bytes); nullopt = not reported
  std::optional<std::size_t> state_bytes_max;  ///< largest StateBytes() seen (bytes)
  std::size_t state_bytes_first_max = 0;       ///< largest StateBytes() at the first Decide (bytes)
  bool state_reported = true;                  ///< every controller reported StateBytes()
};

/// The measuring factory described at ProbeStats.
ControllerFactory MakeProbedFactory(ControllerFactory factory, ProbeStats& stats, WorkMeter* meter);

/// What one run needed, per robot and round (means over robots x rounds run).
struct BudgetReport {
  std::string scenario;                       ///< scenario name
  std::string behavior;                       ///< behavior name
  int robots = 0;                             ///< n
  double sigma = 0.0;                         ///< sensing.sigma (room units)
  std::uint64_t seed = 0;                     ///< seed
  std::int64_t rounds = 0;                    ///< rounds run
  bool has_criterion = true;                  ///< false: the behavior has no success criterion (success is then null)
  bool success = false;                       ///< the behavior's success criterion held
  std::optional<std::int64_t> success_round;  ///< first round it held

  // Sensing: a reading is one distinct target (robot or beacon) read with a value by one robot in one round.
  double readings_mean = 0.0;           ///< readings per robot per round
  std::int64_t readings_max = 0;        ///< most readings by one robot in one round
  double leader_readings_mean = 0.0;    ///< readings of the behavior's fixed leader (leader_uid) per robot per round
  double beacon_readings_mean = 0.0;    ///< readings of beacons per robot per round
  double other_readings_mean = 0.0;     ///< readings of other robots per robot per round
  std::int64_t other_readings_max = 0;  ///< most other-robot readings by one robot in one round
  double requests_mean = 0.0;  ///< Distance/BeaconDistance calls per robot per round (repeats and misses included)
  std::string targets;         ///< in words: "leader", "beacon", "all robots", "k nearest robots", joined by " + "

  // Radio.
  double bytes_mean = 0.0;          ///< payload bytes sent per robot per round
  std::int64_t bytes_peak = 0;      ///< most bytes one robot sent in one round (= largest message)
  double messages_per_round = 0.0;  ///< messages sent per round (whole swarm)
  std::int64_t messages_peak = 0;   ///< most messages in one round
  double channel_bytes_mean = 0.0;  ///< payload bytes on the air per round (whole swarm: a shared channel carries all)
  std::int64_t channel_bytes_peak = 0;  ///< most payload bytes on the air in one round

  // Memory and calls.
  ProbeStats probe;  ///< calls and StateBytes() seen

  // Compute.
  ComputeStats compute;  ///< time (and instructions, when counted) in the controllers
};

/// Runs `scenario` (its world, evaluator and round limit, no output files, one thread) and measures
/// it, timing every controller call; `meter` (may be null) also counts work inside controller calls.
/// Throws ScenarioError for bad input.
BudgetReport MeasureBudget(const Scenario& scenario, WorkMeter* meter = nullptr);

/// The report as JSON (budget.json): every field above, grouped as sensing, radio, memory, calls, compute.
nlohmann::json BudgetJson(const BudgetReport& report);

/// The report as a short aligned text table for the terminal.
std::string BudgetText(const BudgetReport& report);

}  // namespace bristle
