// SPDX-License-Identifier: MIT
#include "reproduce_crowd.h"

#include <fmt/format.h>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <vector>

#include "bristle/studies/files.h"
#include "bristle/studies/sweep.h"
#include "reproduce_plan.h"
#include "reproduce_stats.h"

namespace bristle::reproduce {
namespace {

constexpr const char* kId = "B-crowd";
constexpr const char* kScenario = "fig2_follow_leader";
constexpr const char* kRuleKey = "behavior.params.max_hops";

// The two rules of "close": transitive (max_hops 0: any chain of close robots) and direct only (1 hop).
struct Rule {
  const char* value;
  const char* name;
};
constexpr Rule kRules[] = {{"0", "transitive"}, {"1", "direct"}};

// One run's numbers.
struct RunNumbers {
  double rr_rate = 0.0;    // robot-robot contacts begun per robot-round
  double rr_rounds = 0.0;  // robot-robot contact rounds
  double rr_count = 0.0;   // robot-robot contacts
  double jam_rate = 0.0;   // jammed robot-rounds per robot-round
  double lag = NAN;        // mean follower distance to the leader over the second half (room units)
  bool success = false;
};

RunNumbers NumbersOf(const nlohmann::json& record) {
  RunNumbers numbers;
  const double robot_rounds = record.value("robots", 0.0) * record.value("rounds", 0.0);
  const nlohmann::json& contacts = record["contacts"];
  numbers.rr_count = contacts.value("robot_robot", 0.0);
  numbers.rr_rounds = contacts.value("robot_robot_rounds", 0.0);
  if (robot_rounds > 0.0) {
    numbers.rr_rate = numbers.rr_count / robot_rounds;
    numbers.jam_rate = contacts.value("jam_rounds", 0.0) / robot_rounds;
  }
  const nlohmann::json& lag = record["metrics"].value("mean_distance_second_half", nlohmann::json());
  if (lag.is_number()) numbers.lag = lag.get<double>();
  numbers.success = record.value("success", false);
  return numbers;
}

// Means over the runs of one (n, rule, sigma) cell, or over both sigmas.
struct Summary {
  int runs = 0;
  int successes = 0;
  double rr_rate = 0.0;
  double rr_rounds = 0.0;
  double rr_count = 0.0;
  double jam_rate = 0.0;
  double lag = 0.0;
  int lag_runs = 0;
  void Add(const RunNumbers& run) {
    ++runs;
    successes += run.success ? 1 : 0;
    rr_rate += run.rr_rate;
    rr_rounds += run.rr_rounds;
    rr_count += run.rr_count;
    jam_rate += run.jam_rate;
    if (std::isfinite(run.lag)) {
      lag += run.lag;
      ++lag_runs;
    }
  }
  double RrRate() const { return runs > 0 ? rr_rate / runs : NAN; }
  double Duration() const { return rr_count > 0.0 ? rr_rounds / rr_count : NAN; }
  double JamRate() const { return runs > 0 ? jam_rate / runs : NAN; }
  double Lag() const { return lag_runs > 0 ? lag / lag_runs : NAN; }
};

bool HaveGnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

// OUT/plots/B-crowd-contacts.png: a panel per sigma, one line per rule; "" when it could not be drawn.
std::string DrawPlot(const std::filesystem::path& out, const std::vector<std::string>& robots,
                     const std::vector<std::string>& noise, const std::map<std::string, Summary>& cells) {
  if (!HaveGnuplot()) return {};
  const std::filesystem::path dir = out / "sweeps" / kId / "plots";
  std::filesystem::create_directories(dir);
  std::filesystem::create_directories(out / "plots");
  std::string script =
      "# Written by bristle reproduce; run `gnuplot crowd.gp` in this folder to redraw.\n"
      "set terminal pngcairo noenhanced size 960,480 font 'DejaVu Sans,11'\n"
      "set output 'crowd-contacts.png'\nset datafile missing 'NaN'\nset grid\n"
      "set multiplot layout 1," +
      std::to_string(noise.size()) +
      " title 'follow the leader, paper room 10 x 10: robot-robot contacts per robot-round (mean over "
      "seeds)'\nset key top left\nset xlabel 'robots n'\nset ylabel 'contacts per robot-round'\n"
      "set yrange [0:*]\nset offsets graph 0.03, graph 0.03, 0, 0\n";
  for (const std::string& sigma : noise) {
    std::vector<std::string> lines;
    for (const Rule& rule : kRules) {
      const std::string data = fmt::format("crowd-{}-{}.dat", rule.name, sigma);
      std::ofstream file(dir / data);
      file << "# robots rr_contacts_per_robot_round jam_rounds_per_robot_round\n";
      for (const std::string& n : robots) {
        const auto it = cells.find(n + "|" + rule.value + "|" + sigma);
        if (it == cells.end()) continue;
        file << n << ' ' << (std::isfinite(it->second.RrRate()) ? fmt::format("{:.6g}", it->second.RrRate()) : "NaN")
             << ' ' << fmt::format("{:.6g}", it->second.JamRate()) << '\n';
      }
      lines.push_back(fmt::format("'{}' using 1:2 with linespoints lw 2 pt 7 title '{} (max_hops {})'", data, rule.name,
                                  rule.value));
    }
    script += "set title 'sigma = " + sigma + "'\nplot " + lines[0] + ", \\\n     " + lines[1] + "\n";
  }
  script += "unset multiplot\n";
  WriteFileAtomic(dir / "crowd.gp", script);
  const std::string command = "cd '" + dir.string() + "' && gnuplot crowd.gp 2>gnuplot.log";
  if (std::system(command.c_str()) != 0) return {};
  std::filesystem::copy_file(dir / "crowd-contacts.png", out / "plots" / "B-crowd-contacts.png",
                             std::filesystem::copy_options::overwrite_existing);
  return "plots/B-crowd-contacts.png";
}

// The crowd sweep's runs: cells by "n|rule|sigma" and "n|rule|all"; runs by "n|sigma|seed" and rule
// for the paired test.
struct CrowdRuns {
  std::map<std::string, Summary> cells;
  std::map<std::string, std::map<std::string, RunNumbers>> pairs;
};

CrowdRuns GatherRuns(const SweepPlan& plan, const SweepResult& result) {
  CrowdRuns runs;
  for (std::size_t i = 0; i < plan.Runs().size(); ++i) {
    if (!result.records[i]) continue;
    const SweepRun& run = plan.Runs()[i];
    const SweepCell& cell = plan.Cells()[run.cell];
    const std::string n = std::to_string(cell.robots);
    const std::string& rule = cell.axis_values.at(0);
    const RunNumbers numbers = NumbersOf(*result.records[i]);
    runs.cells[n + "|" + rule + "|" + cell.noise_text].Add(numbers);
    runs.cells[n + "|" + rule + "|all"].Add(numbers);
    runs.pairs[n + "|" + cell.noise_text + "|" + std::to_string(run.seed)][rule] = numbers;
  }
  return runs;
}

// The section's heading, its setup and the table of cells.
std::string CellSection(const CrowdRuns& runs, const std::vector<std::string>& robots,
                        const std::vector<std::string>& noise, const Seeds& seeds) {
  const auto& cells = runs.cells;
  std::string md;
  md = "\n## Crowd: collisions in follow the leader, transitive against direct \"close\"\n\n";
  md += fmt::format(
      "`{}` in the paper's 10 x 10 room, n robots, the paper's transitive rule (`max_hops = 0`: a "
      "robot is close when a chain of close robots links it to the leader) against the direct-only "
      "rule (`max_hops = 1`: only robots within range of the leader itself), the same seeds {} for "
      "both (paired). Contacts are robot-robot contacts begun per robot-round; duration is the mean "
      "robot-robot contact length in rounds; jammed is the fraction of robot-rounds in which a robot "
      "drove forward, touched something and moved under a tenth of its step; lag is the mean follower "
      "distance to the leader over the run's second half (room units).\n\n",
      kScenario, seeds.Text());
  md +=
      "| n | sigma | rule | success | contacts per robot-round | contact duration (rounds) | jammed robot-rounds | lag "
      "|\n|---|---|---|---|---|---|---|---|\n";
  for (const std::string& n : robots) {
    for (const std::string& sigma : noise) {
      for (const Rule& rule : kRules) {
        const auto it = cells.find(n + "|" + rule.value + "|" + sigma);
        if (it == cells.end()) continue;
        const Summary& s = it->second;
        const Interval ci = WilsonInterval(s.successes, s.runs);
        md += fmt::format("| {} | {} | {} | {}/{} [{}, {}] | {} | {} | {} | {} |\n", n, sigma, rule.name, s.successes,
                          s.runs, Num(ci.low, 2), Num(ci.high, 2), Num(s.RrRate()), Num(s.Duration()), Num(s.JamRate()),
                          Num(s.Lag()));
      }
    }
  }

  return md;
}

// Per n (both sigmas): the transitive rule against the direct one on the same seeds.
struct PairedResult {
  std::vector<double> ratios;
  std::vector<double> p_values;
  std::vector<std::int64_t> pair_counts;
};

PairedResult PairedSection(const CrowdRuns& runs, const std::vector<std::string>& robots, std::string& md) {
  const auto& cells = runs.cells;
  const auto& pairs = runs.pairs;
  PairedResult paired;
  std::vector<double>& ratios = paired.ratios;
  std::vector<double>& p_values = paired.p_values;
  std::vector<std::int64_t>& pair_counts = paired.pair_counts;
  // Paired per n (both sigmas): does the transitive rule have fewer contacts on the same seed?
  md +=
      "\nPaired per n over both sigmas: \"fewer / more\" counts the (seed, sigma) pairs in which the transitive "
      "rule had fewer / more contacts per robot-round than the direct rule, with an exact two-sided sign test; "
      "\"ratio\" is transitive over direct, mean contacts.\n\n"
      "| n | pairs | transitive fewer / more | p | ratio |\n|---|---|---|---|---|\n";
  for (const std::string& n : robots) {
    std::int64_t fewer = 0;
    std::int64_t more = 0;
    std::int64_t count = 0;
    for (const auto& [key, by_rule] : pairs) {
      if (key.rfind(n + "|", 0) != 0 || by_rule.size() != 2) continue;
      const double t = by_rule.at(kRules[0].value).rr_rate;
      const double d = by_rule.at(kRules[1].value).rr_rate;
      ++count;
      fewer += t < d ? 1 : 0;
      more += t > d ? 1 : 0;
    }
    const double p = ExactSignTest(fewer, more);
    const auto t = cells.find(n + "|" + kRules[0].value + "|all");
    const auto d = cells.find(n + "|" + kRules[1].value + "|all");
    const double ratio = t != cells.end() && d != cells.end() && d->second.RrRate() > 0.0
                             ? t->second.RrRate() / d->second.RrRate()
                             : NAN;
    ratios.push_back(ratio);
    p_values.push_back(p);
    pair_counts.push_back(count);
    md += fmt::format("| {} | {} | {} / {} | {} | {} |\n", n, count, fewer, more, Num(p, 2), Num(ratio, 2));
  }

  return paired;
}

// The claim, the measured text and the verdict into `report`, the verdict's sentence onto `md`.
void Verdict(CrowdRuns& runs, const std::vector<std::string>& robots, const PairedResult& paired, CrowdReport& report,
             std::string& md) {
  auto& cells = runs.cells;
  const std::vector<double>& ratios = paired.ratios;
  const std::vector<double>& p_values = paired.p_values;
  const std::vector<std::int64_t>& pair_counts = paired.pair_counts;
  // The verdict. "Collisions become a large problem": with the direct rule, contacts per robot-round at the
  // largest n are at least twice those at the smallest. "Very effectively solves": the transitive rule has
  // fewer contacts at every n above the smallest, significantly (p < 0.05) where the seeds allow it, and at
  // most half the direct rule's at the largest n.
  const Summary& direct_small = cells[robots.front() + "|" + kRules[1].value + "|all"];
  const Summary& direct_large = cells[robots.back() + "|" + kRules[1].value + "|all"];
  const Summary& transitive_large = cells[robots.back() + "|" + kRules[0].value + "|all"];
  const double growth = direct_small.RrRate() > 0.0 ? direct_large.RrRate() / direct_small.RrRate() : NAN;
  bool fewer_everywhere = true;
  bool significant_everywhere = true;
  for (std::size_t i = 1; i < robots.size(); ++i) {
    fewer_everywhere = fewer_everywhere && ratios[i] < 1.0;
    // Under 6 pairs even a clean sweep cannot reach p < 0.05 (quick mode): there the direction alone counts.
    significant_everywhere = significant_everywhere && (pair_counts[i] < 6 || p_values[i] < 0.05);
  }
  const bool problem = growth >= 2.0;
  const bool halves = ratios.back() <= 0.5;
  const bool holds = problem && fewer_everywhere && significant_everywhere && halves;
  const bool partly = fewer_everywhere || problem;
  report.claim =
      "B, crowding: \"when a large number of robots all try to rendezvous with and follow the leader, "
      "collisions become a large problem\", and the transitive \"close\" \"very effectively solves the "
      "collision problems\".";
  std::string by_n;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    by_n += fmt::format("{}n = {}: {} (p = {})", i > 0 ? "; " : "", robots[i], Num(ratios[i], 2), Num(p_values[i], 2));
  }
  report.measured = fmt::format(
      "direct-only contacts per robot-round {} at n = {} against {} at n = {} ({}x); transitive / direct "
      "contacts, paired per n: {}; transitive at n = {}: {} contacts per robot-round, jammed {}, success "
      "{}/{} (direct {}/{})",
      Num(direct_large.RrRate()), robots.back(), Num(direct_small.RrRate()), robots.front(), Num(growth, 2), by_n,
      robots.back(), Num(transitive_large.RrRate()), Num(transitive_large.JamRate()), transitive_large.successes,
      transitive_large.runs, direct_large.successes, direct_large.runs);
  report.verdict = holds ? "**holds**" : partly ? "**partly holds**" : "**does not hold**";
  md += fmt::format(
      "\nVerdict on the collision claim: {} (the growth with n: {}x from n = {} to {} under the "
      "direct rule, wanted at least 2x; transitive fewer at every n above {}: {}; significant (p < 0.05) at "
      "each n with 6 pairs or more: {}; transitive at most half the direct rule's at n = {}: {}).\n",
      report.verdict, Num(growth, 2), robots.front(), robots.back(), robots.front(), fewer_everywhere ? "yes" : "no",
      pair_counts.back() < 6   ? "not testable (under 6 pairs: a smoke test)"
      : significant_everywhere ? "yes"
                               : "no",
      robots.back(), halves ? "yes" : "no");
}

}  // namespace

