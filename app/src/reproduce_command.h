// SPDX-License-Identifier: MIT
// `bristle reproduce`: the command-line options of the reproduction report (RunReproduction,
// <bristle/studies/reproduce.h>), with the terminal's progress bars and Ctrl-C.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace bristle::app {

/// The options of `bristle reproduce`.
struct ReproduceArgs {
  bool quick = false;  ///< coarse grids and the first 4 seeds of --seeds (the crowd sweep 2); run in CI
  std::string seeds;   ///< --seeds A..B of every sweep; AddReproduceCommand sets ReproduceOptions' default (1001..1040)
  std::string out;     ///< output folder
  int jobs = 0;        ///< worker threads; 0 = all cores
  bool quiet = false;  ///< no progress bars
  std::vector<std::string> sets;  ///< --set key=value for every sweep
};

/// Adds the `reproduce` subcommand to `app`, filling `args`; returns it.
CLI::App* AddReproduceCommand(CLI::App& app, ReproduceArgs& args);

/// Runs the sweeps (resumable: each lives in OUT/sweeps/<id>/) and writes OUT/reproduction.md, OUT/sigma50.csv
/// and OUT/plots/; returns the exit code (a Ctrl-C throws Interrupted, finished runs kept).
int CommandReproduce(const ReproduceArgs& args);

}  // namespace bristle::app
