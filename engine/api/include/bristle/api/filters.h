// SPDX-License-Identifier: MIT
// Distance filters a behavior may run on its own readings: the paper's future work
// ("memory of past measurements and a filter that discards outliers"). They live in
// the controller API because they use nothing but a robot's own readings, one a round,
// and keep their memory per target, exactly as a real robot's firmware would.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bristle {

/// Which filter a behavior applies to a distance signal.
enum class FilterKind : std::uint8_t {
  None,       ///< the raw reading and the raw finite difference (the paper)
  Median,     ///< median of the last `window` readings
  Hampel,     ///< the reading, unless it lies more than `hampel_threshold` scaled MADs from the window median
  AlphaBeta,  ///< constant-velocity alpha-beta tracker on (d, d-dot)
};

/// Lower-case name of a filter kind ("none", "median", "hampel", "alphabeta").
std::string_view FilterKindName(FilterKind kind);

/// The kind for a lower-case name; nullopt when the name is not a filter.
std::optional<FilterKind> FilterKindFromName(std::string_view name);

/// The names FilterKindFromName accepts, in declaration order (for parameter choices).
std::vector<std::string> FilterKindNames();

/// Tuning of one filter.
struct FilterConfig {
  FilterKind kind = FilterKind::None;  ///< which filter
  int window = 5;                      ///< Median / Hampel: readings kept (rounds); >= 1
  double hampel_threshold = 3.0;       ///< Hampel: gate in scaled MADs (1.4826 * MAD estimates sigma for Gaussian noise)
  double hampel_floor = 0.01;          ///< Hampel: readings this close to the median always pass (room units), so a noise-free, constant window (MAD 0) does not gate every change
  double alpha = 0.5;                  ///< AlphaBeta: position gain in (0, 1]
  double beta = 0.1;                   ///< AlphaBeta: velocity gain in (0, 2) (per round)
};

/// One filtered sample: the estimate of d and of its change per round.
struct FilterOutput {
  double value = 0.0;                  ///< filtered distance (room units)
  std::optional<double> rate;          ///< filtered d-dot (room units / round); nullopt until two samples exist
};

/// A filter on one scalar signal that arrives once a round. Each filter owns its
/// history; a gap (missing reading) empties it, so no estimate spans the gap.
class ScalarFilter {
 public:
  /// A filter with tuning `config` (window clamped to >= 1).
  explicit ScalarFilter(const FilterConfig& config);
  /// Feeds this round's reading and returns the estimate. For None, Median and Hampel the
  /// rate is the finite difference of successive outputs (Hampel: none on a rejected
  /// reading, and the next one spans the rejected rounds); for AlphaBeta it is the tracked velocity.
  FilterOutput Update(double reading);
  /// Forgets all history (a missing reading, or a robot that resumes after standing).
  void Reset();
  /// Readings held in the window since the last Reset (AlphaBeta: samples since the last Reset, capped at 2).
  std::size_t Samples() const;
  /// Readings rejected by the Hampel gate so far.
  std::int64_t Rejected() const { return m_rejected; }
  /// The tuning in use.
  const FilterConfig& Config() const { return m_config; }

 private:
  // The window as a ring: m_ring holds up to `window` readings (allocated once, on the
  // first reading, and kept across Reset), m_head is the slot the next reading goes to.
  FilterConfig m_config;
  std::vector<double> m_ring;        // last readings (Median, Hampel), oldest first from m_head when full
  std::size_t m_head = 0;            // next slot to write
  std::size_t m_filled = 0;          // readings in the ring (<= window)
  std::optional<double> m_lastOut;   // last accepted output, for the finite-difference rate
  int m_sinceLastOut = 1;            // rounds since m_lastOut (more than 1 after Hampel rejections)
  std::optional<double> m_estimate;  // AlphaBeta: position
  double m_velocity = 0.0;           // AlphaBeta: velocity (room units / round)
  std::size_t m_tracked = 0;         // AlphaBeta: samples since Reset (capped at 2)
  std::int64_t m_rejected = 0;
};

/// One ScalarFilter per target UID (or any integer key), created on first use, so a
/// robot's readings of different robots never mix. Filters sit in one flat array in
/// ascending key order; a caller that feeds keys in ascending order each round (UIDs of
/// a neighbour list) finds each one in O(1) through a moving cursor.
class FilterBank {
 public:
  /// A bank whose filters all use `config`.
  explicit FilterBank(const FilterConfig& config) : m_config(config) {}
  /// Feeds target `key`'s reading this round; a missing reading resets that target's filter.
  std::optional<FilterOutput> Update(std::uint32_t key, std::optional<double> reading);
  /// Forgets the history of one target.
  void Reset(std::uint32_t key);
  /// Forgets every target's history.
  void ResetAll();
  /// The filter of `key`, or nullptr when it was never fed.
  const ScalarFilter* Find(std::uint32_t key) const;
  /// Readings rejected by Hampel gates, over all targets.
  std::int64_t Rejected() const;
  /// The tuning in use.
  const FilterConfig& Config() const { return m_config; }

 private:
  // Index of `key` in m_keys, or m_keys.size() when absent.
  std::size_t Slot(std::uint32_t key) const;
  FilterConfig m_config;
  std::vector<std::uint32_t> m_keys;    // ascending
  std::vector<ScalarFilter> m_filters;  // m_filters[i] belongs to m_keys[i]
  mutable std::size_t m_cursor = 0;     // slot after the last one looked up
};

/// How many rounds later than the raw finite difference the filter's rate follows a
/// steadily changing signal (rounds): Median (window - 1) / 2, AlphaBeta alpha / beta - 1
/// (its velocity lags a constant acceleration by alpha / beta - 1/2), None and Hampel 0.
double FilterLagRounds(const FilterConfig& config);

/// Median of `values` (NaN when empty); the input is copied, not reordered.
double MedianOf(const std::vector<double>& values);

/// Median of values[0 .. count) (NaN when count is 0), reordering them in place (the
/// same number MedianOf gives for the same values, without a copy or a sort).
double MedianInPlace(double* values, std::size_t count);

}  // namespace bristle
