// SPDX-License-Identifier: MIT
// `circle`: equidistant circular travel around the potential field P (paper III.C, Fig. 3).
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bristle/api/controller.h"
#include "bristle/api/filters.h"
#include "bristle/api/params.h"

namespace bristle {

/// Which of Eqns (5)-(7) holds.
enum class BandZone : std::uint8_t {
  Inner,  ///< (5): d_iP < r - Delta/2
  Band,   ///< (6): inside the band
  Outer,  ///< (7): d_iP > r + Delta/2
};

/// Resolved settings of one circle robot.
struct CircleConfig {
  std::string beacon = "P";                  ///< the potential field's beacon name
  double radius = 3.0;                       ///< circle radius r (room units)
  double band = 1.0;                         ///< band width Delta (room units)
  double speed = 0.10;                       ///< forward distance (room units / round)
  double max_turn = 0.17453292519943295;     ///< hard turn (radians / round)
  double inner_turn = 0.0349;                ///< (5): slight right turn (radians / round)
  double outer_fraction = 0.5;               ///< (7): turn radius r * (f + (1 - f) k / (k + 2)) after k crossings
  int debounce_rounds = 1;                   ///< a zone counts once read this many rounds running (1 = at once)
  double approach_rate = 0.0;                ///< robust: (7) goes straight while d_iP falls this fast (units/round)
  int noise_rounds = 0;                      ///< robust: time constant of the own noise estimate (rounds; 0 = none)
  double approach_margin = 0.0;              ///< robust: the approach drop clears this many sigmas (0 = one round)
  double edge_margin = 0.0;                  ///< robust: hysteresis at the band edges (estimated sigmas; 0 = none)
  bool hold_entry_turn = false;              ///< robust: an entry turn due in a stand is made in the next drive
  int graze_rounds = 0;                      ///< robust: an excursion this short (rounds) gets a gentler entry turn
  int settle_rounds = 20;                    ///< part 2 starts after all n report in band this many rounds running
  int probe_rounds = 5;                      ///< the probing robot stands this many rounds to tell front from back
  double probe_min_change = 0.1;             ///< the neighbours' distance changes must differ by this (room units)
  bool sanity_check = false;                 ///< robust: drop inconsistent neighbour links and redo
  int geometry_rounds = 0;                   ///< robust: redo links contradicted this many rounds running (0 = off)
  FilterConfig filter;                       ///< filter on d_iP before the band rules (kind None = the paper)
  std::size_t list_entries = 4;              ///< nearest robots listed in each part-2 broadcast
  std::size_t max_bytes = kMaxPayloadBytes;  ///< radio cap (bytes)
};

/// One robot's part-1 band rules and part-2 neighbour, front/back and spacing logic.
class CircleController final : public Controller {
 public:
  /// Robot `self` of `n` with settings `config` (throws std::length_error if the radio cap cannot hold a message).
  CircleController(Uid self, int n, const CircleConfig& config);
  /// Part 1: [kind, flags]; part 2 adds links and the nearest-robot list (6 + 4 * entries bytes).
  std::optional<Message> Communicate(const Perception& perception) override;
  /// Band rules, part-2 bookkeeping and spacing.
  Decision Decide(const Perception& perception) override;
  /// "crossings" (6)->(7), "redos" of neighbour links, "probes".
  std::vector<std::pair<std::string, std::int64_t>> Counters() const override;
  /// Bytes kept between rounds: the object plus its containers' contents.
  std::optional<std::size_t> StateBytes() const override;

