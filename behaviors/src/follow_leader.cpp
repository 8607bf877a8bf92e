// SPDX-License-Identifier: MIT
#include "bristle/behaviors/follow_leader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "bristle/behaviors/filter_params.h"
#include "bristle/behaviors/leader_tracker.h"
#include "bristle/behaviors/portable_math.h"
#include "bristle/behaviors/variant.h"
#include "bristle/behaviors/wire.h"

namespace bristle {
namespace {
// Bytes of a follow_leader payload: kind, flags, hop, parent (u16), speed and turn (f32).
constexpr std::size_t kFollowPayloadBytes = 1 + 1 + 1 + 2 + 4 + 4;

double WrapAngle(double angle) {
  while (angle > std::numbers::pi) angle -= 2.0 * std::numbers::pi;
  while (angle <= -std::numbers::pi) angle += 2.0 * std::numbers::pi;
  return angle;
}
}  // namespace

Course::Course(CourseConfig config) : m_config(std::move(config)) {}

Command Course::Next() {
  Command command{m_config.speed, 0.0};
  switch (m_config.kind) {
    case CourseConfig::Kind::Circle:
      command.turn = m_config.speed / m_config.radius;
      break;
    case CourseConfig::Kind::Waypoints: {
      if (m_config.waypoints.empty()) break;
      const auto& target = m_config.waypoints[m_leg % m_config.waypoints.size()];
      if (std::hypot(target[0] - m_x, target[1] - m_y) < m_config.tolerance) {
        m_leg = (m_leg + 1) % m_config.waypoints.size();
      }
      const auto& aim = m_config.waypoints[m_leg];
      const double bearing = WrapAngle(std::atan2(aim[1] - m_y, aim[0] - m_x) - m_heading);
      command.turn = std::clamp(bearing, -m_config.max_turn, m_config.max_turn);
      break;
    }
    case CourseConfig::Kind::Program: {
      if (m_config.program.empty()) break;
      while (m_legRounds >= static_cast<std::int64_t>(m_config.program[m_leg][0])) {
        m_legRounds = 0;
        m_leg = (m_leg + 1) % m_config.program.size();
      }
      command.speed = m_config.program[m_leg][1];
      command.turn = DegreesToRadians(m_config.program[m_leg][2]);
      ++m_legRounds;
      break;
    }
  }
  // Dead reckoning along the commanded arc (mid-round heading), as the engine drives it.
  const double mid = m_heading + 0.5 * command.turn;
  m_x += command.speed * std::cos(mid);
  m_y += command.speed * std::sin(mid);
  m_heading = WrapAngle(m_heading + command.turn);
  return command;
}

FollowLeaderController::FollowLeaderController(Uid self, const FollowLeaderConfig& config)
    : m_self(self), m_config(config), m_seeker(config.seeker), m_course(config.course) {
  if (config.track && self != config.leader) {
    LeaderTrackerConfig tracker;
    tracker.range_sigma = static_cast<float>(config.track_range_sigma);
    tracker.forgetting = 1.0F - 1.0F / static_cast<float>(config.track_memory_rounds);
    m_tracker = std::make_unique<LeaderTracker>(tracker);
  }
}

FollowLeaderController::~FollowLeaderController() = default;

std::optional<LeaderEstimate> FollowLeaderController::ConfidentEstimate() const {
  if (!m_tracker || !m_tracker->Started() || !m_haveMotion) return std::nullopt;
  const LeaderEstimate estimate = m_tracker->Best();
  if (estimate.heading_sd > m_config.track_heading_sd || estimate.position_sd > m_config.track_position_sd) {
    return std::nullopt;
  }
  return estimate;
}

std::optional<Command> FollowLeaderController::TrackedCommand(bool close, std::optional<double> toLeader) {
  const std::optional<LeaderEstimate> confident = ConfidentEstimate();
  if (!confident) return std::nullopt;
  const LeaderEstimate& estimate = *confident;
  const double maxTurn = m_config.seeker.turn;
  const double maxStep = m_config.seeker.speed;
  // portable:: functions, not libm's, so that the host and the firmware decide the same bits.
  const double d =
      toLeader.value_or(static_cast<double>(std::sqrt(estimate.x * estimate.x + estimate.y * estimate.y)));
  if (!close) {
    // Lead pursuit: aim where the leader will be when this robot, at full speed, gets there.
    const double lead = m_leaderMotion.speed * d / maxStep;
    const double aimX = estimate.x + lead * portable::Cos(estimate.heading);
    const double aimY = estimate.y + lead * portable::Sin(estimate.heading);
    const auto aim = static_cast<double>(portable::Atan2(static_cast<float>(aimY), static_cast<float>(aimX)));
    return Command{maxStep, std::clamp(aim, -maxTurn, maxTurn)};
  }
  // Close: blend the bearing to the leader (when beyond hold_distance) with the leader's heading.
  const float bearing = portable::Atan2(estimate.y, estimate.x);
  const double hold = m_config.hold_distance + std::max(0, m_hop - 1) * m_config.chain_spacing;
  const double weight = std::clamp((d - hold) / 0.5, 0.0, 1.0);
  const auto weightF = static_cast<float>(weight);
  const float desiredY = weightF * portable::Sin(bearing) + (1.0F - weightF) * portable::Sin(estimate.heading);
  const float desiredX = weightF * portable::Cos(bearing) + (1.0F - weightF) * portable::Cos(estimate.heading);
  const auto desired = static_cast<double>(portable::Atan2(desiredY, desiredX));
  const double turn = std::clamp(m_leaderMotion.turn + m_config.track_turn_gain * desired, -maxTurn, maxTurn);
  const double speed =
      std::clamp(m_leaderMotion.speed + m_config.track_speed_gain * (d - hold) * portable::Cos(bearing), 0.0, maxStep);
  return Command{speed, turn};
}

std::optional<Message> FollowLeaderController::Communicate(const Perception& perception) {
  (void)perception;
  const bool leader = m_self == m_config.leader;
  const bool close = leader || m_hop > 0;
  const Command motion = leader ? m_sent : m_leaderMotion;
  const bool haveMotion = leader || m_haveMotion;
  PayloadWriter writer(WireKind::Follow, m_config.max_bytes);
  writer.Put(static_cast<std::uint8_t>((close ? 1U : 0U) | (haveMotion ? 2U : 0U)));
  writer.Put(static_cast<std::uint8_t>(leader ? 0 : std::clamp(m_hop, 0, 255)));
  writer.Put(static_cast<std::uint16_t>(std::min<Uid>(m_parent, 65535)));
  writer.Put(static_cast<float>(motion.speed));
  writer.Put(static_cast<float>(motion.turn));
  return writer.Finish();
}

Decision FollowLeaderController::Decide(const Perception& perception) {
  if (m_self == m_config.leader) {
    m_sent = m_course.Next();
    return {m_sent, Status::Leader};
  }
  // Re-evaluated from scratch every round: directly close, else the shortest chain through a
  // close robot that does not rely on this one (so two robots cannot hold each other close)
  // and is shorter than max_hops (so longer loops count up and die out).
  const bool wasClose = m_hop > 0;
  int hop = 0;
  Uid parent = 0;
  const std::optional<double> toLeader = perception.Distance(m_config.leader);
  if (toLeader && *toLeader < m_config.close_distance) {
    hop = 1;
    parent = m_config.leader;
  }
  // The view indexes the inbox without a virtual call per message: at n = 1,000 with every robot
  // hearing every other, this loop runs a million times a round.
  const InboxView inbox = perception.Inbox();
  bool heardLeader = false;
  for (std::size_t i = 0; i < inbox.size() && !heardLeader; ++i) heardLeader = inbox[i].sender == m_config.leader;
  std::optional<Command> relayed;
  for (std::size_t i = 0; i < inbox.size(); ++i) {
    const Message& message = inbox[i];
    // Messages the loop below would skip whatever they hold: this robot's own, and every
    // follower's once this robot is directly close (hop 1). Skipping them unread changes nothing.
    const bool fromLeader = message.sender == m_config.leader;
    if (message.sender == m_self || (hop == 1 && !fromLeader)) continue;
    // The payload [kind, flags, hop, parent u16, speed f32, turn f32] read in place: this
    // loop runs n times per robot per round, so it checks the size once instead of per field
    // (a shorter or foreign message is skipped, as PayloadReader would find it invalid), and
    // a follower that is not close is skipped before the rest is read.
    if (message.size < kFollowPayloadBytes || message.payload[0] != static_cast<std::uint8_t>(WireKind::Follow))
      continue;
    const std::uint8_t flags = message.payload[1];
    if (!fromLeader && (flags & 1U) == 0) continue;
    const std::uint8_t theirHop = message.payload[2];
    std::uint16_t theirParent = 0;
    float speed = 0.0F;
    float turn = 0.0F;
    std::memcpy(&theirParent, message.payload.data() + 3, sizeof theirParent);
    std::memcpy(&speed, message.payload.data() + 5, sizeof speed);
    std::memcpy(&turn, message.payload.data() + 9, sizeof turn);
    const Command motion{static_cast<double>(speed), static_cast<double>(turn)};
    const bool hasMotion = (flags & 2U) != 0;
    if (fromLeader) {
      if (hasMotion) {
        m_leaderMotion = motion;
        m_haveMotion = true;
      }
      continue;
    }
    if (theirParent == m_self || theirHop + 1 > m_config.max_hops) continue;
    const std::optional<double> gap = perception.Distance(message.sender);
    if (!gap || *gap >= m_config.link_distance) continue;
    if (hop == 0 || theirHop + 1 < hop) {
      hop = theirHop + 1;
      parent = message.sender;
      if (hasMotion) relayed = motion;
    }
  }
  // Out of the leader's radio range, the parent's relayed copy of its motion is used.
  if (!heardLeader && relayed) {
    m_leaderMotion = *relayed;
    m_haveMotion = true;
  }
  // The leader broadcasts the command it drove last round, and this reading was taken after both robots drove
  // theirs: move the tracker's hypotheses by the two, then fold the reading in.
  if (m_tracker) {
    if (m_haveMotion) m_tracker->Predict(m_lastOwn, m_leaderMotion);
    if (toLeader) {
      m_tracker->Update(*toLeader);
      m_tracker->Reseed(*toLeader);
    }
  }
  if (hop > 0 && !m_haveMotion) hop = 0;  // close but never heard the leader's motion: cannot copy it
  // Robust join test (docs/behaviors.md, "B in a crowd"): a robot copies the leader with the heading
  // it had when it joined, and a heading off the leader's by phi drifts it round a circle 2r sin(phi/2)
  // from the leader. In a crowd the chain rule lets a robot join at any heading (its turning loop
  // brushes the group), so a far robot may join through a chain only from a straight run that
  // approaches the leader from behind. Heading at the leader from angle gamma off its back, a robot
  // closes at speed - leader speed x cos(gamma): at least join_min_closing (a real approach, not a
  // robot blocked or moving across the line of sight) and at most that rate at join_angle (not head-on).
  if (hop > 1 && !wasClose && m_config.join_angle > 0.0) {
    const double maxClosing = m_config.seeker.speed - m_leaderMotion.speed * std::cos(m_config.join_angle);
    const std::optional<double> ds = m_seeker.LastDerivative();
    const bool fromBehind = m_seeker.CurrentPhase() == DerivativeSeeker::Phase::Straight && ds && *ds >= -maxClosing &&
                            *ds <= -m_config.join_min_closing;
    if (!fromBehind) hop = 0;
  }
  m_hop = hop;
  m_parent = parent;
  if (hop > 0) {
    if (!wasClose) ++m_joins;
    m_lastOwn = TrackedCommand(true, toLeader).value_or(m_leaderMotion);
    return {m_lastOwn, Status::Close};
  }
  if (wasClose) {
    // Left the zone: the rendezvous search starts afresh (its history is from copied motion).
    ++m_drops;
    m_seeker.ForgetHistory();
    m_seeker.Restart();
  }
  const Command search = m_seeker.Step(toLeader);
  m_lastOwn = TrackedCommand(false, toLeader).value_or(search);
  return {m_lastOwn, Status::Searching};
}

std::vector<std::pair<std::string, std::int64_t>> FollowLeaderController::Counters() const {
  return {{"restarts", m_seeker.Restarts()}, {"joins", m_joins}, {"drops", m_drops}};
}

std::optional<std::size_t> FollowLeaderController::StateBytes() const {
  std::size_t table_bytes = 0;
  for (const ParamTable* table : {&m_config.course.waypoints, &m_config.course.program}) {
    for (const auto& row : *table) table_bytes += sizeof(ParamTable::value_type) + row.size() * sizeof(double);
  }
  // The Course keeps its own copy of the course tables.
  return sizeof(*this) + 2 * table_bytes + (m_tracker ? sizeof(LeaderTracker) : 0);
}

std::vector<ParamSpec> FollowLeaderParams() {
  return WithFilterParams({
      VariantParam(),
      {"leader_uid",
       ParamType::Int,
       std::int64_t{1},
       1,
       1.0e9,
       {},
       "UID of the leader; robot 1 unless the scenario says otherwise"},
      {"course",
       ParamType::Text,
       std::string("circle"),
       0,
       0,
       {"circle", "waypoints", "program"},
       "the leader's pre-ordained course, in its own start frame (dead reckoning, no global position)"},
      {"course_speed",
       ParamType::Real,
       0.05,
       0.0,
       1.0,
       {},
       "leader speed (room units/round); half of full speed so that followers at full speed can catch up"},
      {"course_radius",
       ParamType::Real,
       1.5,
       0.1,
       100.0,
       {},
       "circle course: turn radius (room units); 1.5 keeps a circle started at the room centre 2 units from the walls"},
      {"waypoints",
       ParamType::Table,
       ParamTable{{2.0, 0.0}, {2.0, 2.0}, {0.0, 2.0}, {0.0, 0.0}},
       0,
       0,
       {},
       "waypoints course: loop of rows [x, y] in the leader's start frame (x ahead, y to the left; room units)"},
      {"waypoint_tolerance",
       ParamType::Real,
       0.3,
       0.01,
       10.0,
       {},
       "waypoints course: reached within this dead-reckoned distance (room units); above the 0.29 turn radius at "
       "half speed so that a waypoint is never orbited"},
      {"program",
       ParamType::Table,
       ParamTable{{60.0, 0.05, 0.0}, {30.0, 0.05, 3.0}},
       0,
       0,
       {},
       "program course: loop of rows [rounds, speed, turn_deg] (room units/round, degrees/round)"},
      {"close_distance",
       ParamType::Real,
       0.6,
       0.0,
       100.0,
       {},
       "directly close: d_iL below this (room units); 0.6 holds a packed ring of about 8 robots around the leader"},
      {"link_distance",
       ParamType::Real,
       0.4,
       0.0,
       100.0,
       {},
       "close through a close robot: measured distance below this (room units); 0.4 = within 0.15 of contact"},
      {"max_hops",
       ParamType::Int,
       std::int64_t{0},
       0,
       255,
       {},
       "longest accepted chain of close links: 0 = transitive (the paper's rule; n-1, the longest chain without a "
       "loop, so a lost loop dies out); 1 = direct only (close only while d_iL < close_distance, the baseline the "
       "paper's collision claim compares against); k = at most k links"},
      {"join_angle_deg",
       ParamType::Real,
       60.0,
       0.0,
       180.0,
       {},
       "robust: a far robot joins through a chain only from a straight run closing on d_iL at most max_step - the "
       "broadcast leader speed x cos(this), i.e. chasing from within this angle of the leader's back (its copied "
       "heading then stays near the leader's); 0 = no join test. 60: 20/20 at n = 24 against 8/20, tuning seeds 1-20, before "
       "the leader tracker; with it, fresh seeds 1001-1040 give 40/40 either way "
       "(docs/behaviors.md)"},
      {"join_min_closing",
       ParamType::Real,
       0.03,
       0.0,
       1.0,
       {},
       "robust: ... and closing at least this fast (room units/round): a robot blocked in the crowd or moving across "
       "the line of sight closes near 0 at any heading; 0.03 = 0.6 x a chase from straight behind (0.1 - 0.05)"},
      {"track",
       ParamType::Bool,
       true,
       0,
       0,
       {},
       "robust: estimate the leader's pose relative to this robot from d_iL, this robot's own commands and the "
       "leader's "
       "broadcast speed and turn (a bank of 32 range-only Kalman filters, 1,296 bytes), and steer by it once it is "
       "certain: far robots aim where the leader will be, close robots match its heading at their distance. Fresh "
       "seeds 1001-1040: n = 24 40/40 (29/40 without), n = 48 40/40 (0/40), n = 8 40/40 up to sigma 0.2"},
      {"hold_distance",
       ParamType::Real,
       0.4,
       0.0,
       100.0,
       {},
       "tracking: distance to the leader a directly close robot keeps (room units); 0.4 = a gap of 0.15 between "
       "bodies"},
      {"chain_spacing",
       ParamType::Real,
       0.35,
       0.0,
       10.0,
       {},
       "tracking: a robot close through a chain of h links keeps hold_distance + (h - 1) x this from the leader (room "
       "units), so the chain's rings do not press on the leader; tuned on seeds 1-20 at n = 48 (0.2: 0.20 contacts per "
       "robot-round, 0.35: 0.11, 0.45: 14/20 successes); fresh seeds 1001-1040 at n = 48: 0.109 against 0.207 with 0"},
      {"track_heading_sd_deg",
       ParamType::Real,
       20.0,
       0.0,
       180.0,
       {},
       "tracking: steer by the estimate only while its relative heading is this certain (degrees); else the paper's "
       "rules (copy, or search)"},
      {"track_position_sd",
       ParamType::Real,
       0.3,
       0.0,
       100.0,
       {},
       "tracking: ... and its position this certain (room units)"},
      {"track_range_sigma",
       ParamType::Real,
       0.1,
       0.001,
       10.0,
       {},
       "tracking: reading noise the tracker assumes (room units); 0.1 holds from sigma 0 to 0.2, 0.03 lost every run "
       "from sigma 0.1 (seeds 1-20)"},
      {"track_memory_rounds",
       ParamType::Int,
       std::int64_t{33},
       1,
       100000,
       {},
       "tracking: rounds over which a hypothesis' past readings weigh in its likelihood (forgetting 1 - 1/this); 1 = "
       "judged on this round's reading alone"},
      {"track_turn_gain",
       ParamType::Real,
       0.3,
       0.0,
       10.0,
       {},
       "tracking: turn per round per radian between this robot's heading and the one it wants"},
      {"track_speed_gain",
       ParamType::Real,
       0.1,
       0.0,
       10.0,
       {},
       "tracking: extra speed per room unit beyond the distance a close robot keeps (1/round); 0.2 pressed harder "
       "into the group (0.125 contacts per robot-round at n = 48 against 0.109, seeds 1-20)"},
      {"correction_rounds",
       ParamType::Int,
       std::int64_t{1},
       0,
       36,
       {},
       "rounds of opposite turn after the minimum: the test fires one round late, so one round undoes the overshoot"},
      {"min_depth",
       ParamType::Real,
       0.025,
       0.0,
       1.0,
       {},
       "robust: accept a minimum only if the derivative there is <= -min_depth (room units/round); 0.025 = half the "
       "best closing speed on a leader moving at half speed"},
      {"restart_on_no_progress",
       ParamType::Bool,
       true,
       0,
       0,
       {},
       "robust: restart the search when the derivative is >= 0, not only > 0"},
  });
}

FollowLeaderConfig MakeFollowLeaderConfig(const ControllerContext& context, const Params& params) {
  FollowLeaderConfig config;
  config.leader = static_cast<Uid>(params.Int("leader_uid"));
  config.close_distance = params.Real("close_distance");
  config.link_distance = params.Real("link_distance");
  const std::int64_t hops = params.Int("max_hops");
  config.max_hops = hops > 0 ? static_cast<int>(hops) : std::max(1, context.robot_count - 1);
  config.max_bytes = context.max_message_bytes;
  config.join_angle = DegreesToRadians(RobustAmount(params, "join_angle_deg"));
  config.join_min_closing = params.Real("join_min_closing");
  config.track = RobustFlag(params, "track");
  config.hold_distance = params.Real("hold_distance");
  config.track_heading_sd = DegreesToRadians(params.Real("track_heading_sd_deg"));
  config.track_position_sd = params.Real("track_position_sd");
  config.chain_spacing = params.Real("chain_spacing");
  config.track_range_sigma = params.Real("track_range_sigma");
  config.track_memory_rounds = static_cast<int>(params.Int("track_memory_rounds"));
  config.track_turn_gain = params.Real("track_turn_gain");
  config.track_speed_gain = params.Real("track_speed_gain");
  config.seeker.speed = context.limits.max_step;
  config.seeker.turn = context.limits.max_turn;
  config.seeker.min_depth = RobustAmount(params, "min_depth");
  config.seeker.restart_on_no_progress = RobustFlag(params, "restart_on_no_progress");
  config.seeker.correction_rounds = static_cast<int>(params.Int("correction_rounds")) + FilterLagCorrection(params);
  config.seeker.filter = MakeFilterConfig(params);
  CourseConfig& course = config.course;
  const std::string& kind = params.Text("course");
  course.kind = kind == "waypoints" ? CourseConfig::Kind::Waypoints
                : kind == "program" ? CourseConfig::Kind::Program
                                    : CourseConfig::Kind::Circle;
  course.speed = std::min(params.Real("course_speed"), context.limits.max_step);
  course.radius = params.Real("course_radius");
  course.tolerance = params.Real("waypoint_tolerance");
  course.max_turn = context.limits.max_turn;
  course.waypoints = params.Table("waypoints");
  course.program = params.Table("program");
  for (const auto& row : course.waypoints) {
    if (row.size() != 2) throw ParamError("waypoints", "behavior.params.waypoints rows must be [x, y]");
  }
  for (const auto& row : course.program) {
    if (row.size() != 3 || row[0] < 1.0 || row[1] < 0.0) {
      throw ParamError("program", "behavior.params.program rows must be [rounds >= 1, speed >= 0, turn_deg]");
    }
  }
  if (course.kind == CourseConfig::Kind::Waypoints && course.waypoints.empty()) {
    throw ParamError("waypoints", "behavior.params.waypoints must list at least one [x, y] for course = 'waypoints'");
  }
  if (course.kind == CourseConfig::Kind::Program && course.program.empty()) {
    throw ParamError("program", "behavior.params.program must list at least one row for course = 'program'");
  }
  return config;
}

}  // namespace bristle
