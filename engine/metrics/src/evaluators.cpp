// SPDX-License-Identifier: MIT
// Success criteria and metrics of the paper's four algorithms. Each criterion is
// documented in docs/behaviors.md; the numbers here are the ones described there.
#include "bristle/metrics/evaluators.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <numeric>
#include <span>
#include <string>

namespace bristle {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Text parameter or a fallback when the behavior does not declare it.
std::string TextOr(const Params& params, std::string_view name, const std::string& fallback) {
  return params.Has(name) ? params.Text(name) : fallback;
}
double RealOr(const Params& params, std::string_view name, double fallback) {
  return params.Has(name) ? params.Real(name) : fallback;
}
std::int64_t IntOr(const Params& params, std::string_view name, std::int64_t fallback) {
  return params.Has(name) ? params.Int(name) : fallback;
}
bool Robust(const Params& params) { return TextOr(params, "variant", "robust") == "robust"; }

std::int64_t CounterSum(const World& world, const std::string& name, std::int64_t* max = nullptr) {
  std::int64_t sum = 0;
  std::int64_t largest = 0;
  for (const RobotState& robot : world.Robots()) {
    for (const auto& [key, value] : world.CountersOf(robot.uid)) {
      if (key != name) continue;
      sum += value;
      largest = std::max(largest, value);
    }
  }
  if (max != nullptr) *max = largest;
  return sum;
}

double Mean(const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

// Each robot's distance driven so far (room units), from its positions round by round.
class PathTracker {
 public:
  // Adds the distance from the last positions; the first call only records them. Returns false then.
  bool Update(std::span<const RobotState> robots) {
    if (m_last.empty()) {
      for (const RobotState& robot : robots) m_last.emplace_back(robot.x, robot.y);
      m_path.assign(robots.size(), 0.0);
      return false;
    }
    for (const RobotState& robot : robots) {
      const Eigen::Vector2d now(robot.x, robot.y);
      m_path[robot.uid - 1] += (now - m_last[robot.uid - 1]).norm();
      m_last[robot.uid - 1] = now;
    }
    return true;
  }
  // Path length of each robot, by UID - 1.
  const std::vector<double>& Lengths() const { return m_path; }

 private:
  std::vector<Eigen::Vector2d> m_last;
  std::vector<double> m_path;
};

// Shared bookkeeping: success round, contacts and bytes for every algorithm.
class BaseEvaluator : public Evaluator {
 public:
  void OnStart(const World& world) override { Observe(world); }
  void OnRound(const World& world) override {
    m_rounds = world.Round();
    m_robots = world.Robots().size();
    m_robotRobot = world.Contacts().RobotRobot();
    m_robotWall = world.Contacts().RobotWall();
    m_bytes = world.BytesSent();
    Observe(world);
    const bool holds = m_hasCriterion && Criterion(world);
    m_heldRounds = holds ? m_heldRounds + 1 : 0;
    if (holds && m_heldRounds == 1) m_streakStart = world.Round();
    if (!m_success && m_hasCriterion && m_heldRounds >= m_holdRounds) {
      m_success = true;
      m_successRound = m_streakStart;
    }
  }
  bool WantsStop() const override { return m_success && m_stopOnSuccess; }
  std::vector<FigureEvent> Events() const override { return m_events; }
  std::optional<std::int64_t> EventRound(std::string_view name) const override {
    for (std::size_t i = 0; i < m_events.size(); ++i) {
      if (m_events[i].name == name) return m_eventRounds[i];
    }
    return std::nullopt;
  }
  Outcome Result() const override {
    Outcome outcome;
    outcome.success = m_success;
    outcome.success_round = m_successRound;
    outcome.metrics = Metrics();
    const double robotRounds = static_cast<double>(m_robots) * static_cast<double>(std::max<std::int64_t>(1, m_rounds));
    outcome.metrics.emplace_back("contacts_robot_robot", static_cast<double>(m_robotRobot));
    outcome.metrics.emplace_back("contacts_robot_wall", static_cast<double>(m_robotWall));
    outcome.metrics.emplace_back("bytes_per_robot_round", static_cast<double>(m_bytes) / robotRounds);
    return outcome;
  }

 protected:
  // Global-view bookkeeping after every round (and round 0).
  virtual void Observe(const World& world) { (void)world; }
  // True when the algorithm's success condition holds this round.
  virtual bool Criterion(const World& world) {
    (void)world;
    return false;
  }
  // The algorithm's own metrics, in a stable order.
  virtual MetricList Metrics() const { return {}; }
  std::int64_t Rounds() const { return m_rounds; }
  // The figure events this evaluator detects (its class's FigureEvents()).
  void Offer(std::vector<FigureEvent> events) {
    m_events = std::move(events);
    m_eventRounds.assign(m_events.size(), std::nullopt);
  }
  // Records that event `name` (one of those offered) happened at `round`; later calls keep the first round.
  void Reached(std::string_view name, std::int64_t round) {
    for (std::size_t i = 0; i < m_events.size(); ++i) {
      if (m_events[i].name == name && !m_eventRounds[i]) m_eventRounds[i] = round;
    }
  }
  bool HasHappened(std::string_view name) const { return EventRound(name).has_value(); }

  bool m_hasCriterion = true;
  bool m_stopOnSuccess = true;
  std::int64_t m_holdRounds = 1;

 private:
  std::int64_t m_rounds = 0;
  std::size_t m_robots = 0;
  std::int64_t m_robotRobot = 0;
  std::int64_t m_robotWall = 0;
  std::uint64_t m_bytes = 0;
  std::int64_t m_heldRounds = 0;
  std::int64_t m_streakStart = 0;
  bool m_success = false;
  std::optional<std::int64_t> m_successRound;
  std::vector<FigureEvent> m_events;
  std::vector<std::optional<std::int64_t>> m_eventRounds;
};

// Behaviors without a criterion: contacts, bytes, path length and every controller counter
// (summed over robots); success is "no criterion", never a pass.
class GenericEvaluator final : public BaseEvaluator {
 public:
  GenericEvaluator() {
    m_hasCriterion = false;
    m_stopOnSuccess = false;
  }
  Outcome Result() const override {
    Outcome outcome = BaseEvaluator::Result();
    outcome.has_criterion = false;
    return outcome;
  }

 protected:
  void Observe(const World& world) override {
    if (m_paths.Update(world.Robots())) m_world = &world;
  }
  MetricList Metrics() const override {
    const std::vector<double>& path = m_paths.Lengths();
    MetricList metrics{
        {"path_length_mean", Mean(path)},
        {"path_length_max", path.empty() ? kNaN : *std::max_element(path.begin(), path.end())},
    };
    if (m_world == nullptr) return metrics;
    // Counter names in first-seen order (robot by robot), so the list is stable for a run.
    std::vector<std::string> names;
    for (const RobotState& robot : m_world->Robots()) {
      for (const auto& [key, value] : m_world->CountersOf(robot.uid)) {
        (void)value;
        if (std::find(names.begin(), names.end(), key) == names.end()) names.push_back(key);
      }
    }
    for (const std::string& name : names) {
      metrics.emplace_back("counter_" + name + "_total", static_cast<double>(CounterSum(*m_world, name)));
    }
    return metrics;
  }

 private:
  PathTracker m_paths;
  const World* m_world = nullptr;
};

// ---- A: rendezvous with a stationary leader ----------------------------------------
// Success: every follower has stopped (status Stopped, speed 0) with its true distance to
// the leader within the rendezvous radius R = (d/2) sqrt(n / packing) + d: the controllers'
// derived stop radius (room for n discs at the packing fraction) plus one diameter for the
// crowd's edge, where touch-stopped robots and noisy stops land.
class RendezvousEvaluator final : public BaseEvaluator {
 public:
  static std::vector<FigureEvent> FigureEvents() {
    return {{"all_stopped", "every follower has stopped (status stopped, speed 0), for the first time"}};
  }
  RendezvousEvaluator(const Params& params, const WorldDef& def) : m_def(def) {
    Offer(FigureEvents());
    m_leader = static_cast<Uid>(IntOr(params, "leader_uid", 1));
    m_stopRadius = RealOr(params, "stop_radius", 0.0);
    m_packing = RealOr(params, "packing_fraction", 0.5);
  }

 protected:
  void Observe(const World& world) override {
    const auto robots = world.Robots();
    if (!m_paths.Update(robots)) {
      const double n = static_cast<double>(robots.size());
      const double stop = m_stopRadius > 0.0 ? m_stopRadius : 0.5 * m_def.robot.diameter * std::sqrt(n / m_packing);
      m_radius = stop + m_def.robot.diameter;
      m_initial.resize(robots.size());
      for (const RobotState& robot : robots) {
        m_initial[robot.uid - 1] = m_leader <= robots.size() ? world.TrueDistance(robot.uid, m_leader) : kNaN;
      }
      return;
    }
    bool allStopped = true;
    for (const RobotState& robot : robots) {
      if (robot.uid != m_leader)
        allStopped = allStopped && robot.status == Status::Stopped && robot.command.speed == 0.0;
    }
    if (allStopped) Reached("all_stopped", world.Round());
    m_world = &world;
  }
  bool Criterion(const World& world) override {
    if (m_leader > world.Robots().size()) return false;
    for (const RobotState& robot : world.Robots()) {
      if (robot.uid == m_leader) continue;
      if (robot.status != Status::Stopped || robot.command.speed != 0.0) return false;
      if (world.TrueDistance(robot.uid, m_leader) > m_radius) return false;
    }
    return true;
  }
  MetricList Metrics() const override {
    std::vector<double> distances;
    std::vector<double> ratios;
    double restartsMean = kNaN;
    double restartsMax = kNaN;
    if (m_world != nullptr && m_leader <= m_world->Robots().size()) {
      double sum = 0.0;
      double largest = 0.0;
      for (const RobotState& robot : m_world->Robots()) {
        if (robot.uid == m_leader) continue;
        distances.push_back(m_world->TrueDistance(robot.uid, m_leader));
        if (m_initial[robot.uid - 1] > 0.0) ratios.push_back(m_paths.Lengths()[robot.uid - 1] / m_initial[robot.uid - 1]);
        for (const auto& [key, value] : m_world->CountersOf(robot.uid)) {
          if (key != "restarts") continue;
          sum += static_cast<double>(value);
          largest = std::max(largest, static_cast<double>(value));
        }
      }
      if (!distances.empty()) {
        restartsMean = sum / static_cast<double>(distances.size());
        restartsMax = largest;
      }
    }
    return {
        {"rendezvous_radius", m_radius},
        {"final_mean_distance", Mean(distances)},
        {"final_max_distance", distances.empty() ? kNaN : *std::max_element(distances.begin(), distances.end())},
        {"restarts_mean", restartsMean},
        {"restarts_max", restartsMax},
        {"path_ratio_mean", Mean(ratios)},
        {"path_ratio_max", ratios.empty() ? kNaN : *std::max_element(ratios.begin(), ratios.end())},
    };
  }

 private:
  WorldDef m_def;
  Uid m_leader = 1;
  double m_stopRadius = 0.0;
  double m_packing = 0.5;
  double m_radius = 0.0;
  PathTracker m_paths;
  std::vector<double> m_initial;
  const World* m_world = nullptr;
};

// ---- B: follow the leader --------------------------------------------------------
// Per round: fraction of followers Close, mean and max true distance to the leader.
// Success (judged at the end, over the second half of the run): the mean follower
// distance to the leader averages at most kFollowMeanDistance and the fraction close
// averages at least kFollowCloseFraction, i.e. the group travels with the leader.
constexpr double kFollowMeanDistance = 1.2;
constexpr double kFollowCloseFraction = 0.5;
// "second_close" needs the group split (some follower not close) for this many rounds running
// after first_close: a follower that flickers out of Close for a round does not make a second time.
constexpr std::int64_t kFollowRegroupRounds = 10;

class FollowEvaluator final : public BaseEvaluator {
 public:
  static std::vector<FigureEvent> FigureEvents() {
    return {
        {"first_close", "every follower is close (status close), for the first time"},
        {"second_close", "every follower is close again, after the group was split for at least " +
                             std::to_string(kFollowRegroupRounds) + " rounds running"},
    };
  }
  FollowEvaluator(const Params& params, std::int64_t maxRounds) : m_maxRounds(maxRounds) {
    Offer(FigureEvents());
    m_leader = static_cast<Uid>(IntOr(params, "leader_uid", 1));
    m_stopOnSuccess = false;
    m_hasCriterion = false;  // judged over the second half, in OnFinish
  }
  void OnFinish(const World& world) override {
    m_finalRounds = world.Round();
    (void)world;
  }
  Outcome Result() const override {
    Outcome outcome = BaseEvaluator::Result();
    const std::size_t half = m_close.size() / 2;
    const double meanDistance = MeanFrom(m_meanDistance, half);
    const double closeFraction = MeanFrom(m_close, half);
    outcome.success = !m_close.empty() && meanDistance <= kFollowMeanDistance && closeFraction >= kFollowCloseFraction;
    // The round the condition first held over the trailing window of the same length.
    outcome.success_round.reset();
    if (outcome.success) outcome.success_round = static_cast<std::int64_t>(m_close.size());
    (void)m_maxRounds;
    return outcome;
  }

 protected:
  void Observe(const World& world) override {
    const auto robots = world.Robots();
    if (world.Round() == 0 || m_leader > robots.size()) {
      m_joinRound.assign(robots.size(), -1);
      m_wasClose.assign(robots.size(), false);
      return;
    }
    double close = 0.0;
    double sum = 0.0;
    double largest = 0.0;
    double followers = 0.0;
    for (const RobotState& robot : robots) {
      if (robot.uid == m_leader) continue;
      followers += 1.0;
      const double d = world.TrueDistance(robot.uid, m_leader);
      sum += d;
      largest = std::max(largest, d);
      const bool isClose = robot.status == Status::Close;
      if (isClose) close += 1.0;
      if (isClose && m_joinRound[robot.uid - 1] < 0) m_joinRound[robot.uid - 1] = world.Round();
      if (!isClose && m_wasClose[robot.uid - 1]) ++m_dropOuts;
      m_wasClose[robot.uid - 1] = isClose;
    }
    if (followers == 0.0) return;
    if (close == followers) {
      if (!HasHappened("first_close")) {
        Reached("first_close", world.Round());
      } else if (m_splitRounds >= kFollowRegroupRounds) {
        Reached("second_close", world.Round());
      }
      m_splitRounds = 0;
    } else if (HasHappened("first_close")) {
      ++m_splitRounds;
    }
    m_close.push_back(close / followers);
    m_meanDistance.push_back(sum / followers);
    m_maxDistance.push_back(largest);
    m_contactsPerRound.push_back(static_cast<double>(world.Contacts().RobotRobot() + world.Contacts().RobotWall()));
  }
  MetricList Metrics() const override {
    const std::size_t half = m_close.size() / 2;
    std::vector<double> joins;
    double joined = 0.0;
    for (const std::int64_t round : m_joinRound) {
      if (round < 0) continue;
      joins.push_back(static_cast<double>(round));
      joined += 1.0;
    }
    const double followers = m_joinRound.empty() ? 0.0 : static_cast<double>(m_joinRound.size() - 1);
    const double rounds = static_cast<double>(std::max<std::size_t>(1, m_close.size()));
    const double contacts = m_contactsPerRound.empty() ? 0.0 : m_contactsPerRound.back();
    return {
        {"close_fraction_final", m_close.empty() ? kNaN : m_close.back()},
        {"close_fraction_second_half", MeanFrom(m_close, half)},
        {"mean_distance_final", m_meanDistance.empty() ? kNaN : m_meanDistance.back()},
        {"mean_distance_second_half", MeanFrom(m_meanDistance, half)},
        {"max_distance_final", m_maxDistance.empty() ? kNaN : m_maxDistance.back()},
        {"max_distance_second_half", MeanFrom(m_maxDistance, half)},
        {"joined_fraction", followers > 0.0 ? joined / followers : kNaN},
        {"join_round_mean", Mean(joins)},
        {"join_round_max", joins.empty() ? kNaN : *std::max_element(joins.begin(), joins.end())},
        {"drop_outs", static_cast<double>(m_dropOuts)},
        {"contacts_per_round", contacts / rounds},
    };
  }

 private:
  static double MeanFrom(const std::vector<double>& values, std::size_t from) {
    if (from >= values.size()) return kNaN;
    return std::accumulate(values.begin() + static_cast<std::ptrdiff_t>(from), values.end(), 0.0) /
           static_cast<double>(values.size() - from);
  }
  Uid m_leader = 1;
  std::int64_t m_maxRounds = 0;
  std::int64_t m_finalRounds = 0;
  std::vector<double> m_close;
  std::vector<double> m_meanDistance;
  std::vector<double> m_maxDistance;
  std::vector<double> m_contactsPerRound;
  std::vector<std::int64_t> m_joinRound;
  std::vector<bool> m_wasClose;
  std::int64_t m_dropOuts = 0;
  std::int64_t m_splitRounds = 0;  // rounds running, since first_close, with some follower not close
};

// ---- C: equidistant circular travel ---------------------------------------------
// Success: every robot's true distance to P inside the band r +- Delta/2 and the angular-gap
// coefficient of variation std(gaps) / (2 pi / n) below kCircleGapCv, both held for
// kCircleHoldRounds rounds running; success_round is the first round of that stretch.
constexpr double kCircleGapCv = 0.3;
constexpr std::int64_t kCircleHoldRounds = 50;

class CircleEvaluator final : public BaseEvaluator {
 public:
  static std::vector<FigureEvent> FigureEvents() {
    return {
        {"half_on_circle", "at least half the robots are in the band (status on_circle): the circle takes shape"},
        {"part2", "a robot has begun part 2, determining its neighbours (status aware or unaware)"},
        {"first_aware", "a robot knows its neighbours (status aware), for the first time"},
        {"all_aware", "every robot knows its neighbours (status aware)"},
    };
  }
  CircleEvaluator(const Params& params, const WorldDef& def) {
    Offer(FigureEvents());
    const std::string beacon = TextOr(params, "beacon", "P");
    for (const BeaconDef& b : def.beacons) {
      if (b.name == beacon) m_centre = Eigen::Vector2d(b.x, b.y);
    }
    m_radius = RealOr(params, "radius", 3.0);
    const double wide = Robust(params) ? RealOr(params, "wide_band", 0.0) : 0.0;
    m_band = wide > 0.0 ? wide : RealOr(params, "band", 0.5);
    m_holdRounds = kCircleHoldRounds;
  }

 protected:
  void Observe(const World& world) override {
    const auto robots = world.Robots();
    const double n = static_cast<double>(robots.size());
    std::vector<double> angles;
    double squared = 0.0;
    double inBand = 0.0;
    std::complex<double> order = 0.0;
    std::size_t onCircle = 0;
    std::size_t inPart2 = 0;
    std::size_t aware = 0;
    for (const RobotState& robot : robots) {
      onCircle += robot.status == Status::OnCircle ? 1 : 0;
      aware += robot.status == Status::Aware ? 1 : 0;
      inPart2 += robot.status == Status::Aware || robot.status == Status::Unaware ? 1 : 0;
      const Eigen::Vector2d offset = Eigen::Vector2d(robot.x, robot.y) - m_centre;
      const double error = offset.norm() - m_radius;
      squared += error * error;
      if (std::abs(error) <= 0.5 * m_band) inBand += 1.0;
      const double theta = std::atan2(offset.y(), offset.x());
      angles.push_back(theta);
      order += std::polar(1.0, n * theta);
    }
    std::sort(angles.begin(), angles.end());
    std::vector<double> gaps;
    for (std::size_t i = 0; i < angles.size(); ++i) {
      const double next = i + 1 < angles.size() ? angles[i + 1] : angles.front() + 2.0 * std::numbers::pi;
      gaps.push_back(next - angles[i]);
    }
    const double mean = 2.0 * std::numbers::pi / n;
    double variance = 0.0;
    for (const double gap : gaps) variance += (gap - mean) * (gap - mean);
    variance /= n;
    m_rmsError = std::sqrt(squared / n);
    m_inBand = inBand / n;
    m_gapCv = std::sqrt(variance) / mean;
    m_order = std::abs(order) / n;
    if (!robots.empty() && 2 * onCircle >= robots.size()) Reached("half_on_circle", world.Round());
    if (inPart2 > 0) Reached("part2", world.Round());
    if (aware > 0) Reached("first_aware", world.Round());
    if (!robots.empty() && aware == robots.size()) Reached("all_aware", world.Round());
    m_world = &world;
  }
  bool Criterion(const World& world) override {
    (void)world;
    return m_inBand == 1.0 && m_gapCv < kCircleGapCv;
  }
  MetricList Metrics() const override {
    const double redos = m_world != nullptr ? static_cast<double>(CounterSum(*m_world, "redos")) : kNaN;
    return {
        {"radius_rms_error", m_rmsError}, {"fraction_in_band", m_inBand}, {"gap_cv", m_gapCv},
        {"order_parameter", m_order},     {"neighbour_redos", redos},
    };
  }

 private:
  Eigen::Vector2d m_centre{5.0, 5.0};
  double m_radius = 3.0;
  double m_band = 0.5;
  double m_rmsError = kNaN;
  double m_inBand = 0.0;
  double m_gapCv = kNaN;
  double m_order = kNaN;
  const World* m_world = nullptr;
};

// ---- D: center-of-mass rendezvous -----------------------------------------------
// Success: every robot stands stopped (speed 0, status Close or Leader) and the largest
// cluster of touching discs (centre distance <= diameter + kClusterGap) holds at least
// kComClusterFraction of the robots.
constexpr double kClusterGap = 0.05;
constexpr double kComClusterFraction = 0.9;
// "heading_in": more than half the robots head within this angle of the bearing to the centre of mass.
constexpr double kHeadingInDeg = 30.0;
// "leader_stop": the leader moved less than this in the round (room units).
constexpr double kStillDistance = 1e-9;

// Sizes of the clusters of points linked by centre distances <= link (union-find). Only pairs in
// neighbouring cells of a grid `link` wide can link, so a round costs O(n) instead of the O(n^2)
// of all pairs (at n = 10,000 that was 50 million distances a round, most of a com_rendezvous
// run); the components, and so the largest one, are those of all pairs.
class ClusterFinder {
 public:
  std::size_t Largest(const std::vector<Eigen::Vector2d>& points, double link) {
    const std::size_t n = points.size();
    if (n == 0) return 0;
    Bucket(points, link);
    m_parent.resize(n);
    std::iota(m_parent.begin(), m_parent.end(), std::size_t{0});
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t cx = m_cellX[i];
      const std::size_t cy = m_cellY[i];
      for (std::size_t y = cy == 0 ? 0 : cy - 1; y <= std::min(cy + 1, m_side - 1); ++y) {
        for (std::size_t x = cx == 0 ? 0 : cx - 1; x <= std::min(cx + 1, m_side - 1); ++x) {
          const std::size_t cell = y * m_side + x;
          for (std::size_t k = m_start[cell]; k < m_start[cell + 1]; ++k) {
            const std::size_t j = m_items[k];
            if (j > i && (points[i] - points[j]).norm() <= link) m_parent[Find(i)] = Find(j);
          }
        }
      }
    }
    m_size.assign(n, 0);
    std::size_t largest = 0;
    for (std::size_t i = 0; i < n; ++i) largest = std::max(largest, ++m_size[Find(i)]);
    return largest;
  }

 private:
  // Counting sort of the points into square cells at least `link` wide (at most 2048 a side).
  void Bucket(const std::vector<Eigen::Vector2d>& points, double link) {
    Eigen::Vector2d low = points.front();
    Eigen::Vector2d high = points.front();
    for (const auto& p : points) {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    const double extent = std::max(high.x() - low.x(), high.y() - low.y());
    const double cell = std::max({link, extent / 2048.0, 1e-12});
    m_side = static_cast<std::size_t>(extent / cell) + 1;
    const std::size_t n = points.size();
    m_cellX.resize(n);
    m_cellY.resize(n);
    m_start.assign(m_side * m_side + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      m_cellX[i] = std::min(m_side - 1, static_cast<std::size_t>((points[i].x() - low.x()) / cell));
      m_cellY[i] = std::min(m_side - 1, static_cast<std::size_t>((points[i].y() - low.y()) / cell));
      ++m_start[m_cellY[i] * m_side + m_cellX[i] + 1];
    }
    for (std::size_t c = 1; c < m_start.size(); ++c) m_start[c] += m_start[c - 1];
    m_fill.assign(m_start.begin(), m_start.end() - 1);
    m_items.resize(n);
    for (std::size_t i = 0; i < n; ++i) m_items[m_fill[m_cellY[i] * m_side + m_cellX[i]]++] = i;
  }
  std::size_t Find(std::size_t i) {
    while (m_parent[i] != i) i = m_parent[i] = m_parent[m_parent[i]];
    return i;
  }

  std::size_t m_side = 1;
  std::vector<std::size_t> m_cellX, m_cellY, m_start, m_fill, m_items, m_parent, m_size;
};

class ComEvaluator final : public BaseEvaluator {
 public:
  static std::vector<FigureEvent> FigureEvents() {
    return {
        {"heading_in", "more than half the robots head within " + std::to_string(static_cast<int>(kHeadingInDeg)) +
                           " degrees of the bearing to the swarm's centre of mass"},
        {"leader_stop",
         "the elected leader (status leader) stands still (speed 0, not moved in the round), for the "
         "first time"},
        {"all_stopped", "every robot stands stopped (speed 0, status close or leader), for the first time"},
    };
  }
  explicit ComEvaluator(const WorldDef& def) : m_diameter(def.robot.diameter) { Offer(FigureEvents()); }

 protected:
  void Observe(const World& world) override {
    const auto robots = world.Robots();
    if (m_last.empty()) {
      for (const RobotState& robot : robots) m_last.emplace_back(robot.x, robot.y);
      m_stoppedOnce.assign(robots.size(), false);
      m_afterStop.assign(robots.size(), 0.0);
      return;
    }
    Uid leader = 0;
    for (const RobotState& robot : robots) {
      const Eigen::Vector2d now(robot.x, robot.y);
      const double moved = (now - m_last[robot.uid - 1]).norm();
      if (m_stoppedOnce[robot.uid - 1]) m_afterStop[robot.uid - 1] += moved;
      m_last[robot.uid - 1] = now;
      if (IsStopped(robot)) m_stoppedOnce[robot.uid - 1] = true;
      if (robot.status == Status::Leader && leader == 0) leader = robot.uid;
      // Stands still: commanded to stop and not moved this round (its body coasts a little after the command).
      if (robot.status == Status::Leader && robot.command.speed == 0.0 && moved < kStillDistance) {
        Reached("leader_stop", world.Round());
      }
    }
    if (leader != 0 && m_leader != 0 && leader != m_leader) ++m_leaderChanges;
    if (leader != 0) m_leader = leader;
    // Radius of gyration and the largest cluster of touching discs (union-find).
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (const auto& p : m_last) centroid += p;
    centroid /= static_cast<double>(m_last.size());
    double spread = 0.0;
    for (const auto& p : m_last) spread += (p - centroid).squaredNorm();
    m_gyration = std::sqrt(spread / static_cast<double>(m_last.size()));
    std::size_t headingIn = 0;
    for (const RobotState& robot : robots) {
      const Eigen::Vector2d toCentre = centroid - Eigen::Vector2d(robot.x, robot.y);
      const double off = std::remainder(std::atan2(toCentre.y(), toCentre.x()) - robot.heading, 2.0 * std::numbers::pi);
      if (std::abs(off) < kHeadingInDeg * std::numbers::pi / 180.0) ++headingIn;
    }
    if (2 * headingIn > robots.size()) Reached("heading_in", world.Round());
    m_cluster = static_cast<double>(m_clusters.Largest(m_last, m_diameter + kClusterGap)) /
                static_cast<double>(m_last.size());
    bool all = true;
    for (const RobotState& robot : robots) all = all && IsStopped(robot);
    m_allStopped = all;
    if (all && !m_allStoppedRound) m_allStoppedRound = world.Round();
    if (all) Reached("all_stopped", world.Round());
    m_world = &world;
  }
  bool Criterion(const World& world) override {
    (void)world;
    return m_allStopped && m_cluster >= kComClusterFraction;
  }
  MetricList Metrics() const override {
    double moved = 0.0;
    for (const double d : m_afterStop) moved += d;
    const double restarts = m_world != nullptr ? static_cast<double>(CounterSum(*m_world, "restarts")) : kNaN;
    return {
        {"radius_of_gyration", m_gyration},
        {"largest_cluster_fraction", m_cluster},
        {"all_stopped_round", m_allStoppedRound ? static_cast<double>(*m_allStoppedRound) : kNaN},
        {"leader_changes", static_cast<double>(m_leaderChanges)},
        {"movement_after_stop_total", moved},
        {"movement_after_stop_mean", m_afterStop.empty() ? kNaN : moved / static_cast<double>(m_afterStop.size())},
        {"restarts_total", restarts},
    };
  }

 private:
  static bool IsStopped(const RobotState& robot) {
    return robot.command.speed == 0.0 && (robot.status == Status::Close || robot.status == Status::Leader);
  }
  double m_diameter;
  ClusterFinder m_clusters;
  std::vector<Eigen::Vector2d> m_last;
  std::vector<bool> m_stoppedOnce;
  std::vector<double> m_afterStop;
  Uid m_leader = 0;
  std::int64_t m_leaderChanges = 0;
  double m_gyration = kNaN;
  double m_cluster = 0.0;
  bool m_allStopped = false;
  std::optional<std::int64_t> m_allStoppedRound;
  const World* m_world = nullptr;
};

}  // namespace

std::unique_ptr<Evaluator> MakeRendezvousLeaderEvaluator(const Params& params, const WorldDef& def) {
  return std::make_unique<RendezvousEvaluator>(params, def);
}
std::unique_ptr<Evaluator> MakeFollowLeaderEvaluator(const Params& params, const WorldDef& def) {
  (void)def;
  return std::make_unique<FollowEvaluator>(params, 0);
}
std::unique_ptr<Evaluator> MakeCircleEvaluator(const Params& params, const WorldDef& def) {
  return std::make_unique<CircleEvaluator>(params, def);
}
std::unique_ptr<Evaluator> MakeComRendezvousEvaluator(const Params& params, const WorldDef& def) {
  (void)params;
  return std::make_unique<ComEvaluator>(def);
}
std::vector<FigureEvent> RendezvousLeaderFigureEvents() { return RendezvousEvaluator::FigureEvents(); }
std::vector<FigureEvent> FollowLeaderFigureEvents() { return FollowEvaluator::FigureEvents(); }
std::vector<FigureEvent> CircleFigureEvents() { return CircleEvaluator::FigureEvents(); }
std::vector<FigureEvent> ComRendezvousFigureEvents() { return ComEvaluator::FigureEvents(); }

std::unique_ptr<Evaluator> MakeGenericEvaluator() { return std::make_unique<GenericEvaluator>(); }

std::string OutcomeText(const Outcome& outcome) {
  if (!outcome.has_criterion) return "no criterion";
  if (!outcome.success) return "no success";
  return "success at round " + std::to_string(outcome.success_round.value_or(-1));
}

}  // namespace bristle
