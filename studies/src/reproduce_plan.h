// SPDX-License-Identifier: MIT
// The plan of `bristle reproduce`: which shipped scenario each claim is tested on, over which grid, with
// which robust change switched off; and how one of its sweeps is run.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "bristle/registry/registry.h"
#include "bristle/studies/reproduce.h"
#include "bristle/studies/sweep.h"

namespace bristle::reproduce {

/// The seeds parameters were tuned on (inclusive): results on them are not fresh-seed estimates.
constexpr std::uint64_t kTunedSeedFirst = 1;
/// The last tuned seed (inclusive).
constexpr std::uint64_t kTunedSeedLast = 20;

/// A range of seeds first..last, inclusive (every cell of a sweep runs all of them: paired seeds).
struct Seeds {
  std::uint64_t first = 1;  ///< first seed (inclusive)
  std::uint64_t last = 1;   ///< last seed (inclusive)
  /// How many seeds the range holds.
  std::uint64_t Count() const { return last - first + 1; }
  /// "A..B", as `bristle sweep --seeds` takes it.
  std::string Text() const;
};

/// Quick mode's seeds a sweep: the first 4 of the range.
constexpr std::uint64_t kQuickSeeds = 4;
/// Quick mode's seeds for the crowd sweep (its cells are the largest swarms): the first 2 of the range.
constexpr std::uint64_t kQuickCrowdSeeds = 2;

/// The seeds of a sweep of `options`: seed_first..seed_last, or under options.quick its first `quick_count`
/// seeds (all of them when the range is shorter).
Seeds SweepSeeds(const ReproduceOptions& options, std::uint64_t quick_count = kQuickSeeds);

/// How `seeds` relate to the tuned seeds 1..20, for the report: "" when none of them is tuned, else a sentence.
std::string TunedSeedsNote(const Seeds& seeds);

/// One sweep of the reproduction: a shipped scenario, its grid and why it is run.
struct Job {
  std::string id;                   ///< folder name under sweeps/
  std::string scenario;             ///< shipped scenario
  std::vector<std::string> noise;   ///< sigma grid (room units)
  std::vector<std::string> robots;  ///< n grid (empty = the scenario's)
  Seeds seeds;                      ///< the seeds of every cell
  std::vector<std::string> sets;    ///< --set key=LIST
};

/// A robust change switched off alone: the parameter and the value that undoes it.
struct Ablation {
  std::string param;        ///< behavior parameter
  std::string off;          ///< the value that undoes the change
  std::string what;         ///< what switching it off means, for the table
  std::string noise = {};   ///< sigma where the change matters, when not the behavior's ablation sigma
  std::string robots = {};  ///< n where the change matters, when not the paper's n: the job runs `on` and `off` there
  std::string on = {};      ///< the robust default, for a job at its own n
};

/// One of the paper's four algorithms as the reproduction tests it.
struct BehaviorSetup {
  std::string letter;               ///< the paper's section letter
  std::string behavior;             ///< registered behavior name
  std::string scenario;             ///< shipped scenario of its figure
  std::string robots;               ///< the paper's n
  std::vector<std::string> noise;   ///< sigma grid (room units)
  std::string ablation_noise;       ///< sigma of the ablation table
  std::vector<Ablation> ablations;  ///< the robust changes switched off one at a time
  /// What a failed run's metrics say went wrong, in the terms of its criterion: text with {metric} (the run's
  /// value) and {metric*n} (the value times n, rounded: a fraction of the robots as a count) placeholders.
  std::string failure_text;
};

/// The sweep id of `ablation` of algorithm `letter`: LETTER-no-PARAM, with -nN when it runs at its own n.
std::string AblationId(const std::string& letter, const Ablation& ablation);

/// The four algorithms' setups (quick: coarser grids).
std::vector<BehaviorSetup> Setups(bool quick);

/// The parameter `param` of `behavior`, or nullptr when either is not registered.
const ParamSpec* FindParam(const std::string& behavior, const std::string& param);

/// C crossed with n and sigma on one circle (the neighbour-determination claim), on `seeds`.
Job CircleNeighbourJob(bool quick, const Seeds& seeds);

/// Every sweep of the reproduction, in report order, each on `seeds` (the crowd claim's sweep is
/// reproduce_crowd.cpp's).
std::vector<Job> PlanJobs(const std::vector<BehaviorSetup>& setups, bool quick, const Seeds& seeds);

/// The `bristle sweep` command line that makes `job`'s sweep in `dir`.
std::string CommandLine(const Job& job, const std::filesystem::path& dir);

/// The spec of a sweep of the shipped `scenario` on `seeds`; throws SweepError when it is not shipped.
SweepSpec ShippedSpec(const std::string& scenario, const Seeds& seeds);

/// Runs (or resumes) `plan` into `dir` on options.threads workers with the progress of `label`; throws
/// SweepStopped when options.stop turned true (finished runs stay in dir/runs.jsonl).
SweepResult RunJobSweep(const SweepPlan& plan, const std::filesystem::path& dir, const std::string& label,
                        const ReproduceOptions& options);

}  // namespace bristle::reproduce
