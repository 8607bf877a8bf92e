// SPDX-License-Identifier: MIT
// Statistics of a sweep: Wilson intervals, censored medians, the logistic fit and sigma50 with a bootstrap.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "bristle/registry/registry.h"
#include "bristle/studies/sweep.h"

namespace bristle {
namespace {

// SplitMix64: the bootstrap's own counter-based stream, so its intervals never depend on threads or order.
class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : m_state(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (m_state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t m_state;
};

// log(1 + exp(t)) without overflow.
double Softplus(double t) { return t > 0.0 ? t + std::log1p(std::exp(-t)) : std::log1p(std::exp(t)); }

double Sigmoid(double t) { return t >= 0.0 ? 1.0 / (1.0 + std::exp(-t)) : std::exp(t) / (1.0 + std::exp(t)); }

// The ridge on the standardised coefficients: small enough to leave any fit with overlap unchanged in
// practice, large enough that separated data stop at a finite slope.
constexpr double kRidge = 1e-3;

double PenalisedLogLikelihood(std::span<const double> z, std::span<const std::int64_t> s,
                              std::span<const std::int64_t> n, double a, double b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double eta = a + b * z[i];
    sum += static_cast<double>(s[i]) * eta - static_cast<double>(n[i]) * Softplus(eta);
  }
  return sum - 0.5 * kRidge * (a * a + b * b);
}

double Percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double at = q * static_cast<double>(values.size() - 1);
  const std::size_t low = static_cast<std::size_t>(std::floor(at));
  const std::size_t high = std::min(low + 1, values.size() - 1);
  return values[low] + (at - static_cast<double>(low)) * (values[high] - values[low]);
}

}  // namespace

double ExactSignTest(std::int64_t b, std::int64_t c) {
  const std::int64_t n = b + c;
  if (n == 0) return 1.0;
  const std::int64_t k = std::min(b, c);
  const double total = static_cast<double>(n);
  double tail = 0.0;
  for (std::int64_t i = 0; i <= k; ++i) {
    const double x = static_cast<double>(i);
    tail += std::exp(std::lgamma(total + 1) - std::lgamma(x + 1) - std::lgamma(total - x + 1) - total * std::log(2.0));
  }
  return std::min(1.0, 2.0 * tail);
}