  /// The zone in force (after debouncing).
  BandZone Zone() const { return m_zone; }
  /// Crossings from (6) to (7) so far.
  std::int64_t Crossings() const { return m_crossings; }
  /// True once part 2 has begun.
  bool InPartTwo() const { return m_partTwo; }
  /// Current circle neighbours (0 = none); when Aware(), first is front and second is back.
  std::pair<Uid, Uid> Links() const { return {m_linkA, m_linkB}; }
  /// True when this robot knows which neighbour is in front.
  bool Aware() const { return m_aware; }
  /// True while both neighbours list this robot back.
  bool Consistent() const { return m_consistent; }
  /// True while this robot stands to tell front from back.
  bool Probing() const { return m_probeLeft > 0; }
  /// The part-1 command for a reading (advances the band memory); exposed for tests.
  Command BandCommand(std::optional<double> toP);
  /// The robot's own estimate of the noise on d_iP (room units; 0 until three readings in a row).
  double NoiseEstimate() const { return m_noiseSigma; }

 private:
  // One neighbour's message of this round. Flat and fixed-size: the inbox digest is rebuilt every
  // round, and a map per robot per round was most of circle's cost at n = 1,000.
  struct Heard {
    static constexpr std::size_t kMaxListed = 16;  // a 64-byte payload holds at most 14 entries
    Uid sender = 0;
    std::uint8_t flags = 0;
    std::uint8_t listed = 0;  // entries of the sender's list, at HeardList's pool[first, first + listed)
    Uid linkA = 0;
    Uid linkB = 0;
    std::uint32_t first = 0;
  };
  // This round's messages by sender (ascending), as one list per thread reused between rounds.
  // An entry is 20 bytes and the lists of part-2 messages sit in one pool: with each entry
  // holding its own 16-slot list (280 bytes), writing 999 of them per robot per round at
  // n = 1,000 was most of the circle's round.
  class HeardList {
   public:
    void Clear() {
      m_items.clear();
      m_pool.clear();
      m_ordered = true;
    }
    /// A new entry for `sender` with `flags` (its list empty).
    Heard& Add(Uid sender, std::uint8_t flags) {
      // Inboxes come in ascending sender order, one message each: then Finish has nothing to do.
      m_ordered = m_ordered && (m_items.empty() || m_items.back().sender < sender);
      return m_items.emplace_back(Heard{sender, flags, 0, 0, 0, static_cast<std::uint32_t>(m_pool.size())});
    }
    /// Adds (uid, distance) to the last entry's list; a repeated uid takes the later distance.
    void List(Uid uid, double distance);
    void DropLast() {
      m_pool.resize(m_items.back().first);
      m_items.pop_back();
    }
    /// Sorts by sender, a later message from the same sender replacing an earlier one.
    void Finish();
    /// The message of `uid` this round, or null.
    const Heard* Find(Uid uid) const;
    /// The distance (room units) `entry`'s sender listed to `uid`, or null when not listed.
    const double* Listed(const Heard& entry, Uid uid) const;
    std::size_t size() const { return m_items.size(); }
    std::vector<Heard>::const_iterator begin() const { return m_items.begin(); }
    std::vector<Heard>::const_iterator end() const { return m_items.end(); }

