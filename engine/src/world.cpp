// SPDX-License-Identifier: MIT
// The round loop: sense, communicate, decide, move (paper II.B), faults, contacts and readings.
//
// The Box2D side (units, walls, bodies, the car force model) is in room_physics.cpp.
#include "bristle/engine/world.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <unordered_map>

#include "bristle/engine/noise.h"
#include "grid.h"
#include "phase_pool.h"
#include "room_physics.h"

namespace bristle {
namespace {

using detail::kMetersPerUnit;
using detail::kWallTag;

double WrapAngle(double angle) {
  angle = std::remainder(angle, 2.0 * std::numbers::pi);
  return angle <= -std::numbers::pi ? angle + 2.0 * std::numbers::pi : angle;
}

}  // namespace

ControllerError::ControllerError(Uid uid, std::int64_t round, const std::string& what)
    : std::runtime_error("robot " + std::to_string(uid) + ", round " + std::to_string(round) + ": " + what),
      m_uid(uid),
      m_round(round) {}

struct World::Impl final : b2ContactListener {
  // ---- definition and state
  WorldDef def;
  std::int64_t round = 0;
  std::size_t count = 0;
  detail::RoomPhysics room;  // the Box2D bodies and the force model
  std::vector<RobotState> states;
  std::vector<Command> actuated;  // commands as the motors realize them this round (faults applied)
  std::vector<std::unique_ptr<Controller>> controllers;
  ContactLog contacts;
  std::unordered_map<const b2Contact*, std::size_t> open_contacts;
  std::vector<std::int64_t> last_touch;  // per robot: the last round a contact of it began or ended
  std::vector<double> path_length;       // per robot: distance travelled so far (room units)

  // ---- per-round sensing and radio
  std::vector<double> xs, ys;   // positions at the start of the round (radio)
  std::vector<double> sx, sy;   // sensing snapshot: positions at the last sensor refresh (sensing.period)
  std::int64_t snap_round = 0;  // round of the last sensor refresh (keys its noise)
  double full_scale = 0.0;      // sensing range, or the room's diagonal: the quantizer's and outliers' scale
  bool noise_free = false;      // sigma 0 and no outliers: a reading is the (quantized) truth
  bool neighbor_lists = false;  // readable robots come from neighbor_start/uids (range or max_neighbors)
  bool inbox_lists = false;     // inboxes come from inbox_start/items (range, loss or dead radios)
  detail::UniformGrid sense_grid, radio_grid;
  std::vector<std::uint32_t> neighbor_start, neighbor_uids;  // CSR of readable robots, ascending UID
  std::vector<Message> messages;                             // this round's broadcasts, ascending sender
  std::vector<std::int32_t> message_of;                      // robot index -> index in messages, or -1
  std::vector<std::uint32_t> inbox_start, inbox_items;       // CSR of delivered message indices
  std::uint64_t snap_key = 0;  // ReadingKey(seed, snap_round, ., .) up to its last mix (see SnapKey)
  // Buffers of the CSR builders, kept across rounds so the round loop does not allocate.
  std::vector<std::vector<std::uint32_t>> part_items;
  std::vector<std::vector<std::pair<double, std::uint32_t>>> part_candidates;
  std::vector<std::uint32_t> csr_counts;
  std::vector<double> message_x, message_y;
  // ---- faults (FaultDef), per robot
  std::vector<std::uint8_t> sensor_dead, radio_dead, motor_stuck;
  std::vector<double> speed_factor, turn_offset;
  std::vector<std::uint64_t> bytes_sent;
  std::uint64_t readings_taken = 0;
  bool record_readings = false;
  std::vector<ReadingRecord> reading_log;
  // ---- threads: one Perception, reading counter and reading log per chunk of robots
  std::unique_ptr<detail::PhasePool> pool;
  std::vector<std::uint64_t> part_taken;
  std::vector<std::vector<ReadingRecord>> part_logs;
  std::vector<std::optional<Message>> outgoing;  // this round's Communicate results, by robot

