// SPDX-License-Identifier: MIT
// Range-only tracking of the leader's pose in a follower's own frame (robust follow_leader).
//
// A follower reads only d_iL, but it knows its own commands and hears the leader's (the leader
// broadcasts the speed and turn it drove last round). Those motions make the distance readings
// informative: how d_iL changes under known motions of both robots pins down where the leader is
// and which way it heads, relative to the follower. A bank of extended Kalman filters, one per
// start hypothesis of bearing and relative heading, tracks that pose; the most likely one is the
// estimate. The bank has a fixed capacity, so a follower's memory does not grow with n.
#pragma once

#include <array>
#include <cstdint>

#include "bristle/api/controller.h"

namespace bristle {

/// How the tracker models motion and readings.
struct LeaderTrackerConfig {
  float position_noise = 0.015F;  ///< unmodelled displacement per round (collisions, drive lag) (room units)
  float heading_noise = 0.03F;    ///< unmodelled heading change per round (radians)
  float range_sigma = 0.03F;      ///< standard deviation the tracker assumes for a distance reading (room units)
  float forgetting = 0.97F;       ///< weight kept by a hypothesis' past evidence each round (1 = never forget)
  float reseed_margin = 10.0F;    ///< a re-seeded hypothesis starts this far below the best log-likelihood
};

/// The leader's pose in the follower's frame: x ahead, y to the left, heading relative to the follower's.
struct LeaderEstimate {
  float x = 0.0F;            ///< leader position ahead of the follower (room units)
  float y = 0.0F;            ///< leader position to the follower's left (room units)
  float heading = 0.0F;      ///< leader heading minus follower heading (radians, wrapped to (-pi, pi])
  float position_sd = 0.0F;  ///< standard deviation of the position, largest axis (room units)
  float heading_sd = 0.0F;   ///< standard deviation of the relative heading (radians)
};

/// A bank of 3-state EKFs over (x, y, relative heading); fixed size, no heap.
class LeaderTracker {
 public:
  /// Hypotheses in the bank: 8 bearings x 4 relative headings at the first reading.
  static constexpr int kHypotheses = 32;
  /// A tracker with settings `config`; it starts empty (no hypothesis until the first reading).
  explicit LeaderTracker(const LeaderTrackerConfig& config) : m_config(config) {}
  /// Moves every hypothesis by the follower's command `own` and the leader's `leader`, both of last round.
  void Predict(const Command& own, const Command& leader);
  /// Folds in this round's distance reading to the leader (room units); starts the bank on the first one.
  void Update(double range);
  /// Restarts the least likely hypothesis at `range` (room units), cycling through the start sectors.
  void Reseed(double range);
  /// True once the bank has been started by a reading.
  bool Started() const { return m_started; }
  /// Drops every hypothesis (the next reading restarts the bank).
  void Reset() { m_started = false; }
  /// The most likely hypothesis (meaningless before Started()).
  LeaderEstimate Best() const;

 private:
  struct Hypothesis {
    std::array<float, 3> state{};       // x, y, relative heading
    std::array<float, 6> covariance{};  // upper triangle: xx, xy, xh, yy, yh, hh
    float log_likelihood = 0.0F;
  };
  void Seed(Hypothesis& h, int sector, float range, float log_likelihood) const;
  LeaderTrackerConfig m_config;
  int m_nextSeed = 0;
  std::array<Hypothesis, kHypotheses> m_bank{};
  bool m_started = false;
};

}  // namespace bristle