Interval WilsonInterval(std::int64_t successes, std::int64_t trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = z / (1.0 + z2 / n) * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::optional<double> CensoredMedian(std::span<const std::optional<std::int64_t>> success_rounds, std::int64_t limit) {
  std::vector<double> values;
  std::size_t successes = 0;
  for (const auto& round : success_rounds) {
    values.push_back(static_cast<double>(round ? *round : limit));
    if (round) ++successes;
  }
  if (values.empty() || 2 * successes < values.size()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const std::size_t mid = values.size() / 2;
  return values.size() % 2 == 1 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

LogisticFit FitLogistic(std::span<const double> x, std::span<const std::int64_t> successes,
                        std::span<const std::int64_t> trials) {
  LogisticFit fit;
  if (x.empty()) return fit;
  // Newton's method on standardised x (better conditioned), with step halving so every step raises
  // the penalised likelihood.
  double total = 0.0;
  double mean = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    total += static_cast<double>(trials[i]);
    mean += static_cast<double>(trials[i]) * x[i];
  }
  if (total <= 0.0) return fit;
  mean /= total;
  double variance = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) variance += static_cast<double>(trials[i]) * (x[i] - mean) * (x[i] - mean);
  const double scale = variance > 0.0 ? std::sqrt(variance / total) : 1.0;
  std::vector<double> z(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) z[i] = (x[i] - mean) / scale;

  double a = 0.0;
  double b = 0.0;
  double value = PenalisedLogLikelihood(z, successes, trials, a, b);
  for (int iteration = 0; iteration < 200; ++iteration) {
    double ga = -kRidge * a;
    double gb = -kRidge * b;
    double haa = kRidge;
    double hab = 0.0;
    double hbb = kRidge;
    for (std::size_t i = 0; i < z.size(); ++i) {
      const double p = Sigmoid(a + b * z[i]);
      const double n = static_cast<double>(trials[i]);
      const double residual = static_cast<double>(successes[i]) - n * p;
      const double w = n * p * (1.0 - p);
      ga += residual;
      gb += residual * z[i];
      haa += w;
      hab += w * z[i];
      hbb += w * z[i] * z[i];
    }
    const double det = haa * hbb - hab * hab;
    if (det <= 0.0) break;
    double da = (hbb * ga - hab * gb) / det;
    double db = (haa * gb - hab * ga) / det;
    double step = 1.0;
    double next = PenalisedLogLikelihood(z, successes, trials, a + da, b + db);
    while (next < value && step > 1e-8) {
      step *= 0.5;
      next = PenalisedLogLikelihood(z, successes, trials, a + step * da, b + step * db);
    }
    if (next < value) break;
    a += step * da;
    b += step * db;
    const bool small = std::abs(step * da) < 1e-10 && std::abs(step * db) < 1e-10;
    value = next;
    if (small) {
      fit.converged = true;
      break;
    }
  }
  // Back to x: a + b (x - mean) / scale.
  fit.b = b / scale;
  fit.a = a - b * mean / scale;
  return fit;
}

Sigma50 EstimateSigma50(std::span<const double> x, std::span<const std::int64_t> successes,
                        std::span<const std::int64_t> trials, int replicates, std::uint64_t seed) {
  Sigma50 result;
  bool all_above = true;
  bool all_below = true;
  double low = 0.0;
  double high = 0.0;
  bool any = false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (trials[i] <= 0) continue;
    const bool above = 2 * successes[i] >= trials[i];
    all_above = all_above && above;
    all_below = all_below && !above;
    low = any ? std::min(low, x[i]) : x[i];
    high = any ? std::max(high, x[i]) : x[i];
    any = true;
  }
  if (!any) {
    result.note = "no runs";
    return result;
  }
  if (all_above) {
    result.note = "above range";
    return result;
  }
  if (all_below) {
    result.note = "below range";
    return result;
  }
  const LogisticFit fit = FitLogistic(x, successes, trials);
  if (!(fit.b < 0.0)) {
    result.note = "no fall";
    return result;
  }
  result.value = std::clamp(fit.X50(), low, high);
  result.note = "fit";

  // Stratified bootstrap: each noise level's runs resampled with replacement (a binomial draw at the observed
  // rate). A replicate without a falling fit, or with X50 outside the tested noise, is clamped to the range:
  // the interval then says "up to the edge of what was tested", never more.
  SplitMix random(seed);
  std::vector<double> estimates;
  std::vector<std::int64_t> drawn(x.size());
  for (int r = 0; r < replicates; ++r) {
    std::int64_t drawn_total = 0;
    std::int64_t trials_total = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double p = trials[i] > 0 ? static_cast<double>(successes[i]) / static_cast<double>(trials[i]) : 0.0;
      drawn[i] = 0;
      for (std::int64_t k = 0; k < trials[i]; ++k) drawn[i] += random.Uniform() < p ? 1 : 0;
      drawn_total += drawn[i];
      trials_total += trials[i];
    }
    const LogisticFit replicate = FitLogistic(x, drawn, trials);
    double estimate = 0.0;
    if (replicate.b < 0.0) {
      estimate = std::clamp(replicate.X50(), low, high);
    } else {
      estimate = 2 * drawn_total >= trials_total ? high : low;
    }
    estimates.push_back(estimate);
  }
  if (!estimates.empty()) result.ci = Interval{Percentile(estimates, 0.025), Percentile(estimates, 0.975)};
  return result;
}

std::string MainMetric(std::string_view behavior) {
  const BehaviorEntry* entry = FindRegistered(behavior);
  return entry != nullptr ? entry->main_metric : std::string();
}

}  // namespace bristle