CrowdReport RunCrowdClaim(const ReproduceOptions& options) {
  const std::filesystem::path& out = options.out;
  const bool quick = options.quick;
  const std::vector<std::string> robots =
      quick ? std::vector<std::string>{"8", "24", "48"} : std::vector<std::string>{"8", "16", "24", "32", "48"};
  const std::vector<std::string> noise{"0", "0.02"};
  const Seeds seeds = SweepSeeds(options, kQuickCrowdSeeds);
  SweepSpec spec = ShippedSpec(kScenario, seeds);
  spec.noise = noise;
  spec.robots = robots;
  AddSetOption(spec, std::string(kRuleKey) + "=" + kRules[0].value + "," + kRules[1].value);
  std::string extra;
  for (const std::string& set : options.sets) {
    AddSetOption(spec, set);
    extra += " --set " + set;
  }
  const SweepPlan plan = SweepPlan::Expand(spec);
  const auto start = std::chrono::steady_clock::now();
  const SweepResult result = RunJobSweep(plan, out / "sweeps" / kId, kId, options);

  CrowdReport report;
  report.runs = result.total;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.seeds = seeds;
  report.command = fmt::format("bristle sweep {} --noise {} --robots {} --seeds {} --set {}={},{}{} --out sweeps/{}",
                               kScenario, fmt::join(noise, ","), fmt::join(robots, ","), seeds.Text(), kRuleKey,
                               kRules[0].value, kRules[1].value, extra, kId);

  CrowdRuns runs = GatherRuns(plan, result);
  std::string& md = report.section;
  md = CellSection(runs, robots, noise, seeds);
  const PairedResult paired = PairedSection(runs, robots, md);
  Verdict(runs, robots, paired, report, md);
  const std::string plot = DrawPlot(out, robots, noise, runs.cells);
  md += plot.empty() ? "\n(no crowd plot: gnuplot is missing or failed)\n"
                     : fmt::format("\n![contacts per robot-round against n, one line per rule]({})\n", plot);
  return report;
}

}  // namespace bristle::reproduce
