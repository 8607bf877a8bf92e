// SPDX-License-Identifier: MIT
#include "reproduce_stats.h"

#include <fmt/format.h>
#include <cmath>

namespace bristle::reproduce {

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
  count.by_seed.resize(static_cast<std::size_t>(done.job.seeds.Count()));
  for (std::size_t i = 0; i < plan.Runs().size(); ++i) {
    const SweepRun& run = plan.Runs()[i];
    if (!done.result.records[i] || !CellMatches(plan, plan.Cells()[run.cell], noise, robots, axes)) continue;
    const nlohmann::json& record = *done.result.records[i];
    const bool success = record.value("success", false);
    ++count.runs;
    count.successes += success ? 1 : 0;
    if (run.seed >= done.job.seeds.first) {
      const std::size_t offset = static_cast<std::size_t>(run.seed - done.job.seeds.first);
      if (offset < count.by_seed.size()) count.by_seed[offset] = success;
    }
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

std::string Num(double value, int digits) {
  return std::isfinite(value) ? fmt::format("{:.{}g}", value, digits) : std::string("n/a");
}

std::string RateText(const Count& count) {
  const Interval ci = WilsonInterval(count.successes, count.runs);
  return fmt::format("{}/{} = {} [{}, {}]", count.successes, count.runs, Num(count.Rate(), 2), Num(ci.low, 2),
                     Num(ci.high, 2));
}

std::string SigmaText(const Sigma50& sigma, double top) {
  if (sigma.value) {
    return fmt::format("{} [{}, {}]", Num(*sigma.value), sigma.ci ? Num(sigma.ci->low) : "?",
                       sigma.ci ? Num(sigma.ci->high) : "?");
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

std::string PairedText(const Count& first, const Count& second) {
  int b = 0;
  int c = 0;
  for (std::size_t i = 0; i < first.by_seed.size() && i < second.by_seed.size(); ++i) {
    if (!first.by_seed[i] || !second.by_seed[i]) continue;
    if (*first.by_seed[i] && !*second.by_seed[i]) ++b;
    if (!*first.by_seed[i] && *second.by_seed[i]) ++c;
  }
  return fmt::format("{} / {} (p = {})", b, c, Num(ExactSignTest(b, c), 2));
}

const char* Verdict(bool holds, bool partly) {
  return holds ? "**holds**" : partly ? "**partly holds**" : "**does not hold**";
}

}  // namespace bristle::reproduce