  // ---- the Perception handed to controllers, re-aimed at one robot at a time
  class Senses final : public Perception {
   public:
    Senses(Impl& impl, std::uint64_t& taken, std::vector<ReadingRecord>& log)
        : m_impl(impl), m_taken(taken), m_log(log) {}
    void Aim(std::size_t index, bool with_inbox) {
      m_index = index;
      m_withInbox = with_inbox;
    }
    Uid Self() const override { return static_cast<Uid>(m_index + 1); }
    std::int64_t Round() const override { return m_impl.round; }
    int RobotCount() const override { return static_cast<int>(m_impl.count); }
    std::size_t NeighborCount() const override {
      if (m_impl.SensorDead(m_index)) return 0;
      if (!m_impl.neighbor_lists) return m_impl.count - 1;
      return m_impl.neighbor_start[m_index + 1] - m_impl.neighbor_start[m_index];
    }
    Uid NeighborAt(std::size_t i) const override {
      if (i >= NeighborCount()) throw std::out_of_range("Perception::NeighborAt: index past NeighborCount()");
      if (!m_impl.neighbor_lists) return static_cast<Uid>(i < m_index ? i + 1 : i + 2);
      return m_impl.neighbor_uids[m_impl.neighbor_start[m_index] + i];
    }
    std::optional<double> Distance(Uid target) const override {
      if (target < 1 || target > m_impl.count || target == Self()) return std::nullopt;
      const std::size_t other = target - 1;
      bool readable = !m_impl.SensorDead(m_index);
      if (readable && m_impl.neighbor_lists) {
        const auto first = m_impl.neighbor_uids.begin() + m_impl.neighbor_start[m_index];
        const auto last = m_impl.neighbor_uids.begin() + m_impl.neighbor_start[m_index + 1];
        readable = std::binary_search(first, last, target);
      }
      const double dx = m_impl.sx[other] - m_impl.sx[m_index];
      const double dy = m_impl.sy[other] - m_impl.sy[m_index];
      return Read(std::sqrt(dx * dx + dy * dy), readable, target, false, target);
    }
    std::optional<double> BeaconDistance(std::string_view name) const override {
      const auto& beacons = m_impl.def.beacons;
      for (std::size_t b = 0; b < beacons.size(); ++b) {
        if (beacons[b].name != name) continue;
        const double dx = beacons[b].x - m_impl.sx[m_index];
        const double dy = beacons[b].y - m_impl.sy[m_index];
        const double truth = std::sqrt(dx * dx + dy * dy);
        const double range = m_impl.def.sensing.range;
        const bool readable = !m_impl.SensorDead(m_index) && (range <= 0.0 || truth <= range);
        return Read(truth, readable, BeaconTargetId(static_cast<std::uint32_t>(b)), true, static_cast<Uid>(b));
      }
      return std::nullopt;
    }
    std::size_t InboxSize() const override {
      if (!m_withInbox) return 0;
      if (m_impl.inbox_lists) return m_impl.inbox_start[m_index + 1] - m_impl.inbox_start[m_index];
      return m_impl.messages.size() - (m_impl.message_of[m_index] >= 0 ? 1 : 0);
    }
    const Message& InboxAt(std::size_t i) const override {
      const InboxView inbox = Inbox();
      if (i >= inbox.size()) throw std::out_of_range("Perception::InboxAt: index past InboxSize()");
      return inbox[i];
    }
    InboxView Inbox() const override {
      const std::size_t count = InboxSize();
      if (count == 0) return {};
      if (m_impl.inbox_lists)
        return InboxView::Indexed(m_impl.messages.data(), m_impl.inbox_items.data() + m_impl.inbox_start[m_index],
                                  count);
      // Everyone hears everyone: every message but the robot's own, which sits at message_of[index].
      const std::int32_t own = m_impl.message_of[m_index];
      return own >= 0 ? InboxView::Contiguous(m_impl.messages.data(), count, static_cast<std::size_t>(own))
                      : InboxView::Contiguous(m_impl.messages.data(), count);
    }

