// SPDX-License-Identifier: MIT
#include "reproduce_plan.h"

#include <fmt/format.h>
#include <algorithm>

#include "bristle/behaviors/registry.h"

namespace bristle::reproduce {

std::string Seeds::Text() const { return fmt::format("{}..{}", first, last); }

Seeds SweepSeeds(const ReproduceOptions& options, std::uint64_t quick_count) {
  Seeds seeds{options.seed_first, options.seed_last};
  if (options.quick && seeds.Count() > quick_count) seeds.last = seeds.first + quick_count - 1;
  return seeds;
}

std::string TunedSeedsNote(const Seeds& seeds) {
  if (seeds.first > kTunedSeedLast || seeds.last < kTunedSeedFirst) return {};
  const Seeds tuned{kTunedSeedFirst, kTunedSeedLast};
  if (seeds.first >= kTunedSeedFirst && seeds.last <= kTunedSeedLast) {
    const ReproduceOptions defaults;
    return fmt::format(
        "These are tuned seeds: all of {} lie inside {}, the seeds the parameters were tuned on, so the rates below "
        "measure the tuning, not how the behaviors do on seeds they were not tuned on (the default range, {}, is "
        "fresh).",
        seeds.Text(), tuned.Text(), Seeds{defaults.seed_first, defaults.seed_last}.Text());
  }
  const Seeds overlap{std::max(seeds.first, kTunedSeedFirst), std::min(seeds.last, kTunedSeedLast)};
  return fmt::format(
      "Seeds {} of {} are tuned seeds (the parameters were tuned on {}), so the rates below mix tuned and fresh "
      "seeds.",
      overlap.Text(), seeds.Text(), tuned.Text());
}

std::vector<BehaviorSetup> Setups(bool quick) {
  // Grids centre on each claim's noise range; the ablation sigma is where robust and literal differ most
  // in the behaviors' own measurements (docs/behaviors.md).
  const std::vector<std::string> a_noise = quick ? std::vector<std::string>{"0", "0.1", "0.3"}
                                                 : std::vector<std::string>{"0", "0.05", "0.1", "0.125", "0.2", "0.3"};
  const std::vector<std::string> b_noise =
      quick ? std::vector<std::string>{"0", "0.05"}
            : std::vector<std::string>{"0", "0.01", "0.02", "0.05", "0.1", "0.15", "0.2", "0.25", "0.3"};
  const std::vector<std::string> c_noise = quick ? std::vector<std::string>{"0", "0.05"}
                                                 : std::vector<std::string>{"0", "0.01", "0.03", "0.05", "0.1", "0.2"};
  const std::vector<std::string> d_noise =
      quick ? std::vector<std::string>{"0", "0.2"} : std::vector<std::string>{"0", "0.1", "0.2", "0.25", "0.3"};
  return {
      {"A",
       "rendezvous_leader",
       "fig1_rendezvous_leader",
       "15",
       a_noise,
       "0.1",
       {{"min_depth", "0", "deep-minimum test off (accept any minimum)"},
        {"restart_on_no_progress", "false", "restart only on a rising derivative"},
        {"touch_stop", "false", "no stop on touching a stopped robot"},
        {"confirm_rounds", "1", "stop on one reading"},
        {"touch_goal_factor", "100", "touches count at any distance from the leader"},
        // The blocked stop only acts at sigma 0, where nothing breaks a robot's loop at the crowd's edge.
        {"blocked_touch_factor", "0", "no stop after two blocked runs at the crowd's edge", "0"}},
       "the farthest robot ended {final_max_distance} from the leader, against the rendezvous radius "
       "{rendezvous_radius}; the most restarts of one robot: {restarts_max}"},
      {"B",
       "follow_leader",
       "fig2_follow_leader",
       "8",
       b_noise,
       "0.02",
       {{"min_depth", "0", "deep-minimum test off"},
        {"restart_on_no_progress", "false", "restart only on a rising derivative"},
        // The join test acts in a crowd (docs/behaviors.md, "B in a crowd"): at n = 8 few robots join through a chain.
        {"join_angle_deg", "0", "chain joins at any heading (the paper's rule)", "0", "24", "60"},
        {"join_min_closing", "0", "chain joins from blocked or sideways straight runs", "0", "24", "0.03"},
        // The tracker acts where the paper's copy-and-search fails: in noise and in a crowd.
        {"track", "false", "no leader tracker: copy the leader's motion, search by the derivative", "0.1"},
        {"track_memory_rounds", "1", "tracker hypotheses judged on this round's reading alone", "0.1"},
        {"track", "false", "no leader tracker, in a crowd", "0", "48", "true"},
        {"chain_spacing", "0", "every close robot keeps hold_distance, however long its chain", "0", "48", "0.35"}},
       "mean follower distance over the second half {mean_distance_second_half} (bound 1.2), close fraction "
       "{close_fraction_second_half} (bound 0.5)"},
      // C at 0.01: at 0.05 robust C already fails (docs/behaviors.md), which would hide every change's effect.
      {"C",
       "circle",
       "fig3_circle",
       "15",
       c_noise,
       quick ? "0" : "0.01",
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
        {"graze_rounds", "0", "the hard entry turn after a noisy graze of a band edge too", "0.05"}},
       "{fraction_in_band*n} of {n} robots in the band at the end, gap CV {gap_cv}, {neighbour_redos} neighbour "
       "redos"},
      {"D",
       "com_rendezvous",
       "fig4_com_rendezvous",
       "20",
       d_noise,
       "0.1",
       {{"stop_scale", "0", "constant stop threshold"},
        {"min_depth_per_robot", "0", "deep-minimum test off"},
        {"restart_on_no_progress", "false", "restart only on a rising derivative"},
        {"touch_goal_factor", "0", "touches count at any distance"},
        {"single_nucleus", "false", "several stopped nuclei allowed"},
        {"restart_factor", "1", "restart at the threshold itself"},
        {"touch_window", "1", "'directly next to' judged on one reading"}},
       "every robot had stopped by round {all_stopped_round}, but the largest cluster held "
       "{largest_cluster_fraction*n} of {n} robots"},
  };
}

