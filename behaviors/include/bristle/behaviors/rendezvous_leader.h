// SPDX-License-Identifier: MIT
// `rendezvous_leader`: rendezvous with a stationary leader (paper III.A, Fig. 1).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "bristle/api/controller.h"
#include "bristle/api/params.h"
#include "bristle/behaviors/seeker.h"

namespace bristle {

/// Centre distance within which n discs of `diameter` fit around a leader at area fraction
/// `packing` (room units): (diameter / 2) * sqrt(n / packing).
double PackingRadius(int n, double diameter, double packing);

/// Resolved settings of one rendezvous_leader robot.
struct RendezvousLeaderConfig {
  Uid leader = 1;              ///< the stationary leader's UID
  double stop_radius = 0.68;   ///< stop when d_iL is below this (room units)
  bool touch_stop = false;     ///< robust: also stop on touching a stopped robot
  double touch_gap = 0.02;     ///< touching = centre distance below diameter + touch_gap (room units)
  double touch_goal_factor = 1.2;  ///< a touch counts only while d_iL < touch_goal_factor * stop_radius
  int confirm_rounds = 1;      ///< robust: a stop condition must hold this many rounds running
  /// Robust: a straight run that ends blocked (restart while touching a stopped robot with
  /// d_iL < blocked_touch_factor * stop_radius), blocked_restarts times running at the same
  /// d_iL (within touch_gap), stops the robot: the crowd's edge lies beyond touch_goal_factor
  /// when the leader is near a wall. 0 = off (literal).
  double blocked_touch_factor = 0.0;
  int blocked_restarts = 2;    ///< robust: blocked straight runs in a row that stop the robot
  bool filter_stop = true;     ///< the stop tests need the seeker's filtered d_iL below the bound as well as the raw reading
  double diameter = 0.25;      ///< body diameter (room units)
  std::size_t max_bytes = kMaxPayloadBytes;  ///< radio cap (bytes)
  SeekerConfig seeker;         ///< the turn-until-minimum search
};

/// A follower searches with the derivative test and stops near the leader; the leader stands still.
class RendezvousLeaderController final : public Controller {
 public:
  /// Robot `self` with settings `config`.
  RendezvousLeaderController(Uid self, const RendezvousLeaderConfig& config);
  /// Robust only: two bytes [kind, stopped flag] so that others can stop on touching; literal is silent.
  std::optional<Message> Communicate(const Perception& perception) override;
  /// The leader stands still; followers search, go straight, restart or stop.
  Decision Decide(const Perception& perception) override;
  /// Leader for the leader (red from round 0), else Searching.
  Status InitialStatus() const override { return m_self == m_config.leader ? Status::Leader : Status::Searching; }
  /// "restarts" and "minima" of the search.
  std::vector<std::pair<std::string, std::int64_t>> Counters() const override;
  /// Bytes kept between rounds: the object plus its containers' contents.
  std::optional<std::size_t> StateBytes() const override;
  /// True once this follower (or the leader) has stopped for good.
  bool Stopped() const { return m_stopped; }
  /// The search state machine (for tests).
  const DerivativeSeeker& Seeker() const { return m_seeker; }

 private:
  Uid m_self;
  RendezvousLeaderConfig m_config;
  DerivativeSeeker m_seeker;
  bool m_stopped = false;
  int m_stopRounds = 0;  // rounds running in which a stop condition held
  int m_blockedRuns = 0;  // straight runs in a row that ended blocked against the crowd
  double m_blockedAt = 0.0;  // d_iL at the first of them
  std::optional<double> m_lastRaw;  // last round's raw d_iL
};

/// Parameters of `rendezvous_leader`.
std::vector<ParamSpec> RendezvousLeaderParams();

/// Settings for one robot from resolved `params` and the robot's `context`.
RendezvousLeaderConfig MakeRendezvousLeaderConfig(const ControllerContext& context, const Params& params);

}  // namespace bristle
