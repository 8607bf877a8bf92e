// SPDX-License-Identifier: MIT
#include "sweep_mpi_run.h"

#include <fmt/format.h>
#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "bristle/studies/sweep_mpi.h"
#include "bristle/studies/sweep_plot.h"
#include "files.h"
#include "interrupt.h"
#include "progress.h"
#include "sweep_command.h"

namespace bristle::app {
namespace {

constexpr int kExitUsage = 2;
constexpr int kExitFailure = 1;

// Runs `step`, turning what it throws into the exit code and message the CLI would give.
template <typename Step>
RankProblem Capture(Step&& step) {
  try {
    step();
    return {};
  } catch (const Interrupted& stop) {
    return {InterruptExitCode(stop.Signal()), fmt::format("{}; finished runs are kept in runs.jsonl", stop.what())};
  } catch (const ScenarioError& error) {
    return {kExitUsage, error.what()};
  } catch (const SweepError& error) {
    return {kExitUsage, error.what()};
  } catch (const UsageError& error) {
    return {kExitUsage, error.what()};
  } catch (const std::exception& error) {
    return {kExitFailure, fmt::format("error: {}", error.what())};
  }
}

// With MPI, every rank learns every rank's problem; without, the process's own is the answer.
RankProblem Agree(const MpiSession* session, const RankProblem& mine) {
  return session != nullptr ? AgreeOnProblems(*session, mine) : mine;
}

int Report(const MpiSession* session, const RankProblem& problem) {
  if (problem.code != 0 && (session == nullptr || session->Rank() == 0)) {
    fmt::print(stderr, "bristle: {}\n", problem.message);
  }
  return problem.code;
}

void DrawPlots(const std::filesystem::path& dir, const std::string& title) {
  const PlotResult plots = WriteSweepPlots(dir, title);
  for (const auto& image : plots.images) std::cout << "wrote " << image.string() << "\n";
  if (!plots.note.empty()) std::fputs(("bristle: " + plots.note + "\n").c_str(), stderr);
}

}  // namespace

int RunDistributedSweep(const std::function<SweepSpec()>& make_spec, const std::filesystem::path& dir,
                        const DistributedSweepOptions& options) {
  std::unique_ptr<MpiSession> owned;
  if (options.mpi) {
    const RankProblem started = Capture([&] { owned = std::make_unique<MpiSession>(); });
    if (started.code != 0) return Report(nullptr, started);
  }
  const MpiSession* session = owned.get();
  const bool root = session == nullptr || session->Rank() == 0;
  const int ranks = session != nullptr ? session->Size() : 1;
  const auto start = std::chrono::steady_clock::now();

  // Every rank expands the plan from the same command line; only rank 0 touches the folder.
  std::optional<SweepPlan> plan;
  std::optional<Shard> shard;
  SweepResume resume;
  std::unique_ptr<RunsFile> runs;
  RankProblem problem = Capture([&] {
    if (options.threads < 1) throw UsageError(fmt::format("-j {}: at least one worker thread", options.threads));
    if (!options.shard.empty()) shard = ParseShard(options.shard);
    plan = SweepPlan::Expand(make_spec());
    if (!root) return;
    resume = ResumeSweep(*plan, dir, shard, options.run_limit);
    runs = std::make_unique<RunsFile>(dir / "runs.jsonl");
  });
  problem = Agree(session, problem);
  if (problem.code != 0) return Report(session, problem);

  // A node with another scenario file or another bristle would compute other runs under the same keys.
  if (session != nullptr) {
    const std::string mine = fmt::format("fingerprint {}, {} runs", plan->Fingerprint(), plan->Runs().size());
    const std::string rank0 = BroadcastText(*session, mine);
    RankProblem differs;
    if (mine != rank0) {
      differs = {kExitUsage, fmt::format("this rank's plan ({}) differs from rank 0's ({}): every node needs the same "
                                         "scenario file and the same bristle",
                                         mine, rank0)};
    }
    problem = Agree(session, differs);
    if (problem.code != 0) return Report(session, problem);
  }

  const std::string label = shard ? plan->Name() + " " + ShardName(*shard) : plan->Name();
  const bool bar = root && options.progress;
  const SweepProgress progress = RunsProgressBar(label, bar);
  std::size_t ran = 0;
  DistributedWork work;
  work.pending = resume.pending;
  work.threads = options.threads;
  work.compute = [&](std::size_t index) { return RunOne(*plan, index).dump(); };
  work.stop = [] {
    const int signal_number = InterruptSignal();
    return signal_number != 0 ? RankProblem{InterruptExitCode(signal_number), Interrupted(signal_number).what()}
                              : RankProblem{};
  };
  work.deliver = [&](std::size_t index, const std::string& text) {
    nlohmann::json record = nlohmann::json::parse(text);
    runs->Append(record);
    resume.records[index] = std::move(record);
    ++ran;
    if (progress) progress(resume.done + ran, resume.slice, ran);
  };
  RankProblem distributed;
  const RankProblem tables = Capture([&] {
    distributed = DistributeRuns(session, work);
    EndRunsProgressBar(bar);
    // Also after a failure, over the runs done (as the local sweep does).
    if (root && !shard) WriteTables(*plan, resume.records, dir);
  });
  problem = Agree(session, distributed.code != 0 ? distributed : tables);
  if (problem.code != 0) return Report(session, problem);
  if (!root) return 0;

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string where = session != nullptr
                                ? fmt::format("{} MPI rank{} x {} thread{}", ranks, ranks > 1 ? "s" : "",
                                              options.threads, options.threads > 1 ? "s" : "")
                                : fmt::format("{} thread{}", options.threads, options.threads > 1 ? "s" : "");
  const bool complete = resume.done + ran == resume.slice;
  std::cout << fmt::format("{}: {} runs ({} already in {}, {} run now in {:.1f} s on {}){}\n", label, resume.slice,
                           resume.done, (dir / "runs.jsonl").string(), ran, seconds, where,
                           complete ? "" : "; incomplete (run limit): rerun the same command to resume");
  if (shard) {
    std::cout << "merge every shard with `bristle merge SHARD_DIR... --out DIR` for the tables\n";
    return 0;
  }
  std::cout << fmt::format("wrote {} and {}\n", (dir / "table.csv").string(), (dir / "sigma50.csv").string());
  if (options.plots) DrawPlots(dir, plan->Name());
  return 0;
}

void AddDistributionOptions(CLI::App& sweep, DistributionArgs& args) {
  sweep.add_flag(
      "--mpi", args.mpi,
      "distribute the runs over MPI ranks (automatic under mpirun/mpiexec or srun --mpi=pmix; docs/cluster.md)");
  sweep.add_option("--shard", args.shard,
                   "run slice K of N of the grid (runs i with i % N == K-1) into --out; "
                   "combine the shards with `bristle merge`");
}

bool WantsDistribution(const DistributionArgs& args) {
  return args.mpi || !args.shard.empty() || StartedByMpiLauncher();
}

int CommandDistributedSweep(const SweepArgs& sweep, const DistributionArgs& args) {
  DistributedSweepOptions options;
  options.mpi = args.mpi || StartedByMpiLauncher();
  // Under MPI the ranks are the parallelism (one per core); threads in a rank are for hybrid set-ups.
  options.threads = sweep.jobs > 0 ? sweep.jobs : options.mpi ? 1 : DefaultJobs();
  options.shard = args.shard;
  if (sweep.run_limit > 0) options.run_limit = sweep.run_limit;
  options.progress = !sweep.quiet && StderrIsTerminal();
  options.plots = !sweep.no_plots;
  return RunDistributedSweep([&] { return SweepSpecFromArgs(sweep); }, sweep.out, options);
}

CLI::App* AddMergeCommand(CLI::App& app, MergeArgs& args) {
  CLI::App* merge = app.add_subcommand(
      "merge", "combine the shards of a sweep (bristle sweep --shard K/N) into one runs.jsonl, table.csv, sigma50.csv");
  merge->add_option("shards", args.shards, "shard folders: every shard 1/N ... N/N of one sweep, once")->required();
  merge->add_option("--out", args.out, "folder for the merged sweep (not one of the shards)")->required();
  merge->add_flag("--no-plots", args.no_plots, "write the tables only");
  return merge;
}

int CommandMerge(const MergeArgs& args) {
  const std::vector<std::filesystem::path> dirs(args.shards.begin(), args.shards.end());
  const std::filesystem::path out(args.out);
  MergeReport report;
  try {
    report = MergeShards(dirs, out);
  } catch (const SweepError& error) {
    throw UsageError(error.what());
  }
  std::cout << fmt::format("{}: merged {} shards, {} runs; wrote {}, {} and {}\n", report.scenario, report.shards,
                           report.runs, (out / "runs.jsonl").string(), (out / "table.csv").string(),
                           (out / "sigma50.csv").string());
  if (!args.no_plots) DrawPlots(out, report.scenario);
  return 0;
}

}  // namespace bristle::app
