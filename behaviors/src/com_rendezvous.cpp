// SPDX-License-Identifier: MIT
#include "bristle/behaviors/com_rendezvous.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "bristle/behaviors/filter_params.h"
#include "bristle/behaviors/variant.h"
#include "bristle/behaviors/wire.h"

namespace bristle {
namespace {
// Bytes of a com_rendezvous payload: kind, flags and D_i as float32.
constexpr std::size_t kCentroidPayloadBytes = 1 + 1 + 4;
}  // namespace

ComRendezvousController::ComRendezvousController(Uid self, int n, const ComRendezvousConfig& config)
    : m_self(self),
      m_n(n),
      m_config(config),
      m_seeker(config.seeker) {}

std::size_t ComRendezvousController::TouchSlotOf(Uid other) const {
  const auto it = std::lower_bound(m_touchKeys.begin(), m_touchKeys.end(), other);
  return it != m_touchKeys.end() && *it == other ? static_cast<std::size_t>(it - m_touchKeys.begin())
                                                 : m_touchKeys.size();
}

void ComRendezvousController::FeedTouch(Uid other, std::optional<double> reading) {
  // A median window per robot, as a FilterBank of Median filters keeps it: a missing reading
  // empties that robot's window; a robot not read this round keeps its window unchanged.
  const auto window = static_cast<std::size_t>(m_config.touch_window);
  std::size_t slot = m_touchKeys.size();
  if (m_touchCursor < m_touchKeys.size() && m_touchKeys[m_touchCursor] == other) {
    slot = m_touchCursor;
  } else if (!m_touchKeys.empty() && m_touchKeys.back() >= other) {
    slot = TouchSlotOf(other);
  }
  if (slot == m_touchKeys.size()) {
    if (!reading) return;
    // First reading of this robot: a new window, at its place in UID order.
    const auto it = std::lower_bound(m_touchKeys.begin(), m_touchKeys.end(), other);
    slot = static_cast<std::size_t>(it - m_touchKeys.begin());
    m_touchKeys.insert(it, other);
    m_touchSlots.insert(m_touchSlots.begin() + static_cast<std::ptrdiff_t>(slot), TouchSlot{});
    m_touchRing.insert(m_touchRing.begin() + static_cast<std::ptrdiff_t>(slot * window), window, 0.0);
  }
  m_touchCursor = slot + 1;
  TouchSlot& entry = m_touchSlots[slot];
  if (!reading) {
    entry.head = 0;
    entry.filled = 0;
    return;
  }
  m_touchRing[slot * window + entry.head] = *reading;
  entry.head = entry.head + 1 == window ? 0 : entry.head + 1;
  if (entry.filled < window) ++entry.filled;
  entry.fed = m_decides;
}

std::optional<double> ComRendezvousController::TouchDistance(const Perception& perception, Uid other) const {
  if (m_config.touch_window <= 1) return perception.Distance(other);
  // Only a full window of consecutive readings, the last one from this round, counts: the
  // median of a few readings would still be as noisy as one.
  const auto window = static_cast<std::size_t>(m_config.touch_window);
  const std::size_t slot = TouchSlotOf(other);
  if (slot == m_touchKeys.size()) return std::nullopt;
  const TouchSlot& entry = m_touchSlots[slot];
  if (entry.fed != m_decides || entry.filled < window) return std::nullopt;
  std::array<double, 128> stack{};
  std::vector<double> heap;
  double* scratch = stack.data();
  if (window > stack.size()) {
    heap.resize(window);
    scratch = heap.data();
  }
  std::copy_n(m_touchRing.begin() + static_cast<std::ptrdiff_t>(slot * window), window, scratch);
  return MedianInPlace(scratch, window);
}

std::optional<double> ComRendezvousController::SumOfDistances(const Perception& perception) {
  // Eqn (8). A robot that cannot read every other robot this round has no comparable
  // D_i: it skips the round's derivative rather than mixing sums of different terms.
  const std::size_t neighbors = perception.NeighborCount();
  const bool complete = neighbors + 1 >= static_cast<std::size_t>(m_n);
  if (m_config.touch_window > 1) {
    // The touch windows take every neighbour's reading this round anyway: read each once here.
    m_roundReadings.resize(neighbors);
    m_readingsRound = perception.Round();
    double sum = 0.0;
    bool all = complete;
    for (std::size_t i = 0; i < neighbors; ++i) {
      m_roundReadings[i] = perception.Distance(perception.NeighborAt(i));
      if (m_roundReadings[i]) {
        sum += *m_roundReadings[i];
      } else {
        all = false;
      }
    }
    return all ? std::optional<double>(sum) : std::nullopt;
  }
  if (!complete) return std::nullopt;
  double sum = 0.0;
  for (std::size_t i = 0; i < neighbors; ++i) {
    const std::optional<double> d = perception.Distance(perception.NeighborAt(i));
    if (!d) return std::nullopt;
    sum += *d;
  }
  return sum;
}

std::optional<Message> ComRendezvousController::Communicate(const Perception& perception) {
  m_sentSum = SumOfDistances(perception);
  PayloadWriter writer(WireKind::Centroid, m_config.max_bytes);
  writer.Put(static_cast<std::uint8_t>((m_stopped ? 1U : 0U) | (m_sentSum ? 2U : 0U)));
  writer.Put(static_cast<float>(m_sentSum.value_or(0.0)));
  return writer.Finish();
}

Decision ComRendezvousController::Decide(const Perception& perception) {
  const double others = static_cast<double>(std::max(1, m_n - 1));
  ++m_decides;
  if (m_config.touch_window > 1) {
    // Robust touch windows: every robot's readings feed its own median window each round.
    // Communicate read them this round (unless it was not called, e.g. a dead radio).
    m_touchCursor = 0;
    const std::size_t neighbors = perception.NeighborCount();
    const bool read = m_readingsRound == perception.Round() && m_roundReadings.size() == neighbors;
    for (std::size_t i = 0; i < neighbors; ++i) {
      const Uid other = perception.NeighborAt(i);
      FeedTouch(other, read ? m_roundReadings[i] : perception.Distance(other));
    }
  }
  // Leader election: lowest D_i among this round's broadcasts and the robot's own (ties: lower UID).
  Uid leader = 0;
  double leaderSum = std::numeric_limits<double>::infinity();
  bool leaderStopped = false;
  if (m_sentSum) {
    leader = m_self;
    leaderSum = *m_sentSum;
    leaderStopped = m_stopped;
  }
  std::vector<Uid>& stoppedOthers = m_stoppedOthers;
  stoppedOthers.clear();
  const InboxView inbox = perception.Inbox();
  for (std::size_t i = 0; i < inbox.size(); ++i) {
    const Message& message = inbox[i];
    // [kind, flags, D_i f32] read in place (n messages per robot per round): a shorter or
    // foreign payload is skipped, as PayloadReader would find it invalid.
    if (message.size < kCentroidPayloadBytes || message.payload[0] != static_cast<std::uint8_t>(WireKind::Centroid) ||
        message.sender == m_self) {
      continue;
    }
    const std::uint8_t flags = message.payload[1];
    if ((flags & 1U) != 0) stoppedOthers.push_back(message.sender);
    if ((flags & 2U) == 0) continue;
    float sum = 0.0F;
    std::memcpy(&sum, message.payload.data() + 2, sizeof sum);
    const double value = static_cast<double>(sum);
    if (value < leaderSum || (value == leaderSum && message.sender < leader)) {
      leader = message.sender;
      leaderSum = value;
      leaderStopped = (flags & 1U) != 0;
    }
  }
  m_leader = leader;
  const bool iLead = leader == m_self && leader != 0;
  const double leaderMean = leaderSum / others;

  if (m_stopped) {
    // "If the leader's D_i rises again, restart": a stopped robot resumes when the
    // current leader's mean distance is back above the (hysteresis-scaled) threshold.
    if (leader != 0 && leaderMean > m_config.restart_factor * m_config.stop_mean_distance) {
      m_stopped = false;
      ++m_resumes;
      m_seeker.ForgetHistory();
      m_seeker.Restart();
    } else {
      return {{0.0, 0.0}, iLead ? Status::Leader : Status::Close};
    }
  }

  // Robust: only the first stop may come from the leader rule; later leaders join the
  // stopped cluster by touching it, so no second cluster nucleates elsewhere.
  const bool nucleate = !m_config.single_nucleus || stoppedOthers.empty();
  if (iLead && nucleate && leaderMean < m_config.stop_mean_distance) {
    m_stopped = true;
    return {{0.0, 0.0}, Status::Leader};
  }
  // Close to the leader (if it has stopped) or to any stopped robot: stop and call it close.
  const bool goalSmall = m_config.touch_goal_factor <= 0.0 ||
                         (m_sentSum && *m_sentSum / others < m_config.touch_goal_factor * m_config.stop_mean_distance);
  if (goalSmall) {
    const double touch = m_config.diameter + m_config.touch_gap;
    bool touching = false;
    if (leaderStopped && !iLead) {
      const std::optional<double> d = TouchDistance(perception, leader);
      touching = d && *d < touch;
    }
    for (const Uid other : stoppedOthers) {
      if (touching) break;
      const std::optional<double> d = TouchDistance(perception, other);
      touching = d && *d < touch;
    }
    if (touching) {
      m_stopped = true;
      return {{0.0, 0.0}, Status::Close};
    }
  }
  const Command command = m_seeker.Step(m_sentSum);
  return {command, iLead ? Status::Leader : Status::Searching};
}

std::vector<std::pair<std::string, std::int64_t>> ComRendezvousController::Counters() const {
  return {{"restarts", m_seeker.Restarts()}, {"minima", m_seeker.Minima()}, {"resumes", m_resumes}};
}

std::optional<std::size_t> ComRendezvousController::StateBytes() const {
  return sizeof(*this) - sizeof(decltype(m_roundReadings)) - sizeof(m_readingsRound);
}

std::vector<ParamSpec> ComRendezvousParams() {
  return WithFilterParams({
      VariantParam(),
      {"stop_mean_distance", ParamType::Real, 1.0, 0.01, 100.0, {},
       "the leader stops when D_L/(n-1) is below this (room units); the paper gives no value: 1.0 = 4 diameters, "
       "the mean distance in a loose cluster of about 16 robots (used as is by literal, or when stop_scale is 0)"},
      {"stop_scale", ParamType::Real, 0.25, 0.0, 10.0, {},
       "robust: stop threshold = stop_scale * sqrt(n) instead of a constant, since a cluster's mean distance grows "
       "with sqrt(n); 0.25 measured best (0.15 never stopped with noise, 0.5 stopped loose)"},
      {"correction_rounds", ParamType::Int, std::int64_t{1}, 0, 36, {},
       "rounds of opposite turn after the minimum: the test fires one round late, so one round undoes the overshoot"},
      {"min_depth_per_robot", ParamType::Real, 0.05, 0.0, 1.0, {},
       "robust: accept a minimum only if dD_i/dt <= -min_depth_per_robot * (n-1) (room units/round): half a "
       "full-speed approach for each of the n-1 terms"},
      {"restart_on_no_progress", ParamType::Bool, true, 0, 0, {},
       "robust: restart the search when dD_i/dt >= 0, not only > 0 (a robot blocked head-on sees exactly 0)"},
      {"touch_gap", ParamType::Real, 0.02, 0.0, 1.0, {},
       "'directly next to' = measured centre distance below diameter + touch_gap (room units); 0.02 keeps false "
       "touches rare"},
      {"touch_goal_factor", ParamType::Real, 2.0, 0.0, 100.0, {},
       "robust: a touch counts only while D_i/(n-1) < touch_goal_factor * stop threshold, so that false or "
       "far-out touches cannot spread the stopped set; 0 = off"},
      {"single_nucleus", ParamType::Bool, true, 0, 0, {},
       "robust: the leader rule stops a robot only while no robot is stopped; a later leader joins by touching, so "
       "the swarm cannot freeze as two clusters (measured: 1 run in 10 split at sigma 0 without it)"},
      {"touch_window", ParamType::Int, std::int64_t{12}, 1, 100, {},
       "robust: 'directly next to' is judged on the median of the last touch_window rounds' readings of that robot "
       "(1 = one reading, the literal test); 12 measured best (8: 16/20, 12: 20/20, 16: 19/20 at sigma 0.1). One reading at "
       "sigma 0.1 passes the 0.02 gap 0.1 beyond contact a fifth of the time, so robots stopped apart (3/20)"},
      {"restart_factor", ParamType::Real, 1.2, 1.0, 100.0, {},
       "stopped robots restart when the leader's D_L/(n-1) exceeds restart_factor * stop threshold; robust uses "
       "1.2 so noise alone does not restart, literal uses 1 (the threshold itself)"},
  });
}

ComRendezvousConfig MakeComRendezvousConfig(const ControllerContext& context, const Params& params) {
  ComRendezvousConfig config;
  const double others = static_cast<double>(std::max(1, context.robot_count - 1));
  const double scale = RobustAmount(params, "stop_scale");
  config.stop_mean_distance =
      scale > 0.0 ? scale * std::sqrt(static_cast<double>(context.robot_count)) : params.Real("stop_mean_distance");
  config.single_nucleus = RobustFlag(params, "single_nucleus");
  config.touch_window = IsRobust(params) ? static_cast<int>(params.Int("touch_window")) : 1;
  config.restart_factor = IsRobust(params) ? params.Real("restart_factor") : 1.0;
  config.touch_gap = params.Real("touch_gap");
  config.touch_goal_factor = RobustAmount(params, "touch_goal_factor");
  config.diameter = context.limits.diameter;
  config.max_bytes = context.max_message_bytes;
  config.seeker.speed = context.limits.max_step;
  config.seeker.turn = context.limits.max_turn;
  config.seeker.min_depth = RobustAmount(params, "min_depth_per_robot") * others;
  config.seeker.restart_on_no_progress = RobustFlag(params, "restart_on_no_progress");
  config.seeker.correction_rounds = static_cast<int>(params.Int("correction_rounds")) + FilterLagCorrection(params);
  config.seeker.filter = MakeFilterConfig(params);
  return config;
}

}  // namespace bristle
