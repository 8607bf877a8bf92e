// SPDX-License-Identifier: MIT
#include "reproduce.h"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "bristle/behaviors/registry.h"
#include "bristle/scenarios/budget.h"
#include "bristle/scenarios/sweep.h"
#include "files.h"
#include "interrupt.h"
#include "progress.h"
#include "reproduce_crowd.h"
#include "sweep_command.h"
#include "sweep_plot.h"

namespace bristle::app {
namespace {

// One sweep of the reproduction: a shipped scenario, its grid and why it is run.
struct Job {
  std::string id;                    // folder name under sweeps/
  std::string scenario;              // shipped scenario
  std::vector<std::string> noise;    // sigma grid
  std::vector<std::string> robots;   // n grid (empty = the scenario's)
  std::uint64_t seeds = 10;          // seeds 1..seeds
  std::vector<std::string> sets;     // --set key=LIST
};

struct Finished {
  Job job;
  SweepPlan plan;
  SweepResult result;
  double seconds = 0.0;
  PlotResult plots;
};

// A robust change switched off alone: the parameter and the value that undoes it.
struct Ablation {
  std::string param;
  std::string off;
  std::string what;
  std::string noise = {};   // sigma where the change matters, when not the behavior's ablation sigma
  std::string robots = {};  // n where the change matters, when not the paper's n: the job runs `on` and `off` there
  std::string on = {};      // the robust default, for a job at its own n
};

struct BehaviorSetup {
  std::string letter;             // the paper's section letter
  std::string behavior;
  std::string scenario;
  std::string robots;             // the paper's n
  std::vector<std::string> noise; // sigma grid
  std::string ablation_noise;     // sigma of the ablation table
  std::vector<Ablation> ablations;
};

std::vector<BehaviorSetup> Setups(bool quick) {
  // Grids centre on each claim's noise range; the ablation sigma is where robust and literal differ most
  // in the behaviors' own measurements (docs/behaviors.md).
  const std::vector<std::string> a_noise = quick ? std::vector<std::string>{"0", "0.1", "0.3"}
                                                 : std::vector<std::string>{"0", "0.05", "0.1", "0.125", "0.2", "0.3"};
  const std::vector<std::string> b_noise = quick ? std::vector<std::string>{"0", "0.05"}
                                                 : std::vector<std::string>{"0", "0.01", "0.02", "0.05", "0.1"};
  const std::vector<std::string> c_noise = quick ? std::vector<std::string>{"0", "0.05"}
                                                 : std::vector<std::string>{"0", "0.01", "0.03", "0.05", "0.1", "0.2"};
  const std::vector<std::string> d_noise = quick ? std::vector<std::string>{"0", "0.2"}
                                                 : std::vector<std::string>{"0", "0.1", "0.2", "0.25", "0.3"};
  return {
      {"A", "rendezvous_leader", "fig1_rendezvous_leader", "15", a_noise, "0.1",
       {{"min_depth", "0", "deep-minimum test off (accept any minimum)"},
        {"restart_on_no_progress", "false", "restart only on a rising derivative"},
        {"touch_stop", "false", "no stop on touching a stopped robot"},
        {"confirm_rounds", "1", "stop on one reading"},
        {"touch_goal_factor", "100", "touches count at any distance from the leader"},
        // The blocked stop only acts at sigma 0, where nothing breaks a robot's loop at the crowd's edge.
        {"blocked_touch_factor", "0", "no stop after two blocked runs at the crowd's edge", "0"}}},
      {"B", "follow_leader", "fig2_follow_leader", "8", b_noise, "0.02",
       {{"min_depth", "0", "deep-minimum test off"},
        {"restart_on_no_progress", "false", "restart only on a rising derivative"},
        // The join test acts in a crowd (docs/behaviors.md, "B in a crowd"): at n = 8 few robots join through a chain.
        {"join_angle_deg", "0", "chain joins at any heading (the paper's rule)", "0", "24", "60"},
        {"join_min_closing", "0", "chain joins from blocked or sideways straight runs", "0", "24", "0.03"}}},
      // C at 0.01: at 0.05 robust C already fails (docs/behaviors.md), which would hide every change's effect.
      {"C", "circle", "fig3_circle", "15", c_noise, quick ? "0" : "0.01",
       {{"wide_band", "0", "the paper's narrow band"},
        {"edge_debounce_rounds", "1", "zone changes on one reading"},
        {"outer_approach_rate", "0", "no straight approach from far outside"},
        {"sanity_check", "false", "neighbour links trusted as found"},
        {"geometry_check_rounds", "0", "links kept while the readings contradict them"},
        // The noise-aware changes act where the fixed rules fail: at sigma 0.05 (docs/behaviors.md).
        {"noise_estimate_rounds", "0", "no noise estimate: one-round approach test, no edge hysteresis", "0.05"},
        {"approach_noise_margin", "0", "one-round approach test whatever the noise", "0.05"},
        {"edge_noise_margin", "0", "no hysteresis at the band edges", "0.05"},
        {"hold_entry_turn", "false", "entry turns swallowed by spacing stops", "0.05"},
        {"graze_rounds", "0", "the hard entry turn after a noisy graze of a band edge too", "0.05"}}},
      {"D", "com_rendezvous", "fig4_com_rendezvous", "20", d_noise, "0.1",
       {{"stop_scale", "0", "constant stop threshold"},
        {"min_depth_per_robot", "0", "deep-minimum test off"},
        {"restart_on_no_progress", "false", "restart only on a rising derivative"},
        {"touch_goal_factor", "0", "touches count at any distance"},
        {"single_nucleus", "false", "several stopped nuclei allowed"},
        {"restart_factor", "1", "restart at the threshold itself"},
        {"touch_window", "1", "'directly next to' judged on one reading"}}},
  };
}

bool HasParam(const std::string& behavior, const std::string& param) {
  const BehaviorInfo* info = FindBehavior(behavior);
  if (info == nullptr) return false;
  for (const ParamSpec& spec : info->params) {
    if (spec.name == param) return true;
  }
  return false;
}

const ParamSpec* FindParam(const std::string& behavior, const std::string& param) {
  const BehaviorInfo* info = FindBehavior(behavior);
  if (info == nullptr) return nullptr;
  for (const ParamSpec& spec : info->params) {
    if (spec.name == param) return &spec;
  }
  return nullptr;
}

std::string JoinList(const std::vector<std::string>& values, const char* separator = ",") {
  std::string text;
  for (std::size_t i = 0; i < values.size(); ++i) text += (i > 0 ? separator : "") + values[i];
  return text;
}

std::string CommandLine(const Job& job, const std::filesystem::path& dir) {
  std::string line = "bristle sweep " + job.scenario + " --noise " + JoinList(job.noise);
  if (!job.robots.empty()) line += " --robots " + JoinList(job.robots);
  line += fmt::format(" --seeds 1..{}", job.seeds);
  for (const std::string& set : job.sets) line += " --set " + set;
  return line + " --out " + dir.string();
}

// Counts over the runs of one sweep that match a noise level, an n and axis values.
struct Count {
  std::int64_t successes = 0;
  std::int64_t runs = 0;
  double metric_sum = 0.0;
  int metric_runs = 0;
  std::vector<std::optional<bool>> by_seed;  // outcome per seed offset, for paired comparisons
  double Rate() const { return runs > 0 ? static_cast<double>(successes) / static_cast<double>(runs) : NAN; }
  double Metric() const { return metric_runs > 0 ? metric_sum / metric_runs : NAN; }
};

using AxisMatch = std::vector<std::pair<std::string, std::string>>;

bool CellMatches(const SweepPlan& plan, const SweepCell& cell, std::optional<double> noise, std::optional<int> robots,
                 const AxisMatch& axes) {
  if (noise && std::abs(cell.noise - *noise) > 1e-12) return false;
  if (robots && cell.robots != *robots) return false;
  for (const auto& [key, value] : axes) {
    for (std::size_t a = 0; a < plan.Axes().size(); ++a) {
      if (plan.Axes()[a] == key && cell.axis_values[a] != value) return false;
    }
  }
  return true;
}

Count Query(const Finished& done, std::optional<double> noise, std::optional<int> robots, const AxisMatch& axes,
            const std::string& metric) {
  Count count;
  const SweepPlan& plan = done.plan;
  count.by_seed.resize(done.job.seeds);
  for (std::size_t i = 0; i < plan.Runs().size(); ++i) {
    const SweepRun& run = plan.Runs()[i];
    if (!done.result.records[i] || !CellMatches(plan, plan.Cells()[run.cell], noise, robots, axes)) continue;
    const nlohmann::json& record = *done.result.records[i];
    const bool success = record.value("success", false);
    ++count.runs;
    count.successes += success ? 1 : 0;
    const std::size_t offset = static_cast<std::size_t>(run.seed - 1);
    if (offset < count.by_seed.size()) count.by_seed[offset] = success;
    if (!metric.empty() && record["metrics"].contains(metric) && record["metrics"][metric].is_number()) {
      count.metric_sum += record["metrics"][metric].get<double>();
      ++count.metric_runs;
    }
  }
  return count;
}

Sigma50 SigmaOf(const Finished& done, std::optional<int> robots, const AxisMatch& axes) {
  std::vector<double> x;
  std::vector<std::int64_t> successes;
  std::vector<std::int64_t> trials;
  for (const std::string& level : done.job.noise) {
    const Count count = Query(done, std::stod(level), robots, axes, "");
    if (count.runs == 0) continue;
    x.push_back(std::stod(level));
    successes.push_back(count.successes);
    trials.push_back(count.runs);
  }
  return EstimateSigma50(x, successes, trials, 1000, 7);
}

std::string Num(double value, int digits = 3) {
  return std::isfinite(value) ? fmt::format("{:.{}g}", value, digits) : std::string("n/a");
}

std::string RateText(const Count& count) {
  const Interval ci = WilsonInterval(count.successes, count.runs);
  return fmt::format("{}/{} = {} [{}, {}]", count.successes, count.runs, Num(count.Rate(), 2), Num(ci.low, 2),
                     Num(ci.high, 2));
}

std::string SigmaText(const Sigma50& sigma, double top) {
  if (sigma.value) {
    return fmt::format("{} [{}, {}]", Num(*sigma.value), sigma.ci ? Num(sigma.ci->low) : "?", sigma.ci ? Num(sigma.ci->high) : "?");
  }
  if (sigma.note == "above range") return fmt::format("> {} (at least 50% everywhere tested)", Num(top));
  if (sigma.note == "below range") return "< 0 tested (below 50% everywhere)";
  return sigma.note;
}

// sigma50 as a number for comparisons: "above range" counts as the top of the grid, "below range" as 0.
double SigmaValue(const Sigma50& sigma, double top) {
  if (sigma.value) return *sigma.value;
  if (sigma.note == "above range") return top;
  return 0.0;
}

// Exact two-sided McNemar (sign) test on discordant pairs.
double McNemar(int b, int c) { return ExactSignTest(b, c); }

std::string PairedText(const Count& first, const Count& second) {
  int b = 0;
  int c = 0;
  for (std::size_t i = 0; i < first.by_seed.size() && i < second.by_seed.size(); ++i) {
    if (!first.by_seed[i] || !second.by_seed[i]) continue;
    if (*first.by_seed[i] && !*second.by_seed[i]) ++b;
    if (!*first.by_seed[i] && *second.by_seed[i]) ++c;
  }
  return fmt::format("{} / {} (p = {})", b, c, Num(McNemar(b, c), 2));
}

const char* Verdict(bool holds, bool partly = false) { return holds ? "**holds**" : partly ? "**partly holds**" : "**does not hold**"; }

// ---- C: neighbour determination against noise and robots per circle --------------------------------
// The paper (III.C Results): "if both noise and number of robots per size of circle became high, it became
// near impossible to determine the neighbors". Same circle (r = 3), n crossed with sigma.

Job CircleNeighbourJob(bool quick) {
  return {"C-n-noise",
          "fig3_circle",
          quick ? std::vector<std::string>{"0", "0.05"} : std::vector<std::string>{"0", "0.01", "0.03", "0.05"},
          quick ? std::vector<std::string>{"10", "30"} : std::vector<std::string>{"10", "15", "20", "30"},
          quick ? std::uint64_t{2} : std::uint64_t{20},
          {}};
}

struct CircleNeighbourCell {
  Count success;
  double redos = NAN;
  double gap_cv = NAN;
  double in_band = NAN;
};

CircleNeighbourCell CircleNeighbourOf(const Finished& done, double noise, int robots) {
  return {Query(done, noise, robots, {}, ""), Query(done, noise, robots, {}, "neighbour_redos").Metric(),
          Query(done, noise, robots, {}, "gap_cv").Metric(),
          Query(done, noise, robots, {}, "fraction_in_band").Metric()};
}

// The claim's measured text and verdict: it holds when success falls with n at the highest sigma and with
// sigma at the largest n, the largest-n, highest-sigma cell is the worst, and the most neighbour redos at the
// largest n exceed the most at the smallest (neighbour determination, part 2, is what gets harder with n).
std::pair<std::string, const char*> CircleNeighbourClaim(const Finished& done) {
  const std::vector<std::string>& ns = done.job.robots;
  const std::vector<std::string>& sigmas = done.job.noise;
  const double top = std::stod(sigmas.back());
  const int small = std::stoi(ns.front());
  const int large = std::stoi(ns.back());
  bool falls_with_n = true;
  bool falls_with_sigma = true;
  double worst = 1.0;
  double small_redos = 0.0;
  double large_redos = 0.0;
  for (const std::string& level : sigmas) {
    small_redos = std::max(small_redos, CircleNeighbourOf(done, std::stod(level), small).redos);
    large_redos = std::max(large_redos, CircleNeighbourOf(done, std::stod(level), large).redos);
  }
  for (std::size_t i = 0; i < ns.size(); ++i) {
    for (const std::string& level : sigmas)
      worst = std::min(worst, CircleNeighbourOf(done, std::stod(level), std::stoi(ns[i])).success.Rate());
    if (i > 0) {
      falls_with_n = falls_with_n && CircleNeighbourOf(done, top, std::stoi(ns[i])).success.Rate() <=
                                         CircleNeighbourOf(done, top, std::stoi(ns[i - 1])).success.Rate();
    }
  }
  for (std::size_t j = 1; j < sigmas.size(); ++j) {
    falls_with_sigma = falls_with_sigma && CircleNeighbourOf(done, std::stod(sigmas[j]), large).success.Rate() <=
                                               CircleNeighbourOf(done, std::stod(sigmas[j - 1]), large).success.Rate();
  }
  const CircleNeighbourCell easy = CircleNeighbourOf(done, std::stod(sigmas.front()), small);
  const CircleNeighbourCell hard = CircleNeighbourOf(done, top, large);
  const CircleNeighbourCell small_top = CircleNeighbourOf(done, top, small);
  const CircleNeighbourCell large_zero = CircleNeighbourOf(done, std::stod(sigmas.front()), large);
  const bool strictly = hard.success.Rate() < easy.success.Rate();
  const bool is_worst = hard.success.Rate() <= worst;
  const bool redos_grow = large_redos > small_redos;
  const std::string measured = fmt::format(
      "n = {}, sigma {}: {} (redos {}, gap CV {}); n = {}, sigma {}: {} (redos {}, gap CV {}); n = {}, sigma {}: {} "
      "(redos {}, gap CV {}); n = {}, sigma {}: {} (redos {}, gap CV {}, in band {}); most redos a run: n = {} {}, "
      "n = {} {} (table below)",
      small, sigmas.front(), RateText(easy.success), Num(easy.redos), Num(easy.gap_cv, 2), small, sigmas.back(),
      RateText(small_top.success), Num(small_top.redos), Num(small_top.gap_cv, 2), large, sigmas.front(),
      RateText(large_zero.success), Num(large_zero.redos), Num(large_zero.gap_cv, 2), large, sigmas.back(),
      RateText(hard.success), Num(hard.redos), Num(hard.gap_cv, 2), Num(hard.in_band, 2), small, Num(small_redos),
      large, Num(large_redos));
  return {measured,
          Verdict(falls_with_n && falls_with_sigma && strictly && is_worst && redos_grow, strictly && is_worst)};
}

std::string CircleNeighbourTable(const Finished& done) {
  std::string table =
      "\n## C: neighbour determination against n and sigma (same circle, r = 3)\n\n"
      "Each cell: success, then the means of neighbour redos, gap CV and in-band fraction at the end of "
      "the run.\n\n| n |";
  for (const std::string& level : done.job.noise) table += fmt::format(" sigma {} |", level);
  table += "\n|---|";
  for (std::size_t j = 0; j < done.job.noise.size(); ++j) table += "---|";
  table += "\n";
  for (const std::string& n : done.job.robots) {
    table += "| " + n + " |";
    for (const std::string& level : done.job.noise) {
      const CircleNeighbourCell cell = CircleNeighbourOf(done, std::stod(level), std::stoi(n));
      table += fmt::format(" {}; redos {}, gap CV {}, in band {} |", RateText(cell.success), Num(cell.redos),
                           Num(cell.gap_cv, 2), Num(cell.in_band, 2));
    }
    table += "\n";
  }
  return table;
}

}  // namespace

CLI::App* AddReproduceCommand(CLI::App& app, ReproduceArgs& args) {
  CLI::App* command = app.add_subcommand("reproduce", "run the sweeps that test each claim of the paper's Results and write "
                                                      "reproduction.md, plots and sigma50.csv");
  command->add_flag("--quick", args.quick, "fewer seeds and noise levels: under a minute (CI)");
  command->add_option("--out", args.out, "output folder (resumable)")->required();
  command->add_option("-j,--jobs", args.jobs, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));
  command->add_flag("--quiet", args.quiet, "no progress bars");
  return command;
}

