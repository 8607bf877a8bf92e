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

double MedianInPlace(double* values, std::size_t count) {
  if (count == 0) return std::numeric_limits<double>::quiet_NaN();
  // nth_element picks the same elements a full sort would put at mid - 1 and mid.
  const std::size_t mid = count / 2;
  std::nth_element(values, values + mid, values + count);
  const double upper = values[mid];
  if (count % 2 == 1) return upper;
  const double lower = *std::max_element(values, values + mid);
  return 0.5 * (lower + upper);
}

double MedianOf(const std::vector<double>& values) {
  std::vector<double> copy = values;
  return MedianInPlace(copy.data(), copy.size());
}

ScalarFilter::ScalarFilter(const FilterConfig& config) : m_config(config) {
  m_config.window = std::max(1, m_config.window);
}

void ScalarFilter::Reset() {
  m_head = 0;
  m_filled = 0;
  m_lastOut.reset();
  m_sinceLastOut = 1;
  m_estimate.reset();
  m_velocity = 0.0;
  m_tracked = 0;
}

std::size_t ScalarFilter::Samples() const {
  return m_config.kind == FilterKind::AlphaBeta ? m_tracked : m_filled;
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
    const auto window = static_cast<std::size_t>(m_config.window);
    if (m_ring.size() != window) m_ring.assign(window, 0.0);  // once per filter, not per reading
    m_ring[m_head] = reading;
    m_head = m_head + 1 == window ? 0 : m_head + 1;
    if (m_filled < window) ++m_filled;
    // The readings sit in m_ring[0 .. m_filled); the median does not depend on their order.
    constexpr std::size_t kStackWindow = 64;
    std::array<double, kStackWindow> stack{};
    std::vector<double> heap;
    double* scratch = stack.data();
    if (m_filled > kStackWindow) {
      heap.resize(m_filled);
      scratch = heap.data();
    }
    std::copy_n(m_ring.begin(), m_filled, scratch);
    const double median = MedianInPlace(scratch, m_filled);
    if (m_config.kind == FilterKind::Median) {
      value = median;
    } else if (m_filled >= 3) {
      // Hampel gate: the reading stands unless it is an outlier against the window's
      // own spread; an outlier is replaced by the window median.
      for (std::size_t k = 0; k < m_filled; ++k) scratch[k] = std::abs(scratch[k] - median);
      const double scale = kMadToSigma * MedianInPlace(scratch, m_filled);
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

std::size_t FilterBank::Slot(std::uint32_t key) const {
  // Fast paths: the key after the last one looked up, or a new largest key.
  if (m_cursor < m_keys.size() && m_keys[m_cursor] == key) return m_cursor++;
  if (m_keys.empty() || m_keys.back() < key) return m_keys.size();
  const auto it = std::lower_bound(m_keys.begin(), m_keys.end(), key);
  const auto slot = static_cast<std::size_t>(it - m_keys.begin());
  if (slot < m_keys.size() && m_keys[slot] == key) {
    m_cursor = slot + 1;
    return slot;
  }
  return m_keys.size();
}

std::optional<FilterOutput> FilterBank::Update(std::uint32_t key, std::optional<double> reading) {
  std::size_t slot = Slot(key);
  const bool found = slot < m_keys.size();
  if (!reading) {
    if (found) m_filters[slot].Reset();
    return std::nullopt;
  }
  if (!found) {
    const auto it = std::lower_bound(m_keys.begin(), m_keys.end(), key);
    slot = static_cast<std::size_t>(it - m_keys.begin());
    m_keys.insert(it, key);
    m_filters.insert(m_filters.begin() + static_cast<std::ptrdiff_t>(slot), ScalarFilter(m_config));
    m_cursor = slot + 1;
  }
  return m_filters[slot].Update(*reading);
}

void FilterBank::Reset(std::uint32_t key) {
  const std::size_t slot = Slot(key);
  if (slot < m_keys.size()) m_filters[slot].Reset();
}

void FilterBank::ResetAll() {
  for (ScalarFilter& filter : m_filters) filter.Reset();
}

const ScalarFilter* FilterBank::Find(std::uint32_t key) const {
  const std::size_t slot = Slot(key);
  return slot < m_keys.size() ? &m_filters[slot] : nullptr;
}

std::int64_t FilterBank::Rejected() const {
  std::int64_t total = 0;
  for (const ScalarFilter& filter : m_filters) total += filter.Rejected();
  return total;
}

}  // namespace bristle