   private:
    // Every path returns its own optional: one built in a stack slot and merged (a byte store
    // of the flag, then a word load of it for the return registers) stalled store forwarding
    // and was most of the cost of a noise-free reading.
    std::optional<double> Read(double truth, bool readable, std::uint32_t key_target, bool beacon,
                               Uid logged_target) const {
      const SensingDef& sensing = m_impl.def.sensing;
      const auto observer = static_cast<std::uint32_t>(m_index + 1);
      if (readable && sensing.dropout > 0.0) {
        const std::uint64_t drop_key = ReadingKey(m_impl.def.seed, m_impl.round, observer, key_target);
        readable = UniformFromKey(StreamKey(drop_key, KeyStream::Dropout)) >= sensing.dropout;
      }
      if (!readable) {
        if (m_impl.record_readings) {
          m_log.push_back(
              {static_cast<Uid>(observer), logged_target, beacon, std::numeric_limits<double>::quiet_NaN()});
        }
        return std::nullopt;
      }
      ++m_taken;
      // Keyed by the refresh round: between refreshes the sensor repeats its last reading exactly.
      // Noise-free readings need no key (the hash is most of a reading's cost); without bits
      // Quantize returns its input.
      const double value = !m_impl.noise_free
                               ? NoisyDistance(sensing, truth, m_impl.SnapKey(observer, key_target), m_impl.full_scale)
                           : sensing.bits > 0 ? Quantize(truth, sensing.bits, m_impl.full_scale)
                                              : truth;
      if (m_impl.record_readings) m_log.push_back({static_cast<Uid>(observer), logged_target, beacon, value});
      return std::optional<double>(value);
    }

    Impl& m_impl;
    std::uint64_t& m_taken;
    std::vector<ReadingRecord>& m_log;
    std::size_t m_index = 0;
    bool m_withInbox = false;
  };
  std::vector<std::unique_ptr<Senses>> part_senses;

  // Splits robots 0..count-1 over the pool (or runs them here); job(part, begin, end).
  template <class Job>
  void ForRobots(Job&& job) {
    pool->Run(count, job);
  }

  // Adds the chunks' reading counts and logs to the round's, in robot order.
  void MergeReadings() {
    for (std::size_t part = 0; part < part_taken.size(); ++part) {
      readings_taken += part_taken[part];
      part_taken[part] = 0;
      reading_log.insert(reading_log.end(), part_logs[part].begin(), part_logs[part].end());
      part_logs[part].clear();
    }
  }

  // ---- construction
  // Marks the robots named in the fault lists; a UID outside 1..n is a definition error.
  void ApplyFaultLists() {
    auto mark = [this](const std::vector<Uid>& uids, std::vector<std::uint8_t>& flags, const char* key) {
      flags.assign(count, 0);
      for (const Uid uid : uids) {
        if (uid < 1 || uid > count) {
          throw DefinitionError(key, std::string(key) + " names robot " + std::to_string(uid) +
                                         ", but UIDs run from 1 to " + std::to_string(count));
        }
        flags[uid - 1] = 1;
      }
    };
    mark(def.faults.dead_sensors, sensor_dead, "faults.dead_sensors");
    mark(def.faults.dead_radios, radio_dead, "faults.dead_radios");
    mark(def.faults.stuck, motor_stuck, "faults.stuck");
  }

