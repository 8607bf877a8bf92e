// SPDX-License-Identifier: MIT
// Evaluators of C (equidistant circular travel) and D (centre-of-mass rendezvous).
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <numeric>
#include <string>

#include "bristle/metrics/evaluators.h"
#include "evaluator_base.h"

namespace bristle {
namespace evaluation {
namespace {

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
    m_cluster =
        static_cast<double>(m_clusters.Largest(m_last, m_diameter + kClusterGap)) / static_cast<double>(m_last.size());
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
}  // namespace evaluation

std::unique_ptr<Evaluator> MakeCircleEvaluator(const Params& params, const WorldDef& def) {
  return std::make_unique<evaluation::CircleEvaluator>(params, def);
}
std::unique_ptr<Evaluator> MakeComRendezvousEvaluator(const Params& params, const WorldDef& def) {
  (void)params;
  return std::make_unique<evaluation::ComEvaluator>(def);
}
std::vector<FigureEvent> CircleFigureEvents() { return evaluation::CircleEvaluator::FigureEvents(); }
std::vector<FigureEvent> ComRendezvousFigureEvents() { return evaluation::ComEvaluator::FigureEvents(); }

}  // namespace bristle