int CommandReproduce(const ReproduceArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const std::filesystem::path out(args.out);
  PrepareOutputDir(out);
  const bool quick = args.quick;
  const std::uint64_t seeds = quick ? 4 : 20;
  const std::uint64_t ablation_seeds = quick ? 4 : 20;
  const std::vector<BehaviorSetup> setups = Setups(quick);

  std::vector<Job> jobs;
  for (const BehaviorSetup& setup : setups) {
    jobs.push_back({setup.letter, setup.scenario, setup.noise, {setup.robots}, seeds,
                    {"behavior.params.variant=robust,literal"}});
    for (const Ablation& ablation : setup.ablations) {
      if (!HasParam(setup.behavior, ablation.param)) continue;
      const bool own_n = !ablation.robots.empty();
      jobs.push_back({setup.letter + "-no-" + ablation.param, setup.scenario,
                      {ablation.noise.empty() ? setup.ablation_noise : ablation.noise},
                      {own_n ? ablation.robots : setup.robots}, ablation_seeds,
                      {"behavior.params." + ablation.param + "=" + (own_n ? ablation.on + "," : "") + ablation.off}});
    }
    // The paper's future work: distance filters, when the behavior offers them.
    if (const ParamSpec* filter = FindParam(setup.behavior, "filter"); filter != nullptr && filter->choices.size() > 1) {
      // A's filters push sigma50 past the main grid: two more levels let the fit find it rather than say "above".
      std::vector<std::string> filter_noise = setup.noise;
      if (setup.letter == "A" && !quick) filter_noise.insert(filter_noise.end(), {"0.4", "0.5"});
      jobs.push_back({setup.letter + "-filters", setup.scenario, filter_noise, {setup.robots}, seeds,
                      {"behavior.params.filter=" + JoinList(filter->choices)}});
    }
  }
  // D gets more resistant as n grows; follow the leader's crowding grows with n.
  jobs.push_back(
      {"D-n",
       "fig4_com_rendezvous",
       quick ? std::vector<std::string>{"0.2", "0.3"} : std::vector<std::string>{"0.1", "0.2", "0.3", "0.4", "0.5"},
       quick ? std::vector<std::string>{"10", "40"} : std::vector<std::string>{"10", "20", "40"},
       seeds,
       {}});
  jobs.push_back(CircleNeighbourJob(quick));
  jobs.push_back({"B-crowding",
                  "fig2_follow_leader",
                  {"0"},
                  quick ? std::vector<std::string>{"4", "12"} : std::vector<std::string>{"4", "8", "16", "24"},
                  quick ? std::uint64_t{2} : std::uint64_t{5},
                  {}});

  std::map<std::string, Finished> done;
  const int threads = args.jobs > 0 ? args.jobs : DefaultJobs();
  const bool bar = !args.quiet && StderrIsTerminal();
  for (const Job& job : jobs) {
    SweepSpec spec;
    const auto file = FindScenarioFile(job.scenario);
    if (!file) throw RunFailure("shipped scenario '" + job.scenario + "' is missing");
    spec.scenario_file = *file;
    spec.noise = job.noise;
    spec.robots = job.robots;
    spec.seed_first = 1;
    spec.seed_last = job.seeds;
    for (const std::string& set : job.sets) AddSetOption(spec, set);
    Finished finished{job, SweepPlan::Expand(spec), {}, 0.0, {}};
    SweepOptions options;
    options.jobs = threads;
    options.progress = RunsProgressBar(job.id, bar);
    options.stop = [] { return InterruptSignal() != 0; };
    const auto job_start = std::chrono::steady_clock::now();
    const std::filesystem::path dir = out / "sweeps" / job.id;
    finished.result = RunSweep(finished.plan, dir, options);
    EndRunsProgressBar(bar);
    // Ctrl-C: every finished run is in its sweep's runs.jsonl; no report over a partial set.
    ThrowIfInterrupted();
    finished.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - job_start).count();
    finished.plots = WriteSweepPlots(dir, job.id + " (" + job.scenario + ")");
    if (!args.quiet) {
      std::fputs(fmt::format("bristle: sweep {}: {} runs ({} reused) in {:.1f} s\n", job.id, finished.result.total,
                             finished.result.skipped, finished.seconds)
                     .c_str(),
                 stderr);
    }
    done.emplace(job.id, std::move(finished));
  }
  // The crowd claim (collisions against n, transitive against direct "close") runs and reports itself.
  const CrowdReport crowd_claim = RunCrowdClaim(out, quick, threads, bar);

  // ---- the report --------------------------------------------------------------------------------
  std::ostringstream md;
  const double total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  md << "# Reproduction of the paper's results\n\n"
     << "Generated by `bristle reproduce" << (quick ? " --quick" : "") << " --out " << out.string() << "` (bristle "
     << BRISTLE_VERSION << "). Do not edit by hand: rerun the command. Every number below comes from the runs in "
     << "`sweeps/<id>/runs.jsonl`; the command of each sweep is listed, so any cell can be rerun alone with `bristle run "
     << "SCENARIO --seed S --noise SIGMA --set ...`.\n\n"
     << "Rates are successes/runs with Wilson 95% intervals in brackets; sigma50 is the noise at 50% success from a "
     << "logistic fit, with a stratified bootstrap 95% interval (1000 replicates, clamped to the tested range). "
     << "Paired comparisons use the same seeds (same placement, same noise draws) and give the discordant pairs "
     << "\"first only / second only\" with an exact McNemar p-value. Success is each behavior's criterion "
     << "(docs/behaviors.md); the round limit is the scenario's (3000).\n\n";
  {
    // A resumed report reuses runs, so its wall time says little: the sum of the runs' own times is the
    // cost of the whole reproduction from scratch on one core.
    std::size_t runs = crowd_claim.runs;
    std::size_t reused = 0;
    double run_seconds = 0.0;
    for (const auto& [id, finished] : done) {
      runs += finished.result.total;
      reused += finished.result.skipped;
      for (const auto& record : finished.result.records) {
        if (record && record->contains("wall_seconds")) run_seconds += (*record)["wall_seconds"].get<double>();
      }
    }
    md << fmt::format("{} runs in {} sweeps{}, {:.0f} s wall on {} worker threads; the runs' own wall times add up to "
                      "{:.0f} s as they ran (a shared machine inflates them), so the whole reproduction takes at most about {:.0f} s "
                      "on {} cores{}.\n\n",
                      runs, done.size(), reused > 0 ? fmt::format(" ({} reused from an earlier invocation)", reused) : "",
                      total_seconds, threads, run_seconds, run_seconds / std::max(threads, 1), threads,
                      quick ? " (quick mode: 4 seeds a cell, coarse grids; read as a smoke test)" : "");
  }

  const AxisMatch robust{{"behavior.params.variant", "robust"}};
  const AxisMatch literal{{"behavior.params.variant", "literal"}};
  auto count_of = [&](const std::string& id, double noise, const AxisMatch& axes, const std::string& metric = "") {
    return Query(done.at(id), noise, std::nullopt, axes, metric);
  };
  auto top_noise = [&](const std::string& id) { return std::stod(done.at(id).job.noise.back()); };
  std::map<std::string, Sigma50> sigma_robust;
  std::map<std::string, Sigma50> sigma_literal;
  for (const BehaviorSetup& setup : setups) {
    sigma_robust[setup.letter] = SigmaOf(done.at(setup.letter), std::nullopt, robust);
    sigma_literal[setup.letter] = SigmaOf(done.at(setup.letter), std::nullopt, literal);
  }

  md << "## Claims\n\n| # | claim (paper, Results) | measured | verdict |\n|---|---|---|---|\n";
  std::ostringstream details;
  int claim_number = 0;
  auto claim = [&](const std::string& text, const std::string& measured, const char* verdict) {
    ++claim_number;
    md << fmt::format("| {} | {} | {} | {} |\n", claim_number, text, measured, verdict);
  };
  // A: rendezvous with a leader.
  {
    const Count a0 = count_of("A", 0.0, robust);
    const Count a0l = count_of("A", 0.0, literal);
    claim("A, n = 15: \"With no noise, this algorithm executes smoothly every time.\"",
          fmt::format("robust {}; literal {}", RateText(a0), RateText(a0l)), Verdict(a0.successes == a0.runs, a0.Rate() >= 0.9));
    const Sigma50& s = sigma_robust["A"];
    const double top = top_noise("A");
    const Count low = count_of("A", std::stod(done.at("A").job.noise[1]), robust);
    const Count high = count_of("A", top, robust);
    const double value = SigmaValue(s, top);
    const bool holds = low.Rate() >= 0.8 && value >= 0.08 && value <= 0.3 && high.Rate() < 0.5;
    claim("A: problems begin at sigma about half a robot length (0.1-0.125); past that, coordinated behavior fades.",
          fmt::format("robust sigma50 = {}; rate at sigma {} {}, at {} {}; literal sigma50 = {}", SigmaText(s, top),
                      done.at("A").job.noise[1], RateText(low), Num(top), RateText(high), SigmaText(sigma_literal["A"], top)),
          Verdict(holds, value > 0.0 && high.Rate() < low.Rate()));
  }
  // B: follow the leader.
  {
    const Count b0 = count_of("B", 0.0, robust);
    claim("B, n = 8: \"With no noise this algorithm will consistently produce a group of robots following the leader.\"",
          fmt::format("robust {}; literal {}", RateText(b0), RateText(count_of("B", 0.0, literal))),
          Verdict(b0.Rate() >= 0.9, b0.Rate() >= 0.5));
    const double b = SigmaValue(sigma_robust["B"], top_noise("B"));
    bool least = true;
    std::string others;
    for (const std::string letter : {"A", "C", "D"}) {
      const double other = SigmaValue(sigma_robust[letter], top_noise(letter));
      least = least && b < other;
      others += fmt::format("; {} {}", letter, SigmaText(sigma_robust[letter], top_noise(letter)));
    }
    claim("B is \"the least resistant to noise\" (robots look disorganized with any reasonable noise).",
          fmt::format("robust sigma50: B {}{}", SigmaText(sigma_robust["B"], top_noise("B")), others), Verdict(least));
    claim(crowd_claim.claim, crowd_claim.measured, crowd_claim.verdict.c_str());
  }
  // C: circular travel.
  {
    const Count c0 = count_of("C", 0.0, robust, "fraction_in_band");
    claim("C, n = 15: \"works exactly as planned without noise\".",
          fmt::format("robust {}, in band {}; literal {}", RateText(c0), Num(c0.Metric()), RateText(count_of("C", 0.0, literal))),
          Verdict(c0.Rate() >= 0.9, c0.Rate() >= 0.5));
    const Count c005 = count_of("C", 0.05, robust, "fraction_in_band");
    const Count c01 = count_of("C", quick ? 0.05 : 0.01, robust, "fraction_in_band");
    const double top = top_noise("C");
    const Count chigh = count_of("C", top, robust, "fraction_in_band");
    const bool holds = c01.Rate() >= 0.8 * c0.Rate() && c005.Rate() >= 0.8 * c0.Rate() && chigh.Metric() < c005.Metric();
    claim("C operates well for sigma about 0.01-0.05; with higher noise the circle becomes loose and misshapen.",
          fmt::format("robust at 0.01 {} (in band {}), at 0.05 {} (in band {}), at {} {} (in band {})", RateText(c01),
                      Num(c01.Metric()), RateText(c005), Num(c005.Metric()), Num(top), RateText(chigh), Num(chigh.Metric())),
          Verdict(holds, chigh.Metric() < c0.Metric()));
    const auto [measured, verdict] = CircleNeighbourClaim(done.at("C-n-noise"));
    claim(
        "C: \"if both noise and number of robots per size of circle became high, it became near impossible to "
        "determine "
        "the neighbors\" (same circle, n crossed with sigma).",
        measured, verdict);
  }
  // D: center-of-mass rendezvous.
  {
    const Count d0 = count_of("D", 0.0, robust);
    claim("D, n = 20: \"will always succeed under ideal conditions\".",
          fmt::format("robust {}; literal {}", RateText(d0), RateText(count_of("D", 0.0, literal))),
          Verdict(d0.successes == d0.runs, d0.Rate() >= 0.9));
    const double d = SigmaValue(sigma_robust["D"], top_noise("D"));
    bool most = true;
    std::string others;
    for (const std::string letter : {"A", "B", "C"}) {
      most = most && d > SigmaValue(sigma_robust[letter], top_noise(letter));
      others += fmt::format("; {} {}", letter, SigmaText(sigma_robust[letter], top_noise(letter)));
    }
    claim("D is \"the most noise resistant algorithm studied\".",
          fmt::format("robust sigma50: D {}{}", SigmaText(sigma_robust["D"], top_noise("D")), others), Verdict(most));
    const Finished& dn = done.at("D-n");
    std::string by_n;
    std::vector<double> values;
    for (const std::string& n : dn.job.robots) {
      const Sigma50 s = SigmaOf(dn, std::stoi(n), {});
      values.push_back(SigmaValue(s, std::stod(dn.job.noise.back())));
      by_n += fmt::format("{}n = {}: {}", by_n.empty() ? "" : "; ", n, SigmaText(s, std::stod(dn.job.noise.back())));
    }
    // sigma50 is often above the tested range for every n, so the pooled success over the noisy grid
    // (same seeds and noise levels for every n) carries the comparison as well.
    std::vector<double> pooled;
    std::string pooled_text;
    for (const std::string& n : dn.job.robots) {
      Count all;
      for (const std::string& level : dn.job.noise) {
        const Count c = Query(dn, std::stod(level), std::stoi(n), {}, "");
        all.successes += c.successes;
        all.runs += c.runs;
      }
      pooled.push_back(all.Rate());
      pooled_text += fmt::format("{}n = {}: {}", pooled_text.empty() ? "" : "; ", n, RateText(all));
    }
    bool rising = true;
    bool pooled_rising = true;
    for (std::size_t i = 1; i < values.size(); ++i) rising = rising && values[i] >= values[i - 1];
    for (std::size_t i = 1; i < pooled.size(); ++i) pooled_rising = pooled_rising && pooled[i] >= pooled[i - 1];
    const bool sigma_grows = values.back() > values.front();
    const bool pooled_grows = pooled.back() > pooled.front();
    claim("D: \"the higher n is, the more resistant the algorithm becomes to noise\".",
          fmt::format("sigma50 by n: {}; success pooled over sigma {}..{}: {}", by_n, dn.job.noise.front(), dn.job.noise.back(),
                      pooled_text),
          Verdict(rising && pooled_rising && (sigma_grows || pooled_grows), sigma_grows || pooled_grows));
    // Stopping near sigma = one robot size: a rendezvous that keeps moving.
    const double near = quick ? 0.2 : 0.25;
    const Count dn0 = count_of("D", 0.0, robust, "movement_after_stop_mean");
    const Count dnear = count_of("D", near, robust, "movement_after_stop_mean");
    const Count g0 = count_of("D", 0.0, robust, "largest_cluster_fraction");
    const Count gnear = count_of("D", near, robust, "largest_cluster_fraction");
    const bool holds = dnear.Rate() < dn0.Rate() && gnear.Metric() >= 0.5 && dnear.Metric() > dn0.Metric();
    claim(fmt::format("D: as sigma nears one robot size ({}), the stopping conditions fail: robots still rendezvous but move "
                      "after it.",
                      Num(near)),
          fmt::format("sigma 0: {}, largest cluster {}, moved after stop {}; sigma {}: {}, largest cluster {}, moved after stop {}",
                      RateText(dn0), Num(g0.Metric()), Num(dn0.Metric()), Num(near), RateText(dnear), Num(gnear.Metric()),
                      Num(dnear.Metric())),
          Verdict(holds, dnear.Rate() < dn0.Rate()));
  }

  // ---- literal against robust, per noise level, paired -------------------------------------------
  md << "\n## Literal against robust (paired seeds)\n\n"
     << "Both variants run the same seeds at each noise level. \"robust only / literal only\" counts the seeds that "
        "only one variant solved.\n\n| behavior | sigma | robust | literal | robust only / literal only |\n|---|---|---|---|---|\n";
  for (const BehaviorSetup& setup : setups) {
    for (const std::string& level : done.at(setup.letter).job.noise) {
      const Count r = count_of(setup.letter, std::stod(level), robust);
      const Count l = count_of(setup.letter, std::stod(level), literal);
      md << fmt::format("| {} {} | {} | {} | {} | {} |\n", setup.letter, setup.behavior, level, RateText(r), RateText(l),
                        PairedText(r, l));
    }
  }

  // ---- ablation ------------------------------------------------------------------------------------
  md << "\n## Ablation: each robust change switched off alone\n\n"
     << "The robust variant with one parameter set to the value that undoes its change, the others kept; same seeds as the "
        "robust and literal rows. \"robust only / ablated only\" counts seeds solved by one of the two only.\n\n"
     << "| behavior | sigma | change switched off | success | robust only / ablated only |\n|---|---|---|---|---|\n";
  for (const BehaviorSetup& setup : setups) {
    const double level = std::stod(setup.ablation_noise);
    const Count r = count_of(setup.letter, level, robust);
    md << fmt::format("| {} | {} | none (robust) | {} | |\n", setup.letter, setup.ablation_noise, RateText(r));
    md << fmt::format("| {} | {} | all (literal) | {} | {} |\n", setup.letter, setup.ablation_noise,
                      RateText(count_of(setup.letter, level, literal)), PairedText(r, count_of(setup.letter, level, literal)));
    for (const Ablation& ablation : setup.ablations) {
      const std::string id = setup.letter + "-no-" + ablation.param;
      if (!done.contains(id)) {
        md << fmt::format("| {} | {} | `{}` | parameter not registered | |\n", setup.letter, setup.ablation_noise, ablation.param);
        continue;
      }
      const std::string& sigma = ablation.noise.empty() ? setup.ablation_noise : ablation.noise;
      const bool own_n = !ablation.robots.empty();
      const std::string key = "behavior.params." + ablation.param;
      const Count a = own_n ? Query(done.at(id), std::stod(sigma), std::nullopt, {{key, ablation.off}}, "")
                            : Query(done.at(id), std::stod(sigma), std::nullopt, {}, "");
      const Count base = own_n ? Query(done.at(id), std::stod(sigma), std::nullopt, {{key, ablation.on}}, "")
                         : ablation.noise.empty() ? r
                                                  : count_of(setup.letter, std::stod(sigma), robust);
      const std::string where = own_n ? fmt::format("; n = {}, robust there: {}", ablation.robots, RateText(base))
                                : ablation.noise.empty() ? ""
                                                         : fmt::format("; robust here: {}", RateText(base));
      md << fmt::format("| {} | {} | `{} = {}` ({}){} | {} | {} |\n", setup.letter, sigma, ablation.param, ablation.off,
                        ablation.what, where, RateText(a), PairedText(base, a));
    }
  }

  // ---- filters (the paper's future work) -----------------------------------------------------------
  md << "\n## Distance filters (the paper's future work)\n\n";
  bool any_filter = false;
  for (const BehaviorSetup& setup : setups) {
    const std::string id = setup.letter + "-filters";
    if (!done.contains(id)) continue;
    if (!any_filter) md << "| behavior | filter | success at sigma 0 | sigma50 |\n|---|---|---|---|\n";
    any_filter = true;
    const Finished& f = done.at(id);
    for (const std::string& choice : FindParam(setup.behavior, "filter")->choices) {
      const AxisMatch match{{"behavior.params.filter", choice}};
      md << fmt::format("| {} | {} | {} | {} |\n", setup.letter, choice, RateText(Query(f, 0.0, std::nullopt, match, "")),
                        SigmaText(SigmaOf(f, std::nullopt, match), std::stod(f.job.noise.back())));
    }
  }
  if (!any_filter) {
    md << "No behavior registered a `filter` parameter when this report was generated, so no filter was measured.\n";
  }
  // The target for the future work: the best filter at least doubles A's sigma50 and keeps its sigma-0 success.
  if (done.contains("A-filters")) {
    const Finished& f = done.at("A-filters");
    const double top = std::stod(f.job.noise.back());
    const AxisMatch none{{"behavior.params.filter", "none"}};
    const double base = SigmaValue(SigmaOf(f, std::nullopt, none), top);
    const Count base0 = Query(f, 0.0, std::nullopt, none, "");
    std::string best = "none";
    double best_value = base;
    for (const std::string& choice : FindParam("rendezvous_leader", "filter")->choices) {
      const double value = SigmaValue(SigmaOf(f, std::nullopt, {{"behavior.params.filter", choice}}), top);
      if (value > best_value) {
        best_value = value;
        best = choice;
      }
    }
    const Count best0 = Query(f, 0.0, std::nullopt, {{"behavior.params.filter", best}}, "");
    const bool doubles = base > 0.0 && best_value >= 2.0 * base;
    const bool kept = best0.successes >= base0.successes;
    md << fmt::format("\nTarget (A): the best filter at least doubles sigma50 and keeps success at sigma 0. Best: `{}`, "
                      "sigma50 {} against {} without a filter ({}x{}); at sigma 0 {} against {} (paired: {}). Verdict: {}.\n",
                      best, Num(best_value), Num(base), Num(base > 0.0 ? best_value / base : NAN, 2),
                      best_value >= top ? ", a lower bound: above the tested range" : "", RateText(best0),
                      RateText(base0), PairedText(best0, base0), Verdict(doubles && kept, doubles || kept));
  }

  // ---- crowding ------------------------------------------------------------------------------------
  {
    const Finished& crowd = done.at("B-crowding");
    md << "\n## Crowding: follow the leader against n (sigma 0)\n\n"
       << "| n | success | robot-robot contacts per robot-round |\n|---|---|---|\n";
    for (const std::string& n : crowd.job.robots) {
      double rr = 0.0;
      int runs = 0;
      for (std::size_t i = 0; i < crowd.plan.Runs().size(); ++i) {
        const auto& record = crowd.result.records[i];
        if (!record || (*record)["robots"].get<int>() != std::stoi(n)) continue;
        const double robot_rounds = (*record)["robots"].get<double>() * (*record)["rounds"].get<double>();
        rr += robot_rounds > 0.0 ? (*record)["contacts"]["robot_robot"].get<double>() / robot_rounds : 0.0;
        ++runs;
      }
      md << fmt::format("| {} | {} | {} |\n", n, RateText(Query(crowd, 0.0, std::stoi(n), {}, "")),
                        Num(runs > 0 ? rr / runs : NAN));
    }
  }

  md << CircleNeighbourTable(done.at("C-n-noise"));
  md << crowd_claim.section;

  // ---- hardware budgets ----------------------------------------------------------------------------
  // One probed run per algorithm at the paper's n, sigma 0, seed 1 (bristle budget); the constrained-hardware
  // sweeps and the instruction counts are in docs/budgets.md (scripts/budget/study.sh: they need callgrind).
  md << "\n## Hardware budgets (one probed run each: the paper's n, sigma 0, seed 1)\n\n"
     << "What each algorithm used, per robot per round (`bristle budget SCENARIO`). The smallest sensor, radio and "
     << "memory that keep each algorithm's success, and instructions per decide call, are in "
     << "[budgets.md](budgets.md).\n\n"
     << "| algorithm | success | readings mean (max) | targets | radio bytes mean (peak) | messages per round | "
        "state bytes per robot |\n|---|---|---|---|---|---|---|\n";
  for (const BehaviorSetup& setup : setups) {
    const auto file = FindScenarioFile(setup.scenario);
    if (!file) continue;
    const std::vector<Override> paper{{"seed", "1", "bristle reproduce"}, {"sensing.sigma", "0", "bristle reproduce"}};
    const Scenario scenario = LoadScenarioFile(*file, paper);
    const BudgetReport report = MeasureBudget(scenario);
    ThrowIfInterrupted();
    const ProbeStats& probe = report.probe;
    md << fmt::format("| {} `{}`, n = {} | {} | {:.2f} ({}) | {} | {:.2f} ({}) | {:.2f} | {} |\n", setup.letter,
                      report.behavior, report.robots,
                      report.success ? fmt::format("round {}", report.success_round.value_or(-1)) : std::string("no"),
                      report.readings_mean, report.readings_max, report.targets, report.bytes_mean, report.bytes_peak,
                      report.messages_per_round,
                      probe.state_reported && probe.state_bytes_max
                          ? fmt::format("{}..{}", *probe.state_bytes_min, *probe.state_bytes_max)
                          : std::string("not reported"));
  }

  // ---- sweeps, plots, parameters ------------------------------------------------------------------
  md << "\n## Sweeps\n\n| id | runs | seconds | command |\n|---|---|---|---|\n";
  std::string sigma_csv = "sweep,behavior,robots,axes,noise_levels,runs,sigma50,ci_low,ci_high,note\n";
  for (const Job& job : jobs) {
    const Finished& f = done.at(job.id);
    md << fmt::format("| {} | {} | {:.0f} | `{}` |\n", job.id, f.result.total, f.seconds,
                      CommandLine(job, std::filesystem::path("sweeps") / job.id));
    // The per-sweep sigma50.csv rows, with the sweep id in front and the axes folded into one field.
    std::istringstream rows(Sigma50Csv(f.plan, f.result.records));
    std::string row;
    std::getline(rows, row);
    while (std::getline(rows, row)) {
      std::vector<std::string> fields;
      std::string field;
      std::istringstream split(row);
      while (std::getline(split, field, ',')) fields.push_back(field);
      const std::size_t axes = f.plan.Axes().size();
      if (fields.size() < 2 + axes + 5) fields.resize(2 + axes + 6);
      std::string axis_text;
      for (std::size_t a = 0; a < axes; ++a) axis_text += (a > 0 ? ";" : "") + f.plan.Axes()[a] + "=" + fields[2 + a];
      sigma_csv += job.id + "," + fields[0] + "," + fields[1] + "," + axis_text;
      for (std::size_t k = 2 + axes; k < fields.size(); ++k) sigma_csv += "," + fields[k];
      sigma_csv += "\n";
    }
  }
  md << fmt::format("| B-crowd | {} | {:.0f} | `{}` |\n", crowd_claim.runs, crowd_claim.seconds, crowd_claim.command);
  WriteFileAtomic(out / "sigma50.csv", sigma_csv);

  md << "\n## Plots\n\n";
  const std::filesystem::path plots = out / "plots";
  std::filesystem::create_directories(plots);
  for (const Job& job : jobs) {
    const Finished& f = done.at(job.id);
    for (const auto& image : f.plots.images) {
      const std::string name = job.id + "-" + image.filename().string();
      std::filesystem::copy_file(image, plots / name, std::filesystem::copy_options::overwrite_existing);
      if (job.id.find("-no-") == std::string::npos) md << fmt::format("![{} {}](plots/{})\n\n", job.id, image.stem().string(), name);
    }
    if (!f.plots.note.empty() && job.id.find("-no-") == std::string::npos) md << fmt::format("({}: {})\n\n", job.id, f.plots.note);
  }

  md << "## Behavior parameters when this report was generated\n\n";
  for (const BehaviorSetup& setup : setups) {
    const BehaviorInfo* info = FindBehavior(setup.behavior);
    if (info == nullptr) continue;
    md << "- `" << setup.behavior << "`:";
    for (const ParamSpec& spec : info->params) {
      if (spec.type == ParamType::Table) continue;
      md << " " << spec.name;
    }
    md << "\n";
  }
  md << details.str();
  WriteFileAtomic(out / "reproduction.md", md.str());
  std::cout << fmt::format("reproduce: {} sweeps in {:.0f} s; wrote {}, {} and {}\n", done.size(),
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                           (out / "reproduction.md").string(), (out / "sigma50.csv").string(), plots.string());
  return 0;
}

}  // namespace bristle::app