  void CheckPoses(std::span<const Pose> poses) const {
    const double r = def.robot.diameter / 2.0;
    // Poses may touch walls and each other but not overlap by more than the contact tolerance.
    constexpr double kTolerance = 1e-9;
    detail::UniformGrid grid;
    grid.Reset(def.room_size, def.robot.diameter);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Pose& p = poses[i];
      const std::string key = "placement.robots[" + std::to_string(i) + "]";
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.heading)) {
        throw DefinitionError(key, key + ": x, y and heading_deg must be finite numbers");
      }
      if (p.x < r - kTolerance || p.y < r - kTolerance || p.x > def.room_size - r + kTolerance ||
          p.y > def.room_size - r + kTolerance) {
        std::ostringstream message;
        message << key << " at (" << p.x << ", " << p.y << ") is outside the room: centres must lie in [" << r << ", "
                << def.room_size - r << "] on both axes";
        throw DefinitionError(key, message.str());
      }
      grid.ForEachInsertedNear(p.x, p.y, def.robot.diameter, [&](std::uint32_t j) {
        const double dx = poses[j].x - p.x;
        const double dy = poses[j].y - p.y;
        if (std::sqrt(dx * dx + dy * dy) < def.robot.diameter - kTolerance) {
          std::ostringstream message;
          message << key << " at (" << p.x << ", " << p.y << ") overlaps placement.robots[" << j << "] at ("
                  << poses[j].x << ", " << poses[j].y
                  << "): centres must be at least robot.diameter = " << def.robot.diameter << " apart";
          throw DefinitionError(key, message.str());
        }
      });
      grid.Insert(static_cast<std::uint32_t>(i), p.x, p.y);
    }
  }

  // ReadingKey(def.seed, snap_round, observer, target), its first two mixes done once a refresh.
  std::uint64_t SnapKey(std::uint32_t observer, std::uint32_t target) const {
    return Mix64(snap_key ^ ((static_cast<std::uint64_t>(observer) << 32U) | target));
  }

  // ---- faults
  bool SensorDead(std::size_t i) const { return sensor_dead[i] != 0 && round >= def.faults.dead_sensor_round; }
  bool RadioDead(std::size_t i) const { return radio_dead[i] != 0 && round >= def.faults.dead_radio_round; }
  bool MotorStuck(std::size_t i) const { return motor_stuck[i] != 0 && round >= def.faults.stuck_round; }

  // ---- the round
  void Sense() {
    for (std::size_t i = 0; i < count; ++i) {
      xs[i] = states[i].x;
      ys[i] = states[i].y;
    }
    // Synchronous sensor refresh every `period` rounds (round 1 always refreshes).
    if ((round - 1) % def.sensing.period != 0) return;
    sx = xs;
    sy = ys;
    snap_round = round;
    // The same chain as ReadingKey, stopped before the (observer, target) mix.
    snap_key = Mix64(Mix64(def.seed ^ 0x5EB5E5B0B0B0ULL) ^ static_cast<std::uint64_t>(snap_round));
    if (neighbor_lists) BuildNeighbors();
  }

  // Fills the CSR of readable robots: within range (grid) and, with max_neighbors, only the
  // nearest ones (ties to the lower UID); each list in ascending UID.
  void BuildNeighbors() {
    const double range = def.sensing.range;
    const auto limit = static_cast<std::size_t>(def.sensing.max_neighbors);
    if (range > 0.0) sense_grid.Build(sx, sy);
    ClearParts();
    std::vector<std::uint32_t>& counts = csr_counts;
    ForRobots([&](std::size_t part, std::size_t begin, std::size_t end) {
      std::vector<std::pair<double, std::uint32_t>>& candidates = part_candidates[part];
      std::vector<std::uint32_t>& items = part_items[part];
      for (std::size_t i = begin; i < end; ++i) {
        candidates.clear();
        auto consider = [&](std::uint32_t j) {
          if (j == i) return;
          const double dx = sx[j] - sx[i];
          const double dy = sy[j] - sy[i];
          const double d2 = dx * dx + dy * dy;
          if (range <= 0.0 || d2 <= range * range) candidates.emplace_back(d2, j);
        };
        if (range > 0.0) {
          sense_grid.ForEachNear(sx[i], sy[i], range, consider);
        } else {
          for (std::uint32_t j = 0; j < count; ++j) consider(j);
        }
        if (limit > 0 && candidates.size() > limit) {
          // Pairs compare by distance, then index: ties go to the lower UID.
          std::nth_element(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(limit),
                           candidates.end());
          candidates.resize(limit);
        }
        const std::size_t first = items.size();
        for (const auto& candidate : candidates) items.push_back(candidate.second + 1);
        std::sort(items.begin() + static_cast<std::ptrdiff_t>(first), items.end());
        counts[i] = static_cast<std::uint32_t>(items.size() - first);
      }
    });
    Concatenate(part_items, counts, neighbor_start, neighbor_uids);
  }

  // Empties the per-chunk lists and counts (keeping their memory) for a CSR builder.
  void ClearParts() {
    part_items.resize(pool->Parts());
    part_candidates.resize(pool->Parts());
    for (auto& items : part_items) items.clear();
    csr_counts.assign(count, 0);
  }

  // Joins per-chunk item lists (chunks in robot order) into one CSR with per-robot counts.
  void Concatenate(std::vector<std::vector<std::uint32_t>>& chunks, const std::vector<std::uint32_t>& counts,
                   std::vector<std::uint32_t>& start, std::vector<std::uint32_t>& items) const {
    start.assign(count + 1, 0);
    for (std::size_t i = 0; i < count; ++i) start[i + 1] = start[i] + counts[i];
    items.clear();
    items.reserve(start[count]);
    for (auto& chunk : chunks) items.insert(items.end(), chunk.begin(), chunk.end());
  }

  void Communicate() {
    ForRobots([&](std::size_t part, std::size_t begin, std::size_t end) {
      Senses& senses = *part_senses[part];
      for (std::size_t i = begin; i < end; ++i) {
        senses.Aim(i, false);
        outgoing[i] = controllers[i]->Communicate(senses);
        if (outgoing[i] && outgoing[i]->size > def.radio.max_bytes) {
          throw ControllerError(static_cast<Uid>(i + 1), round,
                                "broadcast of " + std::to_string(outgoing[i]->size) +
                                    " bytes exceeds radio.max_bytes = " + std::to_string(def.radio.max_bytes));
        }
      }
    });
    MergeReadings();
    messages.clear();
    std::fill(message_of.begin(), message_of.end(), -1);
    for (std::size_t i = 0; i < count; ++i) {
      states[i].message_bytes = 0;
      if (!outgoing[i] || RadioDead(i)) continue;  // a dead radio: the robot does not know; nothing goes on the air
      Message& message = *outgoing[i];
      message.sender = static_cast<Uid>(i + 1);
      message_of[i] = static_cast<std::int32_t>(messages.size());
      messages.push_back(message);
      states[i].message_bytes = message.size;
      bytes_sent[i] += message.size;
    }
    if (inbox_lists) BuildInboxes();
  }

  // Fills the CSR of delivered messages: within radio range (grid), not lost, to live radios.
  void BuildInboxes() {
    const double range = def.radio.range;
    if (range > 0.0) {
      message_x.clear();
      message_y.clear();
      for (const Message& m : messages) {
        message_x.push_back(xs[m.sender - 1]);
        message_y.push_back(ys[m.sender - 1]);
      }
      radio_grid.Build(message_x, message_y);
    }
    ClearParts();
    std::vector<std::uint32_t>& counts = csr_counts;
    ForRobots([&](std::size_t part, std::size_t begin, std::size_t end) {
      std::vector<std::uint32_t>& items = part_items[part];
      for (std::size_t i = begin; i < end; ++i) {
        const std::size_t first = items.size();
        auto deliver = [&](std::uint32_t k) {
          const std::size_t sender = messages[k].sender - 1;
          if (sender == i) return;
          if (range > 0.0) {
            const double dx = xs[sender] - xs[i];
            const double dy = ys[sender] - ys[i];
            if (dx * dx + dy * dy > range * range) return;
          }
          if (def.radio.loss > 0.0) {
            const std::uint64_t key =
                ReadingKey(def.seed, round, static_cast<std::uint32_t>(sender + 1), static_cast<std::uint32_t>(i + 1));
            if (UniformFromKey(StreamKey(key, KeyStream::RadioLoss)) < def.radio.loss) return;
          }
          items.push_back(k);
        };
        if (!RadioDead(i)) {
          if (range > 0.0) {
            radio_grid.ForEachNear(xs[i], ys[i], range, deliver);
          } else {
            for (std::uint32_t k = 0; k < messages.size(); ++k) deliver(k);
          }
        }
        // Message indices ascend with sender UID, so sorting them gives delivery in sender order.
        std::sort(items.begin() + static_cast<std::ptrdiff_t>(first), items.end());
        counts[i] = static_cast<std::uint32_t>(items.size() - first);
      }
    });
    Concatenate(part_items, counts, inbox_start, inbox_items);
  }

  void Decide() {
    const RobotDef& robot = def.robot;
    ForRobots([&](std::size_t part, std::size_t begin, std::size_t end) {
      Senses& senses = *part_senses[part];
      for (std::size_t i = begin; i < end; ++i) {
        senses.Aim(i, true);
        const Decision decision = controllers[i]->Decide(senses);
        const Command& wanted = decision.command;
        if (!std::isfinite(wanted.speed) || !std::isfinite(wanted.turn)) {
          std::ostringstream message;
          message << "command (speed " << wanted.speed << ", turn " << wanted.turn
                  << ") is not finite; controllers must return finite numbers";
          throw ControllerError(static_cast<Uid>(i + 1), round, message.str());
        }
        states[i].command.speed = std::clamp(wanted.speed, 0.0, robot.max_step);
        states[i].command.turn = std::clamp(wanted.turn, -robot.max_turn, robot.max_turn);
        states[i].status = decision.status;
      }
    });
    MergeReadings();
  }

  void Move() {
    for (std::size_t i = 0; i < count; ++i) actuated[i] = Actuate(i);
    room.Round(def.physics, actuated);
    for (std::size_t i = 0; i < count; ++i) {
      SetPose(i);
      // xs, ys still hold the round's start (Sense).
      const double moved = std::hypot(states[i].x - xs[i], states[i].y - ys[i]);
      path_length[i] += moved;
      // A jam: the motors drove forward, something touched the robot this round, and it moved under a tenth of the
      // step.
      const auto uid = static_cast<Uid>(i + 1);
      const bool touched = contacts.TouchingCount(uid) > 0 || last_touch[i] == round;
      if (actuated[i].speed > 0.0 && touched && moved < 0.1 * actuated[i].speed) contacts.Jam(uid);
    }
  }

  // The robot's state as its body holds it (floats, so not exactly the double pose asked for).
  void SetPose(std::size_t i) {
    const Pose pose = room.PoseOf(i);
    states[i].x = pose.x;
    states[i].y = pose.y;
    states[i].heading = WrapAngle(pose.heading);
  }

  // What the motors really do with the command: faults (bias, noise, stuck motors), then
  // the robot's limits again (a fast-biased motor cannot beat the hardware limit).
  Command Actuate(std::size_t i) const {
    const Command& asked = states[i].command;
    if (MotorStuck(i)) return {};
    const FaultDef& faults = def.faults;
    if (faults.speed_bias == 0.0 && faults.turn_bias == 0.0 && faults.speed_noise == 0.0 && faults.turn_noise == 0.0) {
      return asked;
    }
    double speed = asked.speed * speed_factor[i];
    double turn = asked.turn + turn_offset[i];
    const auto uid = static_cast<std::uint32_t>(i + 1);
    if (faults.speed_noise > 0.0) {
      speed *= 1.0 + faults.speed_noise *
                         NormalFromKey(StreamKey(ReadingKey(def.seed, round, uid, 0), KeyStream::SpeedNoise));
    }
    if (faults.turn_noise > 0.0) {
      turn += faults.turn_noise * NormalFromKey(StreamKey(ReadingKey(def.seed, round, uid, 0), KeyStream::TurnNoise));
    }
    return {std::clamp(speed, 0.0, def.robot.max_step), std::clamp(turn, -def.robot.max_turn, def.robot.max_turn)};
  }

  // ---- contacts (b2ContactListener); called inside physics.Step
  static bool Classify(std::uintptr_t tag_a, std::uintptr_t tag_b, ContactEvent& event) {
    const bool wall_a = (tag_a & kWallTag) != 0;
    const bool wall_b = (tag_b & kWallTag) != 0;
    if (wall_a && wall_b) return false;
    if (wall_a || wall_b) {
      event.kind = ContactKind::Wall;
      event.a = static_cast<Uid>(wall_a ? tag_b : tag_a);
      event.b = 0;
      event.wall = static_cast<WallSide>((wall_a ? tag_a : tag_b) & ~kWallTag);
      return true;
    }
    event.kind = ContactKind::Robot;
    event.a = static_cast<Uid>(std::min(tag_a, tag_b));
    event.b = static_cast<Uid>(std::max(tag_a, tag_b));
    return true;
  }

  void BeginContact(b2Contact* contact) override {
    ContactEvent event;
    if (!Classify(contact->GetFixtureA()->GetUserData().pointer, contact->GetFixtureB()->GetUserData().pointer,
                  event)) {
      return;
    }
    event.begin_round = round;
    // The manifold is fresh when Box2D reports a beginning contact: its point lies midway between the
    // two surfaces, its normal points from body A to body B. Velocities are those the bodies bring in.
    b2WorldManifold manifold;
    contact->GetWorldManifold(&manifold);
    const b2Vec2 point = manifold.points[0];
    event.x = point.x / kMetersPerUnit;
    event.y = point.y / kMetersPerUnit;
    const b2Vec2 closing =
        contact->GetFixtureA()->GetBody()->GetLinearVelocity() - contact->GetFixtureB()->GetBody()->GetLinearVelocity();
    event.approach_speed = b2Dot(closing, manifold.normal) / kMetersPerUnit;
    Touched(event);
    open_contacts[contact] = contacts.Begin(event);
  }

  void EndContact(b2Contact* contact) override {
    const auto it = open_contacts.find(contact);
    if (it == open_contacts.end()) return;
    contacts.End(it->second, round);
    Touched(contacts.Events()[it->second]);
    open_contacts.erase(it);
  }

  // Marks the robots of `event` as touched this round (a contact that begins and ends within one round counts).
  void Touched(const ContactEvent& event) {
    if (event.a >= 1 && event.a <= count) last_touch[event.a - 1] = round;
    if (event.kind == ContactKind::Robot && event.b >= 1 && event.b <= count) last_touch[event.b - 1] = round;
  }

  void PostSolve(b2Contact* contact, const b2ContactImpulse* impulse) override {
    const auto it = open_contacts.find(contact);
    if (it == open_contacts.end()) return;
    float total = 0.0F;
    for (int k = 0; k < impulse->count; ++k) total += impulse->normalImpulses[k];
    contacts.Impulse(it->second, total / kMetersPerUnit);  // mass 1, round = 1 s: impulse in room units / round
  }
};

