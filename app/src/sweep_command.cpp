// SPDX-License-Identifier: MIT
#include "sweep_command.h"

#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <iostream>
#include <memory>
#include <thread>

#include "files.h"
#include "interrupt.h"
#include "progress.h"
#include "bristle/studies/sweep_plot.h"

namespace bristle::app {

int DefaultJobs() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

SweepProgress RunsProgressBar(std::string label, bool enabled) {
  if (!enabled) return {};
  struct State {
    std::string label;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point last{};
  };
  auto state = std::make_shared<State>();
  state->label = std::move(label);
  return [state](std::size_t done, std::size_t total, std::size_t new_runs) {
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - state->last < std::chrono::milliseconds(100)) return;
    state->last = now;
    constexpr std::size_t kWidth = 30;
    const double seconds = std::chrono::duration<double>(now - state->start).count();
    const std::size_t filled = total > 0 ? done * kWidth / total : kWidth;
    std::string bar(kWidth, ' ');
    for (std::size_t i = 0; i < filled && i < kWidth; ++i) bar[i] = '=';
    if (filled < kWidth) bar[filled] = '>';
    // The rate counts only runs made by this call: skipped ones cost nothing.
    const double rate = seconds > 0.0 ? static_cast<double>(new_runs) / seconds : 0.0;
    const std::string eta = rate > 0.0 ? fmt::format("ETA {:.0f} s", static_cast<double>(total - done) / rate) : "ETA --";
    std::fputs(fmt::format("\r{} [{}] {}/{} runs  {:.2f} runs/s  {}\x1b[K", state->label, bar, done, total, rate, eta).c_str(),
               stderr);
    std::fflush(stderr);
  };
}

void EndRunsProgressBar(bool enabled) {
  if (enabled) std::fputs("\n", stderr);
}

CLI::App* AddSweepCommand(CLI::App& app, SweepArgs& args) {
  CLI::App* sweep = app.add_subcommand("sweep", "run a grid of seeds x noise x n x --set lists; write runs.jsonl, table.csv, "
                                                "sigma50.csv and plots (docs/sweeps.md)");
  sweep->add_option("scenario", args.scenario, "scenario file, or the name of a shipped scenario")->required();
  sweep->add_option("--noise", args.noise, "distance noise standard deviations, such as 0,0.05,0.1 (sets sensing.sigma)");
  sweep->add_option("--robots", args.robots, "swarm sizes, such as 10,20,40 (sets robots)");
  sweep->add_option("--seeds", args.seeds, "seeds A..B, the same in every cell (paired seeds)")->capture_default_str();
  sweep->add_option("--set", args.sets, "any scenario key, one value or a list: --set key.path=v1,v2 (repeatable)");
  sweep->add_option("-j,--jobs", args.jobs, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024))->capture_default_str();
  sweep->add_option("--out", args.out, "sweep folder (resumable: a rerun skips the runs already in it)")->required();
  sweep->add_flag("--quiet", args.quiet, "no progress bar");
  sweep->add_flag("--no-plots", args.no_plots, "write the tables only");
  // Tests interrupt a sweep deterministically with this instead of killing it at some moment.
  sweep->add_option("--run-limit", args.run_limit, "stop after N new runs")->group("");
  return sweep;
}

SweepSpec SweepSpecFromArgs(const SweepArgs& args) {
  SweepSpec spec;
  const auto file = FindScenarioFile(args.scenario);
  if (!file) {
    throw UsageError(fmt::format("scenario '{}' not found: not a file, and not a shipped scenario in {} (see `bristle list`)",
                                 args.scenario, ShippedScenarioDir().string()));
  }
  spec.scenario_file = *file;
  if (!args.noise.empty()) spec.noise = ParseSweepList(args.noise, "--noise");
  if (!args.robots.empty()) spec.robots = ParseSweepList(args.robots, "--robots");
  std::tie(spec.seed_first, spec.seed_last) = ParseSeedRange(args.seeds);
  for (const std::string& set : args.sets) AddSetOption(spec, set);
  return spec;
}

int CommandSweep(const SweepArgs& args) {
  SweepPlan plan;
  try {
    plan = SweepPlan::Expand(SweepSpecFromArgs(args));
  } catch (const SweepError& error) {
    throw UsageError(error.what());
  }

  SweepOptions options;
  options.jobs = args.jobs > 0 ? args.jobs : DefaultJobs();
  if (args.run_limit > 0) options.run_limit = args.run_limit;
  const bool bar = !args.quiet && StderrIsTerminal();
  options.progress = RunsProgressBar(plan.Name(), bar);
  options.stop = [] { return InterruptSignal() != 0; };
  const auto start = std::chrono::steady_clock::now();
  SweepResult result;
  try {
    result = RunSweep(plan, args.out, options);
  } catch (const SweepError& error) {
    EndRunsProgressBar(bar);
    throw UsageError(error.what());
  }
  EndRunsProgressBar(bar);
  if (result.stopped) {
    // Ctrl-C: the finished runs are in runs.jsonl and the tables cover them; the run in flight is dropped.
    std::fputs(fmt::format("bristle: interrupted; {} of {} runs kept in {}, the tables cover them; rerun the same "
                           "command to resume\n",
                           result.skipped + result.ran, result.total, (std::filesystem::path(args.out) / "runs.jsonl").string())
                   .c_str(),
               stderr);
    ThrowIfInterrupted();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::filesystem::path dir(args.out);
  std::cout << fmt::format("{}: {} runs in {} cells ({} already in {}, {} run now in {:.1f} s on {} threads){}\n",
                           plan.Name(), result.total, plan.Cells().size(), result.skipped, (dir / "runs.jsonl").string(),
                           result.ran, seconds, options.jobs,
                           result.complete ? "" : "; incomplete (run limit): rerun the same command to resume");
  std::cout << fmt::format("wrote {} and {}\n", (dir / "table.csv").string(), (dir / "sigma50.csv").string());
  if (!args.no_plots) {
    const PlotResult plots = WriteSweepPlots(dir, plan.Name());
    for (const auto& image : plots.images) std::cout << "wrote " << image.string() << "\n";
    if (!plots.note.empty()) std::fputs(("bristle: " + plots.note + "\n").c_str(), stderr);
  }
  return 0;
}

}  // namespace bristle::app