   private:
    std::vector<Heard> m_items;
    std::vector<std::pair<Uid, double>> m_pool;
    bool m_ordered = true;  // senders strictly ascending so far
  };
  void DropLinks();
  // This round's circle messages, by sender, into `heard`.
  void ReadInbox(const Perception& perception, HeardList& heard) const;
  // Part 2 begins once all robots report in band for settle_rounds rounds, or any says it began.
  void WatchPartTwoStart(const HeardList& heard);
  // Part 2: finds links, or checks them (sanity and geometry) and redoes them when they fail.
  void CheckLinks(const Perception& perception, const HeardList& heard);
  // Part 2: orientation from a neighbour's ripple, or the start of this robot's probe.
  void StartOrientation(const Perception& perception, const HeardList& heard);
  // The robot stands this round instead of driving `band`: keeps an entry turn for the next round
  // (robust hold_entry_turn) and takes `band`'s turn out of the turning done outside the band.
  void StandInstead(const Command& band);
  // Memory rule 1's entry turn (radians / round), `direction` +1 from the inner zone, -1 from the outer.
  double EntryTurn(double direction) const;
  // BandCommand's stages, in the order it runs them on a reading `toP` of d_iP (room units).
  // Updates the own noise estimate from the second difference of the last three readings.
  void UpdateNoiseEstimate(double toP);
  // The zone `toP` reads, with the edges moved by the hysteresis of the zone in force (`sigma`: estimated noise).
  BandZone RawZone(double toP, double sigma) const;
  // Makes `raw` the zone in force once debounced, remembers the zone before and counts (6)->(7) crossings.
  void Debounce(BandZone raw);
  // Rounds (1 .. kRecent) over which the straight approach measures d_iP's drop at noise `sigma`.
  std::size_t ApproachWindow(double sigma) const;
  // d_iP's drop over `window` rounds up to `toP` (room units), or none while too few readings are kept.
  std::optional<double> ApproachDrop(double toP, std::size_t window) const;
  // Keeps `toP` as the last reading and in the recent-readings ring.
  void RememberReading(double toP);
  // The turn (radians / round) of Eqns (5)-(7) for the zone in force, with the memory rules.
  double ZoneTurn(std::optional<double> drop, std::size_t window);
  // (6) and memory rule 1 (radians / round); marks whether the turn is an entry turn.
  double BandTurn();
  // (7) with memory rule 2, or straight (robust) while the approach `drop` over `window` rounds is fast enough.
  double OuterTurn(std::optional<double> drop, std::size_t window) const;
  // Adds `turn` to the excursion out of the band, or resets it in the band.
  void TrackExcursion(double turn);
  void Discover(const Perception& perception, const HeardList& heard);
  // True when this round's readings or the neighbours' lists contradict the current links.
  bool LinksContradicted(const Perception& perception, const HeardList& heard) const;
  std::vector<std::pair<double, Uid>> m_readings;  // scratch for Discover
  Uid m_self;
  int m_n;
  CircleConfig m_config;
  ScalarFilter m_beaconFilter;  // filter on d_iP
  // Part 1.
  BandZone m_zone = BandZone::Outer;
  BandZone m_previous = BandZone::Outer;
  bool m_haveZone = false;
  BandZone m_candidate = BandZone::Outer;
  int m_candidateRounds = 0;
  std::int64_t m_crossings = 0;
  std::optional<double> m_lastToP;
  // The last readings of d_iP, newest at m_recent[(m_recentHead - 1) mod size]: the noise estimate's
  // second differences and the approach test's multi-round drop.
  static constexpr std::size_t kRecent = 16;
  std::array<double, kRecent> m_recent{};
  std::size_t m_recentHead = 0;
  std::size_t m_recentCount = 0;
  double m_meanAbsSecond = 0.0;  // running mean of |d(t) - 2 d(t-1) + d(t-2)|
  std::int64_t m_secondSamples = 0;
  double m_noiseSigma = 0.0;
  bool m_entryTurn = false;         // the last band command carries a memory-rule-1 entry turn
  double m_pendingEntryTurn = 0.0;  // robust: an entry turn swallowed by a stand, made next round (0 = none)
  double m_outsideTurn = 0.0;       // turning made since the robot last was in the band (radians)
  int m_outsideRounds = 0;          // rounds since the robot last was in the band
  // Part 2.
  bool m_partTwo = false;
  int m_allInBandRounds = 0;
  Uid m_linkA = 0;
  Uid m_linkB = 0;
  bool m_consistent = false;
  bool m_aware = false;
  int m_probeLeft = 0;
  int m_linkAge = 0;
  int m_geometryConflict = 0;  // rounds running the geometry has contradicted the links
  bool m_ripplePending = false;
  Command m_lastCommand;
  double m_probeStartA = 0.0;
  double m_probeStartB = 0.0;
  std::int64_t m_redos = 0;
  std::int64_t m_probes = 0;
};

/// Parameters of `circle`.
std::vector<ParamSpec> CircleParams();

/// Settings for one robot from resolved `params` and the robot's `context`.
CircleConfig MakeCircleConfig(const ControllerContext& context, const Params& params);

}  // namespace bristle
