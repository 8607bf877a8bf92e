// SPDX-License-Identifier: MIT
// `bristle sweep` over MPI ranks (mpirun -n N) and/or restricted to one shard (--shard K/N), and
// `bristle merge` (docs/cluster.md). The plain local sweep is RunSweep (<bristle/studies/sweep.h>); this
// writes the same runs.jsonl records, resumes the same way, and rank 0 writes the same tables.
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bristle/studies/shard.h"
#include "bristle/studies/sweep.h"
#include "sweep_command.h"

namespace bristle::app {

/// How a distributed or sharded sweep runs.
struct DistributedSweepOptions {
  bool mpi = false;                     ///< distribute the runs over the MPI ranks (MPI_Init is called)
  int threads = 1;                      ///< compute threads in each rank (or in this process without MPI)
  std::string shard;                    ///< "K/N": run only this slice of the plan, into its own folder (no tables)
  std::optional<std::size_t> run_limit; ///< stop after this many new runs
  bool plots = true;                    ///< rank 0 draws the PNG plots after the tables (not for a shard)
  bool progress = false;                ///< rank 0 draws the runs progress bar on standard error
};

/// Runs the sweep of `make_spec()` into `dir`: every rank makes the spec and expands the plan, rank 0 claims the folder, skips the runs
/// already in dir/runs.jsonl, hands out the rest, appends each record as it arrives, and (without a shard) writes
/// the tables and plots. Prints the summary on rank 0. Returns the exit code (0, 2 bad input, 1 failure,
/// 128 + signal); every message goes to standard error from rank 0 only.
int RunDistributedSweep(const std::function<SweepSpec()>& make_spec, const std::filesystem::path& dir,
                        const DistributedSweepOptions& options);

/// The options `bristle sweep` takes for distribution.
struct DistributionArgs {
  bool mpi = false;   ///< --mpi: distribute over MPI ranks even when no launcher was detected
  std::string shard;  ///< --shard K/N ("" = the whole grid)
};

/// Adds --mpi and --shard K/N to the `sweep` subcommand.
void AddDistributionOptions(CLI::App& sweep, DistributionArgs& args);

/// True when a sweep goes through RunDistributedSweep: --mpi, --shard, or started by an MPI launcher.
bool WantsDistribution(const DistributionArgs& args);

/// `bristle sweep` with --mpi or --shard, or under an MPI launcher: the grid of `sweep` run by
/// RunDistributedSweep. Returns the exit code.
int CommandDistributedSweep(const SweepArgs& sweep, const DistributionArgs& args);

/// The options of `bristle merge`.
struct MergeArgs {
  std::vector<std::string> shards;  ///< SHARD_DIR... (every shard 1/N ... N/N once)
  std::string out;                  ///< --out DIR
  bool no_plots = false;            ///< --no-plots: the tables only
};

/// Adds the `merge` subcommand to `app`, filling `args`; returns it.
CLI::App* AddMergeCommand(CLI::App& app, MergeArgs& args);

/// `bristle merge`: MergeShards, the plots, a summary line. Bad input throws UsageError (exit 2).
int CommandMerge(const MergeArgs& args);

}  // namespace bristle::app
