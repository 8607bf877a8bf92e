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

void ComRendezvousController::FeedTouch(Uid other, double reading) {
  // A median window per robot, as a FilterBank of Median filters keeps it: a missing reading
  // (NaN) empties that robot's window; a robot not read this round keeps its window unchanged.
  std::size_t slot = m_touchKeys.size();
  if (m_touchCursor < m_touchKeys.size() && m_touchKeys[m_touchCursor] == other) {
    slot = m_touchCursor;
  } else if (!m_touchKeys.empty() && m_touchKeys.back() >= other) {
    slot = TouchSlotOf(other);
  }
  if (slot == m_touchKeys.size()) {
    // No window: the first reading of this robot (a new, empty window), or one whose window of
    // far readings was dropped (it comes back as it was: full of far readings). A missing reading
    // would have emptied a window, so it forgets a dropped one.
    const auto dropped = std::lower_bound(m_farDropped.begin(), m_farDropped.end(), other);
    const bool was_far = dropped != m_farDropped.end() && *dropped == other;
    if (was_far) m_farDropped.erase(dropped);
    if (std::isnan(reading)) return;
    slot = InsertTouchSlot(other, was_far);
  }
  m_touchCursor = slot + 1;
  FeedWindow(m_touchSlots[slot], m_touchRing.data() + slot, m_touchCapacity,
             static_cast<std::uint8_t>(m_config.touch_window), FarDistance(), reading);
}

void ComRendezvousController::FeedWindow(TouchSlot& entry, double* column, std::size_t stride, std::uint8_t window,
                                         double far, double reading) {
  if (std::isnan(reading)) {
    entry = TouchSlot{};
    return;
  }
  const bool is_far = reading >= far;
  if (is_far && entry.far_run >= window) {
    // The window held only far readings and still does: its planes are left as they are (all
    // far), so most robots of a large swarm cost a read of this entry and no write.
    if (entry.filled < window) ++entry.filled;
    return;
  }
  column[entry.head * stride] = reading;
  entry.head = static_cast<std::uint8_t>(entry.head + 1 == window ? 0 : entry.head + 1);
  if (entry.filled < window) ++entry.filled;
  entry.far_run = is_far ? static_cast<std::uint8_t>(entry.far_run + 1) : std::uint8_t{0};
}

std::size_t ComRendezvousController::InsertTouchSlot(Uid other, bool far) {
  const auto window = static_cast<std::size_t>(m_config.touch_window);
  if (m_touchKeys.size() == m_touchCapacity) DropFarWindows();
  const std::size_t size = m_touchKeys.size();
  if (size == m_touchCapacity) {
    // Planes grow geometrically, but never past the n - 1 robots there are to read (a small
    // swarm's windows take no more memory than one flat ring would).
    const std::size_t most = static_cast<std::size_t>(std::max(1, m_n - 1));
    const std::size_t capacity = std::max(size + 1, std::min(most, std::max<std::size_t>(8, 2 * m_touchCapacity)));
    std::vector<double> ring(window * capacity, 0.0);
    for (std::size_t plane = 0; plane < window; ++plane) {
      std::copy_n(m_touchRing.begin() + static_cast<std::ptrdiff_t>(plane * m_touchCapacity), size,
                  ring.begin() + static_cast<std::ptrdiff_t>(plane * capacity));
    }
    m_touchRing.swap(ring);
    m_touchCapacity = capacity;
  }
  const std::size_t slot =
      static_cast<std::size_t>(std::lower_bound(m_touchKeys.begin(), m_touchKeys.end(), other) - m_touchKeys.begin());
  for (std::size_t plane = 0; plane < window; ++plane) {
    const auto first = m_touchRing.begin() + static_cast<std::ptrdiff_t>(plane * m_touchCapacity);
    std::copy_backward(first + static_cast<std::ptrdiff_t>(slot), first + static_cast<std::ptrdiff_t>(size),
                       first + static_cast<std::ptrdiff_t>(size + 1));
    first[static_cast<std::ptrdiff_t>(slot)] = far ? FarDistance() : 0.0;
  }
  m_touchKeys.insert(m_touchKeys.begin() + static_cast<std::ptrdiff_t>(slot), other);
  const auto full = static_cast<std::uint8_t>(window);
  m_touchSlots.insert(m_touchSlots.begin() + static_cast<std::ptrdiff_t>(slot),
                      far ? TouchSlot{0, full, full} : TouchSlot{});
  return slot;
}

