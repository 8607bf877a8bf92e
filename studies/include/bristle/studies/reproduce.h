// SPDX-License-Identifier: MIT
// The reproduction report (`bristle reproduce`): the sweeps that test each claim of the paper's Results
// paragraphs, and the report (reproduction.md, plots, sigma50.csv) that says whether each claim holds
// (docs/reproduction.md is its output). The plan of sweeps is reproduce_plan.cpp, the counts and tests
// over their runs reproduce_stats.cpp, the report's sections reproduce.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "bristle/studies/sweep.h"

namespace bristle {

/// How RunReproduction works and reports.
struct ReproduceOptions {
  std::filesystem::path out;  ///< output folder (resumable: each sweep lives in OUT/sweeps/<id>/); must exist
  bool quick = false;  ///< coarser grids and the first 4 seeds of the range (the crowd sweep 2): a smoke test for CI
  /// First seed of every sweep (inclusive). Parameters were tuned on seeds 1..20, so the default range is fresh.
  std::uint64_t seed_first = 1001;
  /// Last seed of every sweep (inclusive): every cell runs seed_first..seed_last (paired seeds), crowd sweep included.
  std::uint64_t seed_last = 1040;
  int threads = 1;  ///< worker threads of every sweep
  /// Scenario settings ("key=value", one value each) added to every sweep and to the budget runs, e.g. to check
  /// the claims under physics.lazy_joints; keys a sweep sweeps or sets itself are refused (SweepError).
  std::vector<std::string> sets;
  /// Asked between rounds and between sweeps; once true, the reproduction throws SweepStopped (every finished run
  /// is kept in its sweep's runs.jsonl, and no report is written over a partial set). Empty = never.
  StopRequest stop;
  /// The progress callback of the sweep named `label` (empty, or returning an empty callback, for none).
  std::function<SweepProgress(const std::string& label)> progress;
  /// Called after each sweep, when its progress callback is done (to end a progress line); may be empty.
  std::function<void()> progress_done;
  /// A line for the user after each sweep ("sweep A: 96 runs (0 reused) in 12.0 s"); may be empty.
  std::function<void(const std::string& line)> note;
};

/// What RunReproduction wrote.
struct ReproduceResult {
  std::size_t sweeps = 0;         ///< sweeps run or resumed (the crowd sweep not counted)
  std::filesystem::path report;   ///< OUT/reproduction.md
  std::filesystem::path sigma50;  ///< OUT/sigma50.csv
  std::filesystem::path plots;    ///< OUT/plots/
};

/// Runs (or resumes) every sweep of the reproduction and writes OUT/reproduction.md, OUT/sigma50.csv and
/// OUT/plots/. Throws SweepStopped when `options.stop` turned true, ScenarioError or SweepError for a shipped
/// scenario that does not load, FileWriteError when an output cannot be written.
ReproduceResult RunReproduction(const ReproduceOptions& options);

}  // namespace bristle
