// SPDX-License-Identifier: MIT
// The "Claims" section of reproduction.md: each claim of the paper's Results paragraphs, what the sweeps
// measured for it, and whether it holds.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "reproduce_report.h"

namespace bristle::reproduce {
namespace {

const AxisMatch kRobust{{"behavior.params.variant", "robust"}};
const AxisMatch kLiteral{{"behavior.params.variant", "literal"}};

// The claims' rows, numbered in the order they are added.
class ClaimTable {
 public:
  void Add(const std::string& text, const std::string& measured, const char* verdict) {
    ++m_number;
    m_rows += fmt::format("| {} | {} | {} | {} |\n", m_number, text, measured, verdict);
  }
  const std::string& Rows() const { return m_rows; }

 private:
  std::string m_rows;
  int m_number = 0;
};

// sigma50 of each algorithm's robust and literal variants, by letter.
struct Sigmas {
  std::map<std::string, Sigma50> robust;
  std::map<std::string, Sigma50> literal;
};

Count CountOf(const Study& study, const std::string& id, double noise, const AxisMatch& axes,
              const std::string& metric = "") {
  return Query(study.done.at(id), noise, std::nullopt, axes, metric);
}

double TopNoise(const Study& study, const std::string& id) { return std::stod(study.done.at(id).job.noise.back()); }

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

// A: rendezvous with a leader.
void ClaimsA(const Study& study, const Sigmas& sigmas, ClaimTable& table) {
  const Count a0 = CountOf(study, "A", 0.0, kRobust);
  const Count a0l = CountOf(study, "A", 0.0, kLiteral);
  table.Add("A, n = 15: \"With no noise, this algorithm executes smoothly every time.\"",
            fmt::format("robust {}; literal {}", RateText(a0), RateText(a0l)),
            Verdict(a0.successes == a0.runs, a0.Rate() >= 0.9));
  const Sigma50& s = sigmas.robust.at("A");
  const double top = TopNoise(study, "A");
  const Count low = CountOf(study, "A", std::stod(study.done.at("A").job.noise[1]), kRobust);
  const Count high = CountOf(study, "A", top, kRobust);
  const double value = SigmaValue(s, top);
  const bool holds = low.Rate() >= 0.8 && value >= 0.08 && value <= 0.3 && high.Rate() < 0.5;
  table.Add("A: problems begin at sigma about half a robot length (0.1-0.125); past that, coordinated behavior fades.",
            fmt::format("robust sigma50 = {}; rate at sigma {} {}, at {} {}; literal sigma50 = {}", SigmaText(s, top),
                        study.done.at("A").job.noise[1], RateText(low), Num(top), RateText(high),
                        SigmaText(sigmas.literal.at("A"), top)),
            Verdict(holds, value > 0.0 && high.Rate() < low.Rate()));
}

// B: follow the leader.
void ClaimsB(const Study& study, const Sigmas& sigmas, ClaimTable& table) {
  const Count b0 = CountOf(study, "B", 0.0, kRobust);
  table.Add(
      "B, n = 8: \"With no noise this algorithm will consistently produce a group of robots following the leader.\"",
      fmt::format("robust {}; literal {}", RateText(b0), RateText(CountOf(study, "B", 0.0, kLiteral))),
      Verdict(b0.Rate() >= 0.9, b0.Rate() >= 0.5));
  // The claim is about the paper's rules, so the literal variants decide it; the robust ones are reported beside
  // them, and the claim only partly holds when robust B is no longer the least resistant.
  const auto leastOf = [&](const std::map<std::string, Sigma50>& variant, std::string& text) {
    const double b = SigmaValue(variant.at("B"), TopNoise(study, "B"));
    text = fmt::format("B {}", SigmaText(variant.at("B"), TopNoise(study, "B")));
    bool least = true;
    for (const std::string letter : {"A", "C", "D"}) {
      least = least && b < SigmaValue(variant.at(letter), TopNoise(study, letter));
      text += fmt::format("; {} {}", letter, SigmaText(variant.at(letter), TopNoise(study, letter)));
    }
    return least;
  };
  std::string literalText;
  std::string robustText;
  const bool literalLeast = leastOf(sigmas.literal, literalText);
  const bool robustLeast = leastOf(sigmas.robust, robustText);
  table.Add("B is \"the least resistant to noise\" (robots look disorganized with any reasonable noise).",
            fmt::format("literal sigma50: {}; robust sigma50: {}", literalText, robustText),
            Verdict(literalLeast && robustLeast, literalLeast));
  table.Add(study.crowd.claim, study.crowd.measured, study.crowd.verdict.c_str());
}

// C: circular travel.
void ClaimsC(const Study& study, ClaimTable& table) {
  const Count c0 = CountOf(study, "C", 0.0, kRobust, "fraction_in_band");
  table.Add("C, n = 15: \"works exactly as planned without noise\".",
            fmt::format("robust {}, in band {}; literal {}", RateText(c0), Num(c0.Metric()),
                        RateText(CountOf(study, "C", 0.0, kLiteral))),
            Verdict(c0.Rate() >= 0.9, c0.Rate() >= 0.5));
  const Count c005 = CountOf(study, "C", 0.05, kRobust, "fraction_in_band");
  const Count c01 = CountOf(study, "C", study.quick ? 0.05 : 0.01, kRobust, "fraction_in_band");
  const double top = TopNoise(study, "C");
  const Count chigh = CountOf(study, "C", top, kRobust, "fraction_in_band");
  const bool holds = c01.Rate() >= 0.8 * c0.Rate() && c005.Rate() >= 0.8 * c0.Rate() && chigh.Metric() < c005.Metric();
  table.Add("C operates well for sigma about 0.01-0.05; with higher noise the circle becomes loose and misshapen.",
            fmt::format("robust at 0.01 {} (in band {}), at 0.05 {} (in band {}), at {} {} (in band {})", RateText(c01),
                        Num(c01.Metric()), RateText(c005), Num(c005.Metric()), Num(top), RateText(chigh),
                        Num(chigh.Metric())),
            Verdict(holds, chigh.Metric() < c0.Metric()));
  const auto [measured, verdict] = CircleNeighbourClaim(study.done.at("C-n-noise"));
  table.Add(
      "C: \"if both noise and number of robots per size of circle became high, it became near impossible to "
      "determine "
      "the neighbors\" (same circle, n crossed with sigma).",
      measured, verdict);
}

// D: center-of-mass rendezvous, at the paper's n.
void ClaimsD(const Study& study, const Sigmas& sigmas, ClaimTable& table) {
  const Count d0 = CountOf(study, "D", 0.0, kRobust);
  table.Add("D, n = 20: \"will always succeed under ideal conditions\".",
            fmt::format("robust {}; literal {}", RateText(d0), RateText(CountOf(study, "D", 0.0, kLiteral))),
            Verdict(d0.successes == d0.runs, d0.Rate() >= 0.9));
  const double d = SigmaValue(sigmas.robust.at("D"), TopNoise(study, "D"));
  bool most = true;
  std::string others;
  for (const std::string letter : {"A", "B", "C"}) {
    most = most && d > SigmaValue(sigmas.robust.at(letter), TopNoise(study, letter));
    others += fmt::format("; {} {}", letter, SigmaText(sigmas.robust.at(letter), TopNoise(study, letter)));
  }
  table.Add("D is \"the most noise resistant algorithm studied\".",
            fmt::format("robust sigma50: D {}{}", SigmaText(sigmas.robust.at("D"), TopNoise(study, "D")), others),
            Verdict(most));
}

// D against n.
void ClaimsDn(const Study& study, ClaimTable& table) {
  const Finished& dn = study.done.at("D-n");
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
  table.Add("D: \"the higher n is, the more resistant the algorithm becomes to noise\".",
            fmt::format("sigma50 by n: {}; success pooled over sigma {}..{}: {}", by_n, dn.job.noise.front(),
                        dn.job.noise.back(), pooled_text),
            Verdict(rising && pooled_rising && (sigma_grows || pooled_grows), sigma_grows || pooled_grows));
}

// D as sigma nears one robot size.
void ClaimsDStop(const Study& study, ClaimTable& table) {
  // Stopping near sigma = one robot size: a rendezvous that keeps moving.
  const double near = study.quick ? 0.2 : 0.25;
  const Count dn0 = CountOf(study, "D", 0.0, kRobust, "movement_after_stop_mean");
  const Count dnear = CountOf(study, "D", near, kRobust, "movement_after_stop_mean");
  const Count g0 = CountOf(study, "D", 0.0, kRobust, "largest_cluster_fraction");
  const Count gnear = CountOf(study, "D", near, kRobust, "largest_cluster_fraction");
  const bool holds = dnear.Rate() < dn0.Rate() && gnear.Metric() >= 0.5 && dnear.Metric() > dn0.Metric();
  table.Add(
      fmt::format(
          "D: as sigma nears one robot size ({}), the stopping conditions fail: robots still rendezvous but move "
          "after it.",
          Num(near)),
      fmt::format(
          "sigma 0: {}, largest cluster {}, moved after stop {}; sigma {}: {}, largest cluster {}, moved after stop {}",
          RateText(dn0), Num(g0.Metric()), Num(dn0.Metric()), Num(near), RateText(dnear), Num(gnear.Metric()),
          Num(dnear.Metric())),
      Verdict(holds, dnear.Rate() < dn0.Rate()));
}

}  // namespace

std::string CircleNeighbourSection(const Finished& done) {
  std::string table =
      "\n## C: neighbour determination against n and sigma (same circle, r = 3)\n\n"
      "Each cell: success over seeds " +
      done.job.seeds.Text() +
      ", then the means of neighbour redos, gap CV and in-band fraction at the end of the run.\n\n| n |";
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

namespace {

double MetricOf(const nlohmann::json& record, const char* name) {
  const nlohmann::json& metrics = record["metrics"];
  return metrics.contains(name) && metrics[name].is_number() ? metrics[name].get<double>() : NAN;
}

// `text` with each {metric} replaced by the run's value and {metric*n} by the value times n, rounded; {n} is n.
std::string FailureReason(const std::string& text, const nlohmann::json& record, int robots) {
  std::string out;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t open = text.find('{', at);
    const std::size_t close = open == std::string::npos ? std::string::npos : text.find('}', open);
    if (close == std::string::npos) {
      out += text.substr(at);
      break;
    }
    out += text.substr(at, open - at);
    std::string name = text.substr(open + 1, close - open - 1);
    const bool count = name.ends_with("*n");
    if (count) name.resize(name.size() - 2);
    out += name == "n" ? std::to_string(robots)
           : count     ? Num(std::round(MetricOf(record, name.c_str()) * robots))
                       : Num(MetricOf(record, name.c_str()));
    at = close + 1;
  }
  return out;
}

}  // namespace

std::string FailuresSection(const Study& study) {
  std::string rows;
  for (const BehaviorSetup& setup : study.setups) {
    const Finished& done = study.done.at(setup.letter);
    const int robots = std::stoi(setup.robots);
    for (std::size_t i = 0; i < done.plan.Runs().size(); ++i) {
      const SweepRun& run = done.plan.Runs()[i];
      if (!done.result.records[i] || !CellMatches(done.plan, done.plan.Cells()[run.cell], 0.0, robots, kRobust)) {
        continue;
      }
      const nlohmann::json& record = *done.result.records[i];
      if (record.value("success", false)) continue;
      rows += fmt::format("| {} {} | {} | {} |\n", setup.letter, setup.behavior, run.seed,
                          FailureReason(setup.failure_text, record, robots));
    }
  }
  if (rows.empty()) return {};
  return fmt::format(
      "\n## Robust runs that failed without noise\n\nClaims 1, 3, 6 and 9 say the algorithm works every time "
      "without noise. These robust runs at sigma 0 (seeds {}) did not meet their criterion; each row says what the "
      "run's own metrics show. They are reported, not tuned away: a change made by looking at these seeds would be "
      "tuned on them, and its rates would have to come from another fresh range.\n\n| behavior | seed | what went "
      "wrong |\n|---|---|---|\n{}",
      study.seeds.Text(), rows);
}

std::string ClaimsSection(const Study& study) {
  Sigmas sigmas;
  for (const BehaviorSetup& setup : study.setups) {
    sigmas.robust[setup.letter] = SigmaOf(study.done.at(setup.letter), std::nullopt, kRobust);
    sigmas.literal[setup.letter] = SigmaOf(study.done.at(setup.letter), std::nullopt, kLiteral);
  }
  ClaimTable table;
  ClaimsA(study, sigmas, table);
  ClaimsB(study, sigmas, table);
  ClaimsC(study, table);
  ClaimsD(study, sigmas, table);
  ClaimsDn(study, table);
  ClaimsDStop(study, table);
  const bool same = study.crowd.seeds.first == study.seeds.first && study.crowd.seeds.last == study.seeds.last;
  const std::string seeds =
      same ? fmt::format("Every claim is measured on seeds {}, the crowd claim's sweep included.", study.seeds.Text())
           : fmt::format("Every claim but the crowd claim is measured on seeds {}; the crowd claim on seeds {}.",
                         study.seeds.Text(), study.crowd.seeds.Text());
  return "## Claims\n\n" + seeds + "\n\n| # | claim (paper, Results) | measured | verdict |\n|---|---|---|---|\n" +
         table.Rows();
}

}  // namespace bristle::reproduce