// With a range, robots come and go, and a window kept for every robot ever read would make the
// planes (and every insertion's shift) grow with the run. A window of only far readings of a
// robot not read this round is dropped instead, and its UID remembered: such a window decides
// the touch test as any full window of far readings does (Touching), so it is rebuilt as one when
// the robot is read again, and the test, the windows' counts and every decision stay the same.
void ComRendezvousController::DropFarWindows() {
  const auto window = static_cast<std::uint8_t>(m_config.touch_window);
  std::size_t kept = 0;
  for (std::size_t slot = 0; slot < m_touchKeys.size(); ++slot) {
    const Uid key = m_touchKeys[slot];
    if (m_touchSlots[slot].far_run >= window && !std::binary_search(m_roundUids.begin(), m_roundUids.end(), key)) {
      m_farDropped.insert(std::lower_bound(m_farDropped.begin(), m_farDropped.end(), key), key);
      continue;
    }
    if (kept != slot) {
      m_touchKeys[kept] = key;
      m_touchSlots[kept] = m_touchSlots[slot];
      for (std::size_t plane = 0; plane < window; ++plane) {
        m_touchRing[plane * m_touchCapacity + kept] = m_touchRing[plane * m_touchCapacity + slot];
      }
    }
    ++kept;
  }
  m_touchKeys.resize(kept);
  m_touchSlots.resize(kept);
}

void ComRendezvousController::FeedTouches() {
  // Every robot read before is read again (all-pairs sensing after the first round): the keys
  // are this round's neighbours, slot by slot, and no search is needed.
  // n - 1 distinct UIDs other than this robot's are all of them, so then no comparison is needed.
  const std::size_t others = static_cast<std::size_t>(std::max(0, m_n - 1));
  const bool same =
      m_roundUids.size() == m_touchKeys.size() &&
      (m_roundUids.size() == others || std::equal(m_roundUids.begin(), m_roundUids.end(), m_touchKeys.begin()));
  if (same) {
    // Pointers and sizes in locals: the loop's stores cannot then make the compiler reload them.
    const auto window = static_cast<std::uint8_t>(m_config.touch_window);
    const double far = FarDistance();
    const std::size_t stride = m_touchCapacity;
    const std::size_t count = m_roundReadings.size();
    double* ring = m_touchRing.data();
    TouchSlot* slots = m_touchSlots.data();
    const double* readings = m_roundReadings.data();
    for (std::size_t slot = 0; slot < count; ++slot)
      FeedWindow(slots[slot], ring + slot, stride, window, far, readings[slot]);
    return;
  }
  for (std::size_t i = 0; i < m_roundReadings.size(); ++i) FeedTouch(m_roundUids[i], m_roundReadings[i]);
}

bool ComRendezvousController::Touching(const Perception& perception, Uid other, double touch) const {
  if (m_config.touch_window <= 1) {
    const std::optional<double> d = perception.Distance(other);
    return d && *d < touch;
  }
  // Only a full window of consecutive readings, the last one from this round, counts: the
  // median of a few readings would still be as noisy as one. Read this round means listed
  // this round (a dropped reading emptied its window).
  const auto window = static_cast<std::size_t>(m_config.touch_window);
  if (!std::binary_search(m_roundUids.begin(), m_roundUids.end(), other)) return false;
  const std::size_t slot = TouchSlotOf(other);
  if (slot == m_touchKeys.size()) return false;
  const TouchSlot& entry = m_touchSlots[slot];
  if (entry.filled < window) return false;
  // A window's far readings may be older far readings (FeedWindow stops writing a window of
  // far ones). The test is the same: readings are never negative, so a median that takes a
  // far reading (>= 2 * touch) is at least touch whichever far readings it takes, and the
  // near readings, all below every far one, sit at the same ranks.
  std::array<double, 128> stack{};
  std::vector<double> heap;
  double* scratch = stack.data();
  if (window > stack.size()) {
    heap.resize(window);
    scratch = heap.data();
  }
  for (std::size_t k = 0; k < window; ++k) scratch[k] = m_touchRing[k * m_touchCapacity + slot];
  return MedianInPlace(scratch, window) < touch;
}