std::string AblationId(const std::string& letter, const Ablation& ablation) {
  return letter + "-no-" + ablation.param + (ablation.robots.empty() ? "" : "-n" + ablation.robots);
}

const ParamSpec* FindParam(const std::string& behavior, const std::string& param) {
  const BehaviorInfo* info = FindBehavior(behavior);
  if (info == nullptr) return nullptr;
  for (const ParamSpec& spec : info->params) {
    if (spec.name == param) return &spec;
  }
  return nullptr;
}

// The paper (III.C Results): "if both noise and number of robots per size of circle became high, it became
// near impossible to determine the neighbors". Same circle (r = 3), n crossed with sigma.
Job CircleNeighbourJob(bool quick, const Seeds& seeds) {
  return {"C-n-noise",
          "fig3_circle",
          quick ? std::vector<std::string>{"0", "0.05"} : std::vector<std::string>{"0", "0.01", "0.03", "0.05"},
          quick ? std::vector<std::string>{"10", "30"} : std::vector<std::string>{"10", "15", "20", "30"},
          seeds,
          {}};
}

std::vector<Job> PlanJobs(const std::vector<BehaviorSetup>& setups, bool quick, const Seeds& seeds) {
  std::vector<Job> jobs;
  for (const BehaviorSetup& setup : setups) {
    jobs.push_back(
        {setup.letter, setup.scenario, setup.noise, {setup.robots}, seeds, {"behavior.params.variant=robust,literal"}});
    for (const Ablation& ablation : setup.ablations) {
      if (FindParam(setup.behavior, ablation.param) == nullptr) continue;
      const bool own_n = !ablation.robots.empty();
      jobs.push_back({AblationId(setup.letter, ablation),
                      setup.scenario,
                      {ablation.noise.empty() ? setup.ablation_noise : ablation.noise},
                      {own_n ? ablation.robots : setup.robots},
                      seeds,
                      {"behavior.params." + ablation.param + "=" + (own_n ? ablation.on + "," : "") + ablation.off}});
    }
    // The paper's future work: distance filters, when the behavior offers them.
    if (const ParamSpec* filter = FindParam(setup.behavior, "filter");
        filter != nullptr && filter->choices.size() > 1) {
      // A's filters push sigma50 past the main grid: two more levels let the fit find it rather than say "above".
      std::vector<std::string> filter_noise = setup.noise;
      if (setup.letter == "A" && !quick) filter_noise.insert(filter_noise.end(), {"0.4", "0.5"});
      jobs.push_back({setup.letter + "-filters",
                      setup.scenario,
                      filter_noise,
                      {setup.robots},
                      seeds,
                      {fmt::format("behavior.params.filter={}", fmt::join(filter->choices, ","))}});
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
  jobs.push_back(CircleNeighbourJob(quick, seeds));
  jobs.push_back({"B-crowding",
                  "fig2_follow_leader",
                  {"0"},
                  quick ? std::vector<std::string>{"4", "12"} : std::vector<std::string>{"4", "8", "16", "24"},
                  seeds,
                  {}});
  return jobs;
}

std::string CommandLine(const Job& job, const std::filesystem::path& dir) {
  std::string line = fmt::format("bristle sweep {} --noise {}", job.scenario, fmt::join(job.noise, ","));
  if (!job.robots.empty()) line += fmt::format(" --robots {}", fmt::join(job.robots, ","));
  line += " --seeds " + job.seeds.Text();
  for (const std::string& set : job.sets) line += " --set " + set;
  return line + " --out " + dir.string();
}

SweepSpec ShippedSpec(const std::string& scenario, const Seeds& seeds) {
  const auto file = FindScenarioFile(scenario);
  if (!file) throw SweepError("shipped scenario '" + scenario + "' is missing");
  SweepSpec spec;
  spec.scenario_file = *file;
  spec.seed_first = seeds.first;
  spec.seed_last = seeds.last;
  return spec;
}

SweepResult RunJobSweep(const SweepPlan& plan, const std::filesystem::path& dir, const std::string& label,
                        const ReproduceOptions& options) {
  SweepOptions sweep;
  sweep.jobs = options.threads;
  if (options.progress) sweep.progress = options.progress(label);
  sweep.stop = options.stop;
  SweepResult result = RunSweep(plan, dir, sweep);
  if (options.progress_done) options.progress_done();
  // A stop: every finished run is in the sweep's runs.jsonl; no report over a partial set.
  if (result.stopped || (options.stop && options.stop())) throw SweepStopped("stopped during sweep " + label);
  return result;
}

}  // namespace bristle::reproduce
