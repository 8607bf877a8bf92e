// SPDX-License-Identifier: MIT
// `com_rendezvous`: center-of-mass rendezvous (paper III.D, Fig. 4).
#pragma once

#include <map>
#include <memory>
#include <vector>

#include "bristle/api/controller.h"
#include "bristle/api/filters.h"
#include "bristle/api/params.h"
#include "bristle/behaviors/seeker.h"

namespace bristle {

/// Resolved settings of one com_rendezvous robot.
struct ComRendezvousConfig {
  double stop_mean_distance = 1.12;  ///< the leader stops when D_L / (n - 1) is below this (room units)
  double restart_factor = 1.0;       ///< stopped robots restart when D_L / (n - 1) exceeds restart_factor * stop_mean_distance
  double touch_gap = 0.02;           ///< touching = centre distance below diameter + touch_gap (room units)
  double touch_goal_factor = 0.0;    ///< robust: a touch counts only while D_i / (n - 1) < factor * stop_mean_distance; 0 = always
  bool single_nucleus = false;       ///< robust: the leader rule applies only while no robot is stopped
  int touch_window = 1;              ///< robust: the touch test uses the median of this many rounds' readings of that robot (rounds; 1 = this round's reading)
  double diameter = 0.25;            ///< body diameter (room units)
  std::size_t max_bytes = kMaxPayloadBytes;  ///< radio cap (bytes)
  SeekerConfig seeker;               ///< the turn-until-minimum search on D_i
};

/// Searches on D_i = sum of distances (8); the lowest broadcast D_i is the round's leader.
class ComRendezvousController final : public Controller {
 public:
  /// Robot `self` of `n` with settings `config`.
  ComRendezvousController(Uid self, int n, const ComRendezvousConfig& config);
  /// Six bytes: [kind, stopped flag, D_i as float32] from this round's readings.
  std::optional<Message> Communicate(const Perception& perception) override;
  /// Elects the leader from the inbox, then stops, restarts or searches.
  Decision Decide(const Perception& perception) override;
  /// "restarts" (search restarts) and "resumes" (stopped robots that restarted).
  std::vector<std::pair<std::string, std::int64_t>> Counters() const override;
  /// Bytes kept between rounds: the object plus its touch windows and dropped windows' UIDs (bytes; the round's
  /// readings are scratch).
  std::optional<std::size_t> StateBytes() const override;
  /// True while this robot stands stopped.
  bool Stopped() const { return m_stopped; }
  /// The leader this robot elected in its last Decide (0 before the first).
  Uid ElectedLeader() const { return m_leader; }
  /// The search state machine (for tests).
  const DerivativeSeeker& Seeker() const { return m_seeker; }

 private:
  std::optional<double> SumOfDistances(const Perception& perception);
  void ReadRound(const Perception& perception);  // every neighbour's reading and UID, in one batch each
  Uid m_self;
  int m_n;
  ComRendezvousConfig m_config;
  DerivativeSeeker m_seeker;
  bool m_stopped = false;
  Uid m_leader = 0;
  // Touch windows: the last touch_window readings of each robot read so far. Every reading is
  // fed each round but a median is only taken for the few robots the touch test asks about
  // (the median of a window changes nothing else). Keys ascend, so the round's neighbour list
  // (ascending UIDs) walks them with a cursor. The ring is touch_window planes of
  // m_touchCapacity readings, reading k of slot s at [k * m_touchCapacity + s]: robots read every
  // round share a head, so a round's readings of all of them are written side by side.
  // Far readings (at least FarDistance(), twice the touch distance) all decide the touch test
  // alike (see Touching), so once a window holds nothing else it is no longer written, and when
  // the planes are full such a window of a robot not read this round is dropped (DropFarWindows)
  // and rebuilt full of far readings if the robot is read again.
  struct TouchSlot {
    std::uint8_t head = 0;     // plane the next reading goes to
    std::uint8_t filled = 0;   // consecutive readings held (<= touch_window)
    std::uint8_t far_run = 0;  // consecutive far readings at the end (saturates at touch_window)
  };
  std::size_t TouchSlotOf(Uid other) const;  // index in m_touchKeys, or m_touchKeys.size()
  bool Touching(const Perception& perception, Uid other, double touch) const;  // the "directly next to" test
  void FeedTouch(Uid other, double reading);  // NaN: a missing reading (empties the window)
  // One reading into one window: `column` is the slot's reading in plane 0, planes `stride` apart.
  static void FeedWindow(TouchSlot& entry, double* column, std::size_t stride, std::uint8_t window, double far,
                         double reading);
  void FeedTouches();  // this round's m_roundReadings into the windows
  double FarDistance() const { return 2.0 * (m_config.diameter + m_config.touch_gap); }  // room units
  std::size_t InsertTouchSlot(Uid other, bool far);  // a new window (empty, or full of far readings); its slot
  void DropFarWindows();                             // windows of far readings of robots not read this round

  std::vector<Uid> m_touchKeys;             // ascending UIDs that have a window
  std::vector<TouchSlot> m_touchSlots;      // per key
  std::vector<double> m_touchRing;          // touch_window planes of m_touchCapacity readings
  std::size_t m_touchCapacity = 0;          // slots per plane (>= m_touchKeys.size(), at most n - 1)
  std::size_t m_touchCursor = 0;            // slot after the last one fed
  std::vector<Uid> m_farDropped;            // ascending UIDs whose window of far readings was dropped
  std::vector<Uid> m_stoppedOthers;         // this round's stopped senders (buffer kept across rounds)
  std::optional<double> m_sentSum;  // D_i as broadcast this round (the same value the others use)
  // Robust: this round's readings of every neighbour (by neighbour index), taken in Communicate
  // and fed to the touch windows in Decide. A sensor is read once a round, and a second read in
  // the same round returns the same value, so this halves the readings without changing one.
  // Scratch, not state: StateBytes leaves it out.
  std::vector<double> m_roundReadings;  // NaN: not read (a dropout)
  std::vector<Uid> m_roundUids;         // the neighbours' UIDs, by neighbour index
  std::int64_t m_readingsRound = -1;  // Perception::Round() of m_roundReadings (-1: none)
  std::int64_t m_resumes = 0;
};

/// Parameters of `com_rendezvous`.
std::vector<ParamSpec> ComRendezvousParams();

/// Settings for one robot from resolved `params` and the robot's `context`.
ComRendezvousConfig MakeComRendezvousConfig(const ControllerContext& context, const Params& params);

}  // namespace bristle
