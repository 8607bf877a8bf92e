// SPDX-License-Identifier: MIT
#include "bristle/api/filters.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace bristle {
namespace {

struct KindName {
  FilterKind kind;
  std::string_view name;
};

constexpr std::array<KindName, 4> kKindNames{{{FilterKind::None, "none"},
                                              {FilterKind::Median, "median"},
                                              {FilterKind::Hampel, "hampel"},
                                              {FilterKind::AlphaBeta, "alphabeta"}}};

// 1.4826 * MAD is a consistent estimate of sigma for Gaussian noise.
constexpr double kMadToSigma = 1.4826;

}  // namespace

std::string_view FilterKindName(FilterKind kind) {
  for (const auto& entry : kKindNames) {
    if (entry.kind == kind) return entry.name;
  }
  return "none";
}

std::optional<FilterKind> FilterKindFromName(std::string_view name) {
  for (const auto& entry : kKindNames) {
    if (entry.name == name) return entry.kind;
  }
  return std::nullopt;
}

std::vector<std::string> FilterKindNames() {
  std::vector<std::string> names;
  for (const auto& entry : kKindNames) names.emplace_back(entry.name);
  return names;
}

double FilterLagRounds(const FilterConfig& config) {
  switch (config.kind) {
    case FilterKind::Median: return 0.5 * static_cast<double>(std::max(1, config.window) - 1);
    case FilterKind::AlphaBeta: return std::max(0.0, config.alpha / config.beta - 1.0);
    case FilterKind::None:
    case FilterKind::Hampel: return 0.0;
  }
  return 0.0;
}

double MedianOf(const std::vector<double>& values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t mid = sorted.size() / 2;
  return sorted.size() % 2 == 1 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
}

ScalarFilter::ScalarFilter(const FilterConfig& config) : m_config(config) {
  m_config.window = std::max(1, m_config.window);
}

void ScalarFilter::Reset() {
  m_window.clear();
  m_lastOut.reset();
  m_sinceLastOut = 1;
  m_estimate.reset();
  m_velocity = 0.0;
  m_tracked = 0;
}

std::size_t ScalarFilter::Samples() const {
  return m_config.kind == FilterKind::AlphaBeta ? m_tracked : m_window.size();
}

FilterOutput ScalarFilter::Update(double reading) {
  if (m_config.kind == FilterKind::AlphaBeta) {
    FilterOutput out;
    if (!m_estimate) {
      m_estimate = reading;
      m_velocity = 0.0;
      m_tracked = 1;
      out.value = reading;
      return out;
    }
    if (m_tracked < 2) {
      // Two-point start: the first velocity is the first difference, so a ramp is
      // tracked from the second sample instead of being learned from zero.
      m_velocity = reading - *m_estimate;
      m_estimate = reading;
      m_tracked = 2;
    } else {
      const double predicted = *m_estimate + m_velocity;
      const double residual = reading - predicted;
      m_estimate = predicted + m_config.alpha * residual;
      m_velocity += m_config.beta * residual;
    }
    out.value = *m_estimate;
    out.rate = m_velocity;
    return out;
  }

  double value = reading;
  bool rejected = false;
  if (m_config.kind == FilterKind::Median || m_config.kind == FilterKind::Hampel) {
    m_window.push_back(reading);
    while (m_window.size() > static_cast<std::size_t>(m_config.window)) m_window.pop_front();
    const std::vector<double> window(m_window.begin(), m_window.end());
    const double median = MedianOf(window);
    if (m_config.kind == FilterKind::Median) {
      value = median;
    } else if (window.size() >= 3) {
      // Hampel gate: the reading stands unless it is an outlier against the window's
      // own spread; an outlier is replaced by the window median.
      std::vector<double> deviations;
      deviations.reserve(window.size());
      for (const double sample : window) deviations.push_back(std::abs(sample - median));
      const double scale = kMadToSigma * MedianOf(deviations);
      const double gate = std::max(m_config.hampel_floor, m_config.hampel_threshold * scale);
      if (std::abs(reading - median) > gate) {
        value = median;
        rejected = true;
        ++m_rejected;
      }
    }
  }
  FilterOutput out;
  out.value = value;
  if (rejected) {
    // No rate through a rejected reading: the window median lags a ramp, so a difference
    // against it would look like a reversal. The next accepted reading bridges the gap.
    ++m_sinceLastOut;
    return out;
  }
  if (m_lastOut) out.rate = (value - *m_lastOut) / static_cast<double>(m_sinceLastOut);
  m_lastOut = value;
  m_sinceLastOut = 1;
  return out;
}

std::optional<FilterOutput> FilterBank::Update(std::uint32_t key, std::optional<double> reading) {
  auto it = m_filters.find(key);
  if (!reading) {
    if (it != m_filters.end()) it->second.Reset();
    return std::nullopt;
  }
  if (it == m_filters.end()) it = m_filters.emplace(key, ScalarFilter(m_config)).first;
  return it->second.Update(*reading);
}

void FilterBank::Reset(std::uint32_t key) {
  const auto it = m_filters.find(key);
  if (it != m_filters.end()) it->second.Reset();
}

void FilterBank::ResetAll() {
  for (auto& [key, filter] : m_filters) filter.Reset();
}

const ScalarFilter* FilterBank::Find(std::uint32_t key) const {
  const auto it = m_filters.find(key);
  return it == m_filters.end() ? nullptr : &it->second;
}

std::int64_t FilterBank::Rejected() const {
  std::int64_t total = 0;
  for (const auto& [key, filter] : m_filters) total += filter.Rejected();
  return total;
}

}  // namespace bristle
