// SPDX-License-Identifier: MIT
#include "bristle/behaviors/circle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "bristle/behaviors/wire.h"

namespace bristle {
namespace {
// Flag bits of a circle message.
constexpr std::uint8_t kInBand = 1U << 0;
constexpr std::uint8_t kPartTwo = 1U << 1;
constexpr std::uint8_t kHasLinks = 1U << 2;
constexpr std::uint8_t kConsistent = 1U << 3;
constexpr std::uint8_t kAware = 1U << 4;
constexpr std::uint8_t kProbing = 1U << 5;
constexpr std::uint8_t kRipplePending = 1U << 6;  // a neighbour is aware: orientation will ripple in
constexpr std::size_t kHeaderBytes = 6;           // kind, flags, two uint16 links
constexpr std::size_t kEntryBytes = 4;            // uint16 UID, uint16 quantized distance
// Rounds new links are left alone before the sanity check judges them: the neighbours
// answer with their own links one round later.
constexpr int kLinkGraceRounds = 2;
}  // namespace

CircleController::CircleController(Uid self, int n, const CircleConfig& config)
    : m_self(self), m_n(n), m_config(config), m_beaconFilter(config.filter) {
  if (m_config.max_bytes < kHeaderBytes + 2 * kEntryBytes) {
    throw std::length_error("circle: part 2 needs at least " + std::to_string(kHeaderBytes + 2 * kEntryBytes) +
                            " radio bytes (links and two nearest robots); the cap is " +
                            std::to_string(m_config.max_bytes));
  }
  m_config.list_entries =
      std::clamp<std::size_t>(m_config.list_entries, 2, (m_config.max_bytes - kHeaderBytes) / kEntryBytes);
  m_lastCommand = {m_config.speed, 0.0};
}

Command CircleController::BandCommand(std::optional<double> toP) {
  if (!toP) {
    // No reading of P this round: keep the last command and forget the derivative.
    m_lastToP.reset();
    m_recentCount = 0;
    return m_lastCommand;
  }
  UpdateNoiseEstimate(*toP);
  const double sigma = m_config.noise_rounds > 0 ? m_noiseSigma : 0.0;
  Debounce(RawZone(*toP, sigma));
  const std::size_t window = ApproachWindow(sigma);
  const std::optional<double> drop = ApproachDrop(*toP, window);
  RememberReading(*toP);
  const Command command{m_config.speed, ZoneTurn(drop, window)};
  TrackExcursion(command.turn);
  m_pendingEntryTurn = 0.0;  // made now, or (Decide) held again when the robot stands this round
  m_lastCommand = command;
  return command;
}

void CircleController::UpdateNoiseEstimate(double toP) {
  // The robot's own noise estimate: along any arc the robot drives, d_iP bends slowly (a hard turn
  // changes its rate by at most speed * sin(max_turn) once), so the second difference of successive
  // readings is almost all noise, with E|e| = sigma * sqrt(6) * sqrt(2 / pi) for Gaussian readings.
  if (m_recentCount < 2) return;
  const double last = m_recent[(m_recentHead + kRecent - 1) % kRecent];
  const double before = m_recent[(m_recentHead + kRecent - 2) % kRecent];
  const double second = std::abs(toP - 2.0 * last + before);
  ++m_secondSamples;
  // A plain mean at first, then a running mean over about noise_rounds rounds.
  const double weight = std::max(1.0 / static_cast<double>(m_secondSamples),
                                 m_config.noise_rounds > 0 ? 1.0 / m_config.noise_rounds : 0.0);
  m_meanAbsSecond += weight * (second - m_meanAbsSecond);
  m_noiseSigma = m_meanAbsSecond / (std::sqrt(6.0) * std::sqrt(2.0 / std::numbers::pi));
}

BandZone CircleController::RawZone(double toP, double sigma) const {
  const double half = 0.5 * m_config.band;
  // Hysteresis (robust, edge_margin estimated sigmas): leaving the zone in force takes a reading
  // that far past its edge, so readings scattered around an edge do not flip the zone.
  const double margin = m_config.edge_margin * sigma;
  double low = m_config.radius - half;
  double high = m_config.radius + half;
  if (m_haveZone) {
    if (m_zone == BandZone::Band) {
      low -= margin;
      high += margin;
    } else if (m_zone == BandZone::Outer) {
      high -= margin;
    } else {
      low += margin;
    }
  }
  return toP < low ? BandZone::Inner : toP > high ? BandZone::Outer : BandZone::Band;
}

void CircleController::Debounce(BandZone raw) {
  const BandZone before = m_zone;
  if (!m_haveZone) {
    m_haveZone = true;
    m_zone = raw;
    m_previous = raw;
  } else if (raw == m_zone) {
    m_candidateRounds = 0;
  } else {
    // Debouncing: a zone change counts only when read debounce_rounds rounds running, so a
    // noisy flicker across a band edge does not trigger the hard-turn memory rule.
    if (raw != m_candidate) m_candidateRounds = 0;
    m_candidate = raw;
    if (++m_candidateRounds >= m_config.debounce_rounds) {
      m_zone = raw;
      m_candidateRounds = 0;
    }
  }
  m_previous = before;
  if (m_previous == BandZone::Band && m_zone == BandZone::Outer) ++m_crossings;
}

std::size_t CircleController::ApproachWindow(double sigma) const {
  // The approach test's drop: over one round, or (robust approach_margin) over as many rounds as
  // it takes for approach_rate per round to stand approach_margin noise sigmas above the noise
  // of a difference of two readings (sqrt(2) sigma).
  std::size_t window = 1;
  if (m_config.approach_margin > 0.0 && m_config.approach_rate > 0.0) {
    const double rounds = std::ceil(m_config.approach_margin * std::sqrt(2.0) * sigma / m_config.approach_rate);
    window = static_cast<std::size_t>(std::clamp(rounds, 1.0, static_cast<double>(kRecent)));
  }
  return window;
}

std::optional<double> CircleController::ApproachDrop(double toP, std::size_t window) const {
  if (window == 1) {
    if (!m_lastToP) return std::nullopt;
    const double derivative = toP - *m_lastToP;
    return -derivative;
  }
  if (m_recentCount < window) return std::nullopt;
  return m_recent[(m_recentHead + kRecent - window) % kRecent] - toP;
}

void CircleController::RememberReading(double toP) {
  m_lastToP = toP;
  m_recent[m_recentHead] = toP;
  m_recentHead = (m_recentHead + 1) % kRecent;
  m_recentCount = std::min(m_recentCount + 1, kRecent);
}

double CircleController::ZoneTurn(std::optional<double> drop, std::size_t window) {
  switch (m_zone) {
    case BandZone::Band:
      return BandTurn();
    case BandZone::Inner:
      return -m_config.inner_turn;  // (5): slightly right, outwards for counterclockwise travel
    case BandZone::Outer:
      return OuterTurn(drop, window);
  }
  return 0.0;
}

double CircleController::BandTurn() {
  m_entryTurn = m_previous != BandZone::Band || (m_config.hold_entry_turn && m_pendingEntryTurn != 0.0);
  // Memory rule 1: on entering the band, turn hard against the turn that brought the robot in.
  if (m_previous == BandZone::Inner) return EntryTurn(1.0);
  if (m_previous == BandZone::Outer) return EntryTurn(-1.0);
  if (m_config.hold_entry_turn && m_pendingEntryTurn != 0.0) {
    return m_pendingEntryTurn;  // robust: the entry turn a stand swallowed, made now
  }
  return m_config.speed / m_config.radius;  // (6): the circle's own turn radius
}

double CircleController::OuterTurn(std::optional<double> drop, std::size_t window) const {
  if (m_config.approach_rate > 0.0 && drop && *drop >= m_config.approach_rate * static_cast<double>(window)) {
    return 0.0;  // robust: already closing in on P, go straight instead of looping
  }
  // (7) with memory rule 2: a tighter left turn for the first crossings, easing towards r.
  const double k = static_cast<double>(m_crossings);
  const double fraction = m_config.outer_fraction + (1.0 - m_config.outer_fraction) * k / (k + 2.0);
  return std::min(m_config.max_turn, m_config.speed / (fraction * m_config.radius));
}

void CircleController::TrackExcursion(double turn) {
  if (m_zone != BandZone::Band) {
    m_entryTurn = false;
    m_outsideTurn += turn;  // taken back in StandInstead when the robot stands this round
    ++m_outsideRounds;
  } else {
    m_outsideTurn = 0.0;
    m_outsideRounds = 0;
  }
}

std::optional<Message> CircleController::Communicate(const Perception& perception) {
  std::uint8_t flags = 0;
  if (m_haveZone && m_zone == BandZone::Band) flags |= kInBand;
  if (m_partTwo) flags |= kPartTwo;
  if (m_linkA != 0 && m_linkB != 0) flags |= kHasLinks;
  if (m_consistent) flags |= kConsistent;
  if (m_aware) flags |= kAware;
  if (m_probeLeft > 0) flags |= kProbing;
  if (m_ripplePending) flags |= kRipplePending;
  PayloadWriter writer(WireKind::Circle, m_config.max_bytes);
  if (!m_partTwo) {
    writer.Put(flags);
    return writer.Finish();
  }
  // Part 2: links and the nearest robots with their distances (this round's readings), so
  // that a neighbour can find its second neighbour by comparing lists.
  std::vector<std::pair<double, Uid>> readings;
  for (std::size_t i = 0; i < perception.NeighborCount(); ++i) {
    const Uid other = perception.NeighborAt(i);
    if (const auto d = perception.Distance(other)) readings.emplace_back(*d, other);
  }
  std::sort(readings.begin(), readings.end());
  writer.Put(flags);
  writer.Put(static_cast<std::uint16_t>(m_linkA));
  writer.Put(static_cast<std::uint16_t>(m_linkB));
  const std::size_t count = std::min(readings.size(), m_config.list_entries);
  for (std::size_t i = 0; i < count; ++i) {
    writer.Put(static_cast<std::uint16_t>(readings[i].second));
    writer.Put(QuantizeDistance(readings[i].first));
  }
  return writer.Finish();
}

double CircleController::EntryTurn(double direction) const {
  // Memory rule 1 turns hard against the turn that brought the robot in. Robust graze_rounds: after
  // an excursion of only a few rounds, no harder than the turning the robot did outside, so a robot
  // that grazed an edge on noise (and turned a degree or two) is not kicked 10 degrees across the band.
  if (m_config.graze_rounds == 0 || m_outsideRounds > m_config.graze_rounds) return direction * m_config.max_turn;
  return direction * std::min(m_config.max_turn, std::max(0.0, -direction * m_outsideTurn));
}

void CircleController::StandInstead(const Command& band) {
  // The robot stands this round, so the turn in `band` is not made: a memory-rule-1 turn would be
  // lost with the stop, and a turn outside the band must not count as turning done there.
  if (m_config.hold_entry_turn && m_entryTurn) m_pendingEntryTurn = band.turn;
  if (m_zone != BandZone::Band) m_outsideTurn -= band.turn;
}

void CircleController::DropLinks() {
  m_geometryConflict = 0;
  m_linkA = 0;
  m_linkB = 0;
  m_consistent = false;
  m_aware = false;
  m_probeLeft = 0;
  m_linkAge = 0;
}

const double* CircleController::HeardList::Listed(const Heard& entry, Uid uid) const {
  for (std::size_t i = entry.first; i < entry.first + entry.listed; ++i) {
    if (m_pool[i].first == uid) return &m_pool[i].second;
  }
  return nullptr;
}

void CircleController::HeardList::List(Uid uid, double distance) {
  Heard& entry = m_items.back();
  for (std::size_t i = entry.first; i < entry.first + entry.listed; ++i) {
    if (m_pool[i].first == uid) {
      m_pool[i].second = distance;  // a repeated entry: the later one counts
      return;
    }
  }
  if (entry.listed < Heard::kMaxListed) {
    m_pool.emplace_back(uid, distance);
    ++entry.listed;
  }
}

void CircleController::HeardList::Finish() {
  if (m_ordered) return;  // no sender out of order or repeated: already sorted and unique
  // The stable sort keeps a duplicate's arrival order.
  const auto by_sender = [](const Heard& a, const Heard& b) { return a.sender < b.sender; };
  if (!std::is_sorted(m_items.begin(), m_items.end(), by_sender))
    std::stable_sort(m_items.begin(), m_items.end(), by_sender);
  auto last = std::unique(m_items.rbegin(), m_items.rend(),
                          [](const Heard& a, const Heard& b) { return a.sender == b.sender; });
  m_items.erase(m_items.begin(), last.base());
}

const CircleController::Heard* CircleController::HeardList::Find(Uid uid) const {
  const auto it = std::lower_bound(m_items.begin(), m_items.end(), uid,
                                   [](const Heard& entry, Uid key) { return entry.sender < key; });
  return it != m_items.end() && it->sender == uid ? &*it : nullptr;
}

void CircleController::Discover(const Perception& perception, const HeardList& heard) {
  std::vector<std::pair<double, Uid>>& readings = m_readings;
  readings.clear();
  for (std::size_t i = 0; i < perception.NeighborCount(); ++i) {
    const Uid other = perception.NeighborAt(i);
    if (const auto d = perception.Distance(other)) readings.emplace_back(*d, other);
  }
  if (readings.size() < 2) return;
  std::sort(readings.begin(), readings.end());
  // The nearest robot must be a neighbour on the circle.
  const Uid nearest = readings.front().second;
  const Heard* list = heard.Find(nearest);
  if (list == nullptr || (list->flags & kPartTwo) == 0) return;  // its list has not arrived yet
  // The other neighbour lies on this robot's far side from the nearest one: the closest
  // robot that is farther from the nearest robot than from this one. A robot missing from
  // the nearest robot's list is farther from it than everything listed.
  Uid second = 0;
  for (std::size_t i = 1; i < readings.size(); ++i) {
    const Uid candidate = readings[i].second;
    const double* entry = heard.Listed(*list, candidate);
    const double fromNearest = entry == nullptr ? std::numeric_limits<double>::infinity() : *entry;
    if (fromNearest > readings[i].first) {
      second = candidate;
      break;
    }
  }
  if (second == 0) return;
  m_linkA = nearest;
  m_linkB = second;
  m_consistent = !m_config.sanity_check;  // without the check, links are trusted as found
  m_aware = false;
  m_linkAge = 0;
}

bool CircleController::LinksContradicted(const Perception& perception, const HeardList& heard) const {
  // (1) The nearest robot must be a neighbour on the circle.
  std::optional<std::pair<double, Uid>> nearest;
  for (std::size_t i = 0; i < perception.NeighborCount(); ++i) {
    const Uid other = perception.NeighborAt(i);
    const auto d = perception.Distance(other);
    if (d && (!nearest || *d < nearest->first)) nearest = std::make_pair(*d, other);
  }
  if (nearest && nearest->second != m_linkA && nearest->second != m_linkB) return true;
  // (2) The two neighbours lie on opposite sides: the farther one must be farther from the
  // nearer one than from this robot (Discover's own rule), read from either one's list.
  const auto da = perception.Distance(m_linkA);
  const auto db = perception.Distance(m_linkB);
  if (!da || !db) return false;
  const bool aNearer = *da <= *db;
  const Uid nearer = aNearer ? m_linkA : m_linkB;
  const Uid farther = aNearer ? m_linkB : m_linkA;
  const double toFarther = aNearer ? *db : *da;
  for (const auto& [owner, listed] : {std::make_pair(nearer, farther), std::make_pair(farther, nearer)}) {
    const Heard* message = heard.Find(owner);
    if (message == nullptr) continue;
    const double* entry = heard.Listed(*message, listed);
    if (entry != nullptr && *entry < toFarther) return true;
  }
  return false;
}

void CircleController::ReadInbox(const Perception& perception, HeardList& heard) const {
  heard.Clear();
  const InboxView inbox = perception.Inbox();
  for (std::size_t i = 0; i < inbox.size(); ++i) {
    const Message& message = inbox[i];
    // [kind, flags] read in place (n messages per robot per round; a shorter or foreign payload
    // is skipped, as PayloadReader would find it invalid); a part-2 list through the reader.
    if (message.size < 2 || message.payload[0] != static_cast<std::uint8_t>(WireKind::Circle) ||
        message.sender == m_self) {
      continue;
    }
    const std::uint8_t flags = message.payload[1];
    Heard& entry = heard.Add(message.sender, flags);
    if ((flags & kPartTwo) != 0) {
      PayloadReader reader(message, WireKind::Circle);
      reader.Get<std::uint8_t>();  // the flags, read above
      const auto a = reader.Get<std::uint16_t>();
      const auto b = reader.Get<std::uint16_t>();
      if (!a || !b) {
        heard.DropLast();  // a truncated list counts as unheard
        continue;
      }
      entry.linkA = *a;
      entry.linkB = *b;
      while (true) {
        const auto uid = reader.Get<std::uint16_t>();
        const auto quanta = reader.Get<std::uint16_t>();
        if (!uid || !quanta) break;
        heard.List(*uid, DequantizeDistance(*quanta));
      }
    }
  }
  heard.Finish();
}

void CircleController::WatchPartTwoStart(const HeardList& heard) {
  // Part 2 starts when every robot has reported being in the band for settle_rounds rounds
  // running (or when any robot says it has started, so late listeners follow).
  const bool wasInBand = m_haveZone && m_zone == BandZone::Band;
  if (!m_partTwo) {
    bool all = wasInBand && heard.size() + 1 >= static_cast<std::size_t>(m_n);
    for (const Heard& entry : heard) {
      all = all && (entry.flags & kInBand) != 0;
      if ((entry.flags & kPartTwo) != 0) m_partTwo = true;
    }
    m_allInBandRounds = all ? m_allInBandRounds + 1 : 0;
    if (m_allInBandRounds >= m_config.settle_rounds) m_partTwo = true;
  }
}

void CircleController::CheckLinks(const Perception& perception, const HeardList& heard) {
  if (m_linkA == 0 || m_linkB == 0) {
    Discover(perception, heard);
  } else {
    ++m_linkAge;
    const Heard* a = heard.Find(m_linkA);
    const Heard* b = heard.Find(m_linkB);
    if (m_config.sanity_check && m_linkAge >= kLinkGraceRounds && a != nullptr && b != nullptr) {
      const Heard& ha = *a;
      const Heard& hb = *b;
      const bool answered = (ha.flags & kHasLinks) != 0 && (hb.flags & kHasLinks) != 0;
      const bool mutual = (ha.linkA == m_self || ha.linkB == m_self) && (hb.linkA == m_self || hb.linkB == m_self);
      // With orientation known on both sides, my front must see me as its back and vice versa.
      bool oriented = true;
      if (m_aware && (ha.flags & kAware) != 0) oriented = oriented && ha.linkB == m_self;
      if (m_aware && (hb.flags & kAware) != 0) oriented = oriented && hb.linkA == m_self;
      if (answered && (!mutual || !oriented)) {
        ++m_redos;
        DropLinks();
        Discover(perception, heard);
      } else if (answered) {
        m_consistent = true;
      }
    }
    if (m_linkA != 0 && m_config.geometry_rounds > 0 && m_linkAge >= kLinkGraceRounds) {
      // Robust: links found while the circle was still forming can stay mutual and oriented
      // after the robots have reordered, so they are also checked against this round's
      // readings and lists, and redone when contradicted geometry_rounds rounds running.
      m_geometryConflict = LinksContradicted(perception, heard) ? m_geometryConflict + 1 : 0;
      if (m_geometryConflict >= m_config.geometry_rounds) {
        ++m_redos;
        DropLinks();
        Discover(perception, heard);
      }
    }
  }
}

void CircleController::StartOrientation(const Perception& perception, const HeardList& heard) {
  const bool linked = m_linkA != 0 && m_linkB != 0 && m_consistent;
  if (linked && !m_aware && m_probeLeft == 0) {
    // The ripple: a neighbour that knows its orientation tells me mine by elimination.
    for (const Uid neighbour : {m_linkA, m_linkB}) {
      const Heard* it = heard.Find(neighbour);
      if (m_aware || it == nullptr || (it->flags & kAware) == 0) continue;
      const Uid other = neighbour == m_linkA ? m_linkB : m_linkA;
      if (it->linkB == m_self) {  // I am its back, so it is my front
        m_linkA = neighbour;
        m_linkB = other;
        m_aware = true;
      } else if (it->linkA == m_self) {  // I am its front, so it is my back
        m_linkA = other;
        m_linkB = neighbour;
        m_aware = true;
      }
    }
  }
  m_ripplePending = false;
  if (linked && !m_aware && m_probeLeft == 0) {
    // One robot at a time stands still to find its front: the lowest UID among linked,
    // unaware robots that no ripple is about to reach.
    bool pending = false;
    for (const Uid neighbour : {m_linkA, m_linkB}) {
      const Heard* it = heard.Find(neighbour);
      pending = pending || (it != nullptr && (it->flags & kAware) != 0);
    }
    m_ripplePending = pending;
    bool lowest = !pending;
    for (const Heard& entry : heard) {
      const Uid uid = entry.sender;
      if ((entry.flags & kProbing) != 0) lowest = false;
      const bool eligible =
          (entry.flags & kConsistent) != 0 && (entry.flags & kAware) == 0 && (entry.flags & kRipplePending) == 0;
      if (eligible && uid < m_self) lowest = false;
    }
    const auto da = perception.Distance(m_linkA);
    const auto db = perception.Distance(m_linkB);
    if (lowest && da && db) {
      m_probeLeft = m_config.probe_rounds;
      m_probeStartA = *da;
      m_probeStartB = *db;
      ++m_probes;
    }
  }
}

Decision CircleController::Decide(const Perception& perception) {
  // Scratch rebuilt from the inbox every round, so one list per thread serves every robot: one
  // per robot (999 entries at n = 1,000) spread the writes over memory, nearly all cache misses.
  static thread_local HeardList scratch;
  HeardList& heard = scratch;
  ReadInbox(perception, heard);
  WatchPartTwoStart(heard);

  // An optional filter on d_iP (default none): the band rules read the filtered distance.
  const std::optional<double> rawP = perception.BeaconDistance(m_config.beacon);
  std::optional<double> toP;
  if (rawP) {
    toP = m_beaconFilter.Update(*rawP).value;
  } else {
    m_beaconFilter.Reset();
  }
  const Command band = BandCommand(toP);
  if (!m_partTwo || m_n < 3) {
    return {band, m_zone == BandZone::Band ? Status::OnCircle : Status::Searching};
  }
  CheckLinks(perception, heard);
  StartOrientation(perception, heard);

  const Command stop{0.0, 0.0};
  if (m_probeLeft > 0) {
    if (--m_probeLeft == 0) {
      const auto da = perception.Distance(m_linkA);
      const auto db = perception.Distance(m_linkB);
      if (da && db) {
        // Standing still, the robot ahead pulls away and the one behind closes in.
        const double changeA = *da - m_probeStartA;
        const double changeB = *db - m_probeStartB;
        if (changeA - changeB > m_config.probe_min_change) {
          m_aware = true;
        } else if (changeB - changeA > m_config.probe_min_change) {
          std::swap(m_linkA, m_linkB);
          m_aware = true;
        }
      }
    }
    StandInstead(band);
    return {stop, Status::Unaware};
  }
  if (m_aware) {
    // Spacing: stand for the round when the gap ahead is the smaller one.
    const auto front = perception.Distance(m_linkA);
    const auto back = perception.Distance(m_linkB);
    if (front && back && *front < *back) {
      StandInstead(band);
      return {stop, Status::Aware};
    }
    return {band, Status::Aware};
  }
  return {band, Status::Unaware};
}

std::vector<std::pair<std::string, std::int64_t>> CircleController::Counters() const {
  return {{"crossings", m_crossings}, {"redos", m_redos}, {"probes", m_probes}};
}

std::optional<std::size_t> CircleController::StateBytes() const {
  // The inbox digest (heard lists) is per-thread scratch, off the object; only the beacon name is
  // kept off the object. sizeof the member type: the scratch container's own header is left out.
  return sizeof(*this) - sizeof(decltype(m_readings)) + m_config.beacon.size();
}

}  // namespace bristle
