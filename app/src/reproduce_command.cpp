// SPDX-License-Identifier: MIT
#include "reproduce_command.h"

#include <fmt/format.h>
#include <chrono>
#include <tuple>

#include "bristle/studies/reproduce.h"
#include "files.h"
#include "interrupt.h"
#include "progress.h"
#include "sweep_command.h"

namespace bristle::app {

CLI::App* AddReproduceCommand(CLI::App& app, ReproduceArgs& args) {
  CLI::App* command = app.add_subcommand("reproduce",
                                         "run the sweeps that test each claim of the paper's Results and write "
                                         "reproduction.md, plots and sigma50.csv");
  command->add_flag("--quick", args.quick,
                    "coarse grids and the first 4 seeds of --seeds (the crowd sweep its first 2; with the default "
                    "range 1001..1004): a smoke test (CI)");
  const ReproduceOptions defaults;
  args.seeds = fmt::format("{}..{}", defaults.seed_first, defaults.seed_last);
  command
      ->add_option("--seeds", args.seeds,
                   "seeds A..B of every sweep, the same in every cell (paired seeds); the parameters were tuned on "
                   "1..20, so the default is a fresh range")
      ->capture_default_str();
  command->add_option("--out", args.out, "output folder (resumable)")->required();
  command->add_option("-j,--jobs", args.jobs, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));
  command->add_flag("--quiet", args.quiet, "no progress bars");
  command->add_option("--set", args.sets,
                      "set a scenario key in every sweep, one value: --set key.path=value (repeatable; e.g. "
                      "physics.lazy_joints=true)");
  return command;
}

int CommandReproduce(const ReproduceArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  ReproduceOptions options;
  try {
    std::tie(options.seed_first, options.seed_last) = ParseSeedRange(args.seeds);  // the parser of sweep --seeds
  } catch (const SweepError& error) {
    throw UsageError(error.what());
  }
  options.out = args.out;
  PrepareOutputDir(options.out);
  options.quick = args.quick;
  options.sets = args.sets;
  options.threads = args.jobs > 0 ? args.jobs : DefaultJobs();
  const bool bar = !args.quiet && StderrIsTerminal();
  options.stop = [] { return InterruptSignal() != 0; };
  options.progress = [bar](const std::string& label) { return RunsProgressBar(label, bar); };
  options.progress_done = [bar] { EndRunsProgressBar(bar); };
  if (!args.quiet) options.note = [](const std::string& line) { fmt::print(stderr, "bristle: {}\n", line); };
  ReproduceResult result;
  try {
    result = RunReproduction(options);
  } catch (const SweepStopped&) {
    ThrowIfInterrupted();  // a Ctrl-C: every finished run is in its sweep's runs.jsonl
    throw;
  }
  fmt::print("reproduce: {} sweeps in {:.0f} s; wrote {}, {} and {}\n", result.sweeps,
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), result.report.string(),
             result.sigma50.string(), result.plots.string());
  return 0;
}

}  // namespace bristle::app
