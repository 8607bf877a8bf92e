// SPDX-License-Identifier: MIT
#include "bristle/behaviors/rendezvous_leader.h"

#include <algorithm>
#include <cmath>

#include "bristle/behaviors/filter_params.h"
#include "bristle/behaviors/variant.h"
#include "bristle/behaviors/wire.h"

namespace bristle {

double PackingRadius(int n, double diameter, double packing) {
  return 0.5 * diameter * std::sqrt(static_cast<double>(n) / packing);
}

RendezvousLeaderController::RendezvousLeaderController(Uid self, const RendezvousLeaderConfig& config)
    : m_self(self), m_config(config), m_seeker(config.seeker) {
  m_stopped = self == config.leader;
}

std::optional<Message> RendezvousLeaderController::Communicate(const Perception& perception) {
  (void)perception;
  if (!m_config.touch_stop) return std::nullopt;
  PayloadWriter writer(WireKind::Rendezvous, m_config.max_bytes);
  writer.Put(static_cast<std::uint8_t>(m_stopped ? 1 : 0));
  return writer.Finish();
}

Decision RendezvousLeaderController::Decide(const Perception& perception) {
  if (m_self == m_config.leader) return {{0.0, 0.0}, Status::Leader};
  if (m_stopped) return {{0.0, 0.0}, Status::Stopped};
  const std::optional<double> raw = perception.Distance(m_config.leader);
  // With a filter chosen, the filter sees every reading. With filter_stop the stop tests
  // need the filtered and the raw distance both below their bounds: the filtered value
  // rejects lone low readings, the raw one stops a filter's lag (a median trails the
  // robot by (window - 1) / 2 rounds) from stopping a robot on its way out.
  const std::optional<double> filtered = m_seeker.Feed(raw);
  const std::optional<double> toLeader =
      m_config.filter_stop && filtered && raw ? std::optional<double>(std::max(*filtered, *raw)) : raw;
  bool stopNow = toLeader && *toLeader < m_config.stop_radius;
  const double touchBound = m_config.touch_goal_factor * m_config.stop_radius;
  const double blockedBound = m_config.blocked_touch_factor * m_config.stop_radius;
  bool touching = false;  // within touch_gap of a robot that broadcasts "stopped"
  if (!stopNow && m_config.touch_stop && toLeader && *toLeader < std::max(touchBound, blockedBound)) {
    const InboxView inbox = perception.Inbox();
    for (std::size_t i = 0; i < inbox.size() && !touching; ++i) {
      const Message& message = inbox[i];
      PayloadReader reader(message, WireKind::Rendezvous);
      const std::optional<std::uint8_t> flags = reader.Get<std::uint8_t>();
      if (!flags || (*flags & 1U) == 0) continue;
      const std::optional<double> gap = perception.Distance(message.sender);
      touching = gap && *gap < m_config.diameter + m_config.touch_gap;
    }
    stopNow = touching && *toLeader < touchBound;
  }
  const std::int64_t restartsBefore = m_seeker.Restarts();
  // With a filter, a straight run pushed against a stopped robot ends on the raw reading's
  // no progress: the filter's rate would see it only after its lag (a median: (window - 1) / 2
  // rounds), and the robot would push the crowd outward all that time on every loop.
  if (m_config.seeker.filter.kind != FilterKind::None && touching && raw && m_lastRaw &&
      *raw >= *m_lastRaw && m_seeker.CurrentPhase() == DerivativeSeeker::Phase::Straight) {
    m_seeker.Restart();
  }
  m_lastRaw = raw;
  // A stop condition must hold confirm_rounds rounds running: one noisy reading alone
  // does not end the search for good.
  m_stopRounds = stopNow ? m_stopRounds + 1 : 0;
  if (m_stopRounds >= m_config.confirm_rounds) {
    m_stopped = true;
    return {{0.0, 0.0}, Status::Stopped};
  }
  const Command command = m_seeker.Act();
  // Blocked stop: a straight run that ends (no progress) while touching a stopped robot
  // within blocked_touch_factor * stop radius has reached the crowd's edge on its best
  // heading. When the leader is near a wall the crowd is one-sided and its edge lies past
  // touch_goal_factor, so the robot would circle and push there for good (at sigma 0 the
  // loop repeats exactly). blocked_restarts such runs in a row, each blocked within touch_gap
  // of the same d_iL as the first, stop it; any other restart starts the count again. The
  // same-place test keeps noisy readings (which rarely repeat) from stopping robots just
  // outside the rendezvous radius.
  if (m_config.blocked_touch_factor > 0.0 && m_seeker.Restarts() > restartsBefore) {
    const bool blocked = touching && *toLeader < blockedBound;
    const bool samePlace = m_blockedRuns > 0 && std::abs(*toLeader - m_blockedAt) <= m_config.touch_gap;
    m_blockedRuns = blocked ? (samePlace ? m_blockedRuns + 1 : 1) : 0;
    if (blocked && m_blockedRuns == 1) m_blockedAt = *toLeader;
    if (m_blockedRuns >= m_config.blocked_restarts) {
      m_stopped = true;
      return {{0.0, 0.0}, Status::Stopped};
    }
  }
  return {command, Status::Searching};
}

std::vector<std::pair<std::string, std::int64_t>> RendezvousLeaderController::Counters() const {
  return {{"restarts", m_seeker.Restarts()}, {"minima", m_seeker.Minima()}};
}

std::optional<std::size_t> RendezvousLeaderController::StateBytes() const { return sizeof(*this); }

std::vector<ParamSpec> RendezvousLeaderParams() {
  return WithFilterParams({
      VariantParam(),
      {"leader_uid", ParamType::Int, std::int64_t{1}, 1, 1.0e9, {},
       "UID of the stationary leader (the paper's L); robot 1 unless the scenario says otherwise"},
      {"stop_radius", ParamType::Real, 0.0, 0.0, 100.0, {},
       "stop when d_iL is below this (room units); 0 = (diameter/2)*sqrt(n/packing_fraction), room for all n discs"},
      {"packing_fraction", ParamType::Real, 0.5, 0.05, 0.9069, {},
       "area fraction of the gathered crowd used for the derived stop radius; 0.5 leaves room for late arrivals"},
      {"correction_rounds", ParamType::Int, std::int64_t{1}, 0, 36, {},
       "rounds of opposite turn after the minimum: the test fires one round late, so one round undoes the overshoot"},
      {"min_depth", ParamType::Real, 0.05, 0.0, 1.0, {},
       "robust: accept a minimum only if the derivative there is <= -min_depth (room units/round); 0.05 = half a "
       "full-speed approach, well above the noise of a derivative difference (pitfalls note)"},
      {"restart_on_no_progress", ParamType::Bool, true, 0, 0, {},
       "robust: restart the search when the derivative is >= 0, not only > 0 (a robot pushed head-on into a stopped "
       "one sees exactly 0 and would push forever)"},
      {"touch_stop", ParamType::Bool, true, 0, 0, {},
       "robust: also stop when touching a stopped robot (needs a 2-byte broadcast), so the crowd can grow past the "
       "stop radius"},
      {"confirm_rounds", ParamType::Int, std::int64_t{2}, 1, 100, {},
       "robust: a stop condition (goal or touch) must hold this many rounds running (literal: 1); 2 makes a stop "
       "caused by one noisy reading rare"},
      {"touch_gap", ParamType::Real, 0.02, 0.0, 1.0, {},
       "robust: touching = measured centre distance below diameter + touch_gap (room units); 0.02 keeps false "
       "touches rare"},
      {"filter_stop", ParamType::Bool, true, 0, 0, {},
       "with a filter: the stop tests need the filtered d_iL below the bound as well as the raw one (no effect with "
       "filter = none); one raw reading below the stop radius is what stops robots far out at high sigma"},
      {"touch_goal_factor", ParamType::Real, 1.2, 1.0, 100.0, {},
       "robust: a touch counts only while d_iL < touch_goal_factor * stop radius, so touches far from the leader "
       "cannot grow a one-sided crowd; 1.2 keeps touch-stops, even noisy ones, inside the rendezvous radius (stop radius + 1 diameter)"},
      {"blocked_touch_factor", ParamType::Real, 1.35, 0.0, 100.0, {},
       "robust (with touch_stop): a straight run that ends blocked (restart) while touching a stopped robot with "
       "d_iL < blocked_touch_factor * stop radius counts as reaching the crowd's edge; blocked_restarts such runs in a "
       "row stop the robot. A leader near a wall makes the crowd one-sided and its edge lies past touch_goal_factor, "
       "where the last robots circled and pushed for good (random leader, sigma 0: tuning seeds 1-20 14/20 without; "
       "fresh seeds 1001-1040 33/40 without against 39/40 with; see docs/behaviors.md); 1.35 stays inside the rendezvous radius (1.37 * stop radius for n = 15); 0 = off"},
      {"blocked_restarts", ParamType::Int, std::int64_t{2}, 1, 100, {},
       "robust: blocked straight runs in a row, each within touch_gap of the first one's d_iL (see "
       "blocked_touch_factor), that stop the robot; 2 = it stops on its second time through (1 fell to 12/20 at "
       "sigma 0.1, random leader, tuning seeds 1-20; fresh seeds 1001-1040: 25/40 against 30/40)"},
  });
}

RendezvousLeaderConfig MakeRendezvousLeaderConfig(const ControllerContext& context, const Params& params) {
  RendezvousLeaderConfig config;
  config.leader = static_cast<Uid>(params.Int("leader_uid"));
  config.diameter = context.limits.diameter;
  config.stop_radius = params.Real("stop_radius") > 0.0
                           ? params.Real("stop_radius")
                           : PackingRadius(context.robot_count, context.limits.diameter, params.Real("packing_fraction"));
  config.touch_stop = RobustFlag(params, "touch_stop");
  config.touch_gap = params.Real("touch_gap");
  config.confirm_rounds = IsRobust(params) ? static_cast<int>(params.Int("confirm_rounds")) : 1;
  config.touch_goal_factor = params.Real("touch_goal_factor");
  config.blocked_touch_factor = RobustAmount(params, "blocked_touch_factor");
  config.blocked_restarts = static_cast<int>(params.Int("blocked_restarts"));
  config.max_bytes = context.max_message_bytes;
  config.seeker.speed = context.limits.max_step;
  config.seeker.turn = context.limits.max_turn;
  config.seeker.min_depth = RobustAmount(params, "min_depth");
  config.seeker.restart_on_no_progress = RobustFlag(params, "restart_on_no_progress");
  config.seeker.correction_rounds = static_cast<int>(params.Int("correction_rounds")) + FilterLagCorrection(params);
  config.seeker.filter = MakeFilterConfig(params);
  config.filter_stop = params.Bool("filter_stop");
  return config;
}

}  // namespace bristle
