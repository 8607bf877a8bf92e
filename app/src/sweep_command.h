// SPDX-License-Identifier: MIT
// `bristle sweep`: a grid of runs over noise, swarm size, seeds and --set lists (docs/sweeps.md).
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "bristle/studies/sweep.h"

namespace bristle::app {

/// The options of `bristle sweep` as given.
struct SweepArgs {
  std::string scenario;             ///< scenario file or shipped name
  std::string noise;                ///< --noise LIST (room units)
  std::string robots;               ///< --robots LIST
  std::string seeds = "1..20";      ///< --seeds A..B
  std::vector<std::string> sets;    ///< --set key=LIST (repeatable)
  int jobs = 0;                     ///< -j N worker threads; 0 = all cores
  std::string out;                  ///< --out DIR
  bool quiet = false;               ///< no progress bar
  bool no_plots = false;            ///< skip the PNG plots
  std::size_t run_limit = 0;        ///< hidden --run-limit N: stop after N new runs (0 = none; tests use it)
};

/// Adds the `sweep` subcommand to `app`, filling `args`; returns it.
CLI::App* AddSweepCommand(CLI::App& app, SweepArgs& args);

/// The grid `args` describe (scenario found, lists parsed); throws UsageError or SweepError on bad input.
SweepSpec SweepSpecFromArgs(const SweepArgs& args);

/// Runs `bristle sweep`; bad input throws UsageError or ScenarioError (exit 2).
int CommandSweep(const SweepArgs& args);

/// Worker threads for -j 0: every core the machine reports (at least 1).
int DefaultJobs();

/// A progress callback drawing "label [===>  ] done/total runs  x runs/s  ETA t s" on standard error,
/// at most ten times a second; draws nothing unless `enabled`.
SweepProgress RunsProgressBar(std::string label, bool enabled);

/// Finishes the bar's line (call after RunSweep when the bar was enabled).
void EndRunsProgressBar(bool enabled);

}  // namespace bristle::app