World::World(const WorldDef& def, std::span<const Pose> poses, const ControllerFactory& factory)
    : m_impl(std::make_unique<Impl>()) {
  Validate(def);
  if (poses.empty()) throw DefinitionError("robots", "robots = 0 is out of range: a world needs at least one robot");
  if (poses.size() > 10'000'000) throw DefinitionError("robots", "robots must be at most 10000000");
  Impl& impl = *m_impl;
  impl.def = def;
  impl.CheckPoses(poses);
  impl.room.Box2d().SetContactListener(&impl);
  impl.room.Populate(def, poses);
  impl.count = poses.size();
  impl.states.resize(impl.count);
  // Small swarms are cheaper on one thread; the result is the same either way.
  constexpr std::size_t kRobotsPerThread = 64;
  const int threads = std::clamp(static_cast<int>(poses.size() / kRobotsPerThread), 1, def.threads);
  impl.pool = std::make_unique<detail::PhasePool>(threads);
  impl.part_taken.assign(impl.pool->Parts(), 0);
  impl.part_logs.resize(impl.pool->Parts());
  for (std::size_t part = 0; part < impl.pool->Parts(); ++part) {
    impl.part_senses.push_back(std::make_unique<Impl::Senses>(impl, impl.part_taken[part], impl.part_logs[part]));
  }
  // SnapKey repeats ReadingKey's chain; a change to one without the other must not go unseen.
  impl.snap_round = 1;
  impl.snap_key = Mix64(Mix64(def.seed ^ 0x5EB5E5B0B0B0ULL) ^ std::uint64_t{1});
  if (impl.SnapKey(2, 3) != ReadingKey(def.seed, 1, 2, 3))
    throw std::logic_error("World: SnapKey differs from ReadingKey");
  impl.snap_round = 0;
  impl.outgoing.resize(poses.size());
  impl.actuated.resize(impl.count);
  impl.sx.resize(impl.count);
  impl.sy.resize(impl.count);
  impl.full_scale = def.sensing.range > 0.0 ? def.sensing.range : std::sqrt(2.0) * def.room_size;
  impl.noise_free =
      def.sensing.sigma == 0.0 && (def.sensing.noise != NoiseKind::Outlier || def.sensing.outlier_fraction == 0.0);
  impl.neighbor_lists = def.sensing.range > 0.0 || def.sensing.max_neighbors > 0;
  impl.inbox_lists = def.radio.range > 0.0 || def.radio.loss > 0.0 || !def.faults.dead_radios.empty();
  impl.ApplyFaultLists();
  impl.xs.resize(impl.count);
  impl.ys.resize(impl.count);
  impl.message_of.assign(impl.count, -1);
  impl.bytes_sent.assign(impl.count, 0);
  impl.contacts.Reset(impl.count);
  impl.last_touch.assign(impl.count, -1);
  impl.path_length.assign(impl.count, 0.0);
  if (def.sensing.range > 0.0) impl.sense_grid.Reset(def.room_size, def.sensing.range);
  // Per-robot actuation biases, drawn once per robot from the seed.
  impl.speed_factor.assign(impl.count, 1.0);
  impl.turn_offset.assign(impl.count, 0.0);
  for (std::size_t i = 0; i < impl.count; ++i) {
    const std::uint64_t key = ReadingKey(def.seed, 0, static_cast<std::uint32_t>(i + 1), 0);
    if (def.faults.speed_bias > 0.0) {
      impl.speed_factor[i] =
          std::max(0.0, 1.0 + def.faults.speed_bias * NormalFromKey(StreamKey(key, KeyStream::SpeedBias)));
    }
    if (def.faults.turn_bias > 0.0)
      impl.turn_offset[i] = def.faults.turn_bias * NormalFromKey(StreamKey(key, KeyStream::TurnBias));
  }
  if (def.radio.range > 0.0) impl.radio_grid.Reset(def.room_size, def.radio.range);
  ControllerContext context;
  context.robot_count = static_cast<int>(impl.count);
  context.limits = {def.robot.diameter, def.robot.max_step, def.robot.max_turn};
  context.max_message_bytes = def.radio.max_bytes;
  for (std::size_t i = 0; i < impl.count; ++i) {
    RobotState& state = impl.states[i];
    state.uid = static_cast<Uid>(i + 1);
    // The poses are doubles but bodies are floats: report the position the body really holds.
    const Pose held = impl.room.PoseOf(i);
    state.x = held.x;
    state.y = held.y;
    state.heading = WrapAngle(poses[i].heading);
    context.uid = state.uid;
    impl.controllers.push_back(factory(context));
    if (!impl.controllers.back())
      throw DefinitionError("behavior.name", "the controller factory returned no controller");
    state.status = impl.controllers.back()->InitialStatus();
  }
}