void ComRendezvousController::ReadRound(const Perception& perception) {
  const std::size_t neighbors = perception.NeighborCount();
  m_roundReadings.resize(neighbors);
  m_roundUids.resize(neighbors);
  perception.NeighborDistances(m_roundReadings);
  perception.Neighbors(m_roundUids);
  m_readingsRound = perception.Round();
}

std::optional<double> ComRendezvousController::SumOfDistances(const Perception& perception) {
  // Eqn (8). A robot that cannot read every other robot this round has no comparable
  // D_i: it skips the round's derivative rather than mixing sums of different terms.
  const std::size_t neighbors = perception.NeighborCount();
  const bool complete = neighbors + 1 >= static_cast<std::size_t>(m_n);
  if (m_config.touch_window > 1) {
    // The touch windows take every neighbour's reading this round anyway: read them all here.
    ReadRound(perception);
    // In reading order, as the readings came; a dropped reading (NaN) makes the sum NaN, and
    // readings are finite, so nothing else can.
    double sum = 0.0;
    for (const double d : m_roundReadings) sum += d;
    return complete && !std::isnan(sum) ? std::optional<double>(sum) : std::nullopt;
  }
  // Literal: the rule as written reads robot by robot and gives up at the first missing one.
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
  if (m_config.touch_window > 1) {
    // Robust touch windows: every robot's readings feed its own median window each round.
    // Communicate read them this round (unless it was not called, e.g. a dead radio).
    m_touchCursor = 0;
    const std::size_t neighbors = perception.NeighborCount();
    if (m_readingsRound != perception.Round() || m_roundReadings.size() != neighbors) ReadRound(perception);
    FeedTouches();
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
    if (leaderStopped && !iLead) touching = Touching(perception, leader, touch);
    for (const Uid other : stoppedOthers) {
      if (touching) break;
      touching = Touching(perception, other, touch);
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
  // The round's readings are scratch (their vectors' headers left out). The touch windows are
  // state: a key, an entry and touch_window readings for every robot with a window, and a UID for
  // every dropped window of far readings (the ring's spare capacity is the allocator's, as a
  // robot would size the ring to what it keeps).
  const std::size_t window = m_config.touch_window > 1 ? static_cast<std::size_t>(m_config.touch_window) : 0;
  const std::size_t windows = m_touchKeys.size() * (sizeof(Uid) + sizeof(TouchSlot) + window * sizeof(double)) +
                              m_farDropped.size() * sizeof(Uid);
  return sizeof(*this) - sizeof(decltype(m_roundReadings)) - sizeof(decltype(m_roundUids)) - sizeof(m_readingsRound) +
         windows;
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
       "the swarm cannot freeze as two clusters (1 run in 10 split at sigma 0 without it; fresh seeds 1001-1040: 39/40 "
       "with it, 38/40 without at sigma 0, 39/40 against 26/40 at sigma 0.1)"},
      {"touch_window", ParamType::Int, std::int64_t{12}, 1, 100, {},
       "robust: 'directly next to' is judged on the median of the last touch_window rounds' readings of that robot "
       "(1 = one reading, the literal test); 12 measured best on the tuning seeds 1-20 (8: 16/20, 12: 20/20, 16: 19/20 at "
       "sigma 0.1); fresh seeds 1001-1040: 8 40/40, 12 39/40, 16 39/40. One reading at sigma 0.1 passes the 0.02 gap 0.1 "
       "beyond contact a fifth of the time, so robots stopped apart (3/20; fresh 2/40)"},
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