World::~World() {
  if (m_impl) m_impl->room.Box2d().SetContactListener(nullptr);
}

void World::Step() {
  Impl& impl = *m_impl;
  ++impl.round;
  impl.reading_log.clear();
  impl.Sense();
  impl.Communicate();
  impl.Decide();
  impl.Move();
}

std::int64_t World::Round() const { return m_impl->round; }
const WorldDef& World::Def() const { return m_impl->def; }
std::span<const RobotState> World::Robots() const { return m_impl->states; }
std::span<const Message> World::LastMessages() const { return m_impl->messages; }
const ContactLog& World::Contacts() const { return m_impl->contacts; }
double World::PathLength(Uid uid) const {
  return uid >= 1 && uid <= m_impl->count ? m_impl->path_length[uid - 1] : 0.0;
}
std::uint64_t World::BytesSentBy(Uid uid) const {
  return uid >= 1 && uid <= m_impl->count ? m_impl->bytes_sent[uid - 1] : 0;
}
std::uint64_t World::BytesSent() const {
  std::uint64_t total = 0;
  for (const std::uint64_t bytes : m_impl->bytes_sent) total += bytes;
  return total;
}
std::vector<std::pair<std::string, std::int64_t>> World::CountersOf(Uid uid) const {
  if (uid < 1 || uid > m_impl->count) return {};
  return m_impl->controllers[uid - 1]->Counters();
}
std::uint64_t World::ReadingsTaken() const { return m_impl->readings_taken; }
void World::RecordReadings(bool on) {
  m_impl->record_readings = on;
  if (!on) m_impl->reading_log.clear();
}
std::span<const ReadingRecord> World::LastReadings() const { return m_impl->reading_log; }

std::uint64_t World::StateHash() const { return m_impl->room.StateHash(); }

double World::TrueDistance(Uid a, Uid b) const {
  const auto& states = m_impl->states;
  if (a < 1 || b < 1 || a > states.size() || b > states.size()) {
    throw std::out_of_range("World::TrueDistance: no robot with that UID");
  }
  return std::hypot(states[a - 1].x - states[b - 1].x, states[a - 1].y - states[b - 1].y);
}

}  // namespace bristle
