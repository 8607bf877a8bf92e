// SPDX-License-Identifier: MIT
// Invariants of a simulated room that must hold after every round, whatever the robots do:
// finite poses, every body inside the walls, no two bodies overlapping beyond a tolerance, and
// the same robots as at the start. Shared by the stress tests and the soak command.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "bristle/engine/observer.h"
#include "bristle/engine/world.h"

namespace bristle::reliability {

/// The worst values seen by a WorldChecker (room units unless noted).
struct WorldCheckReport {
  std::int64_t rounds = 0;          ///< rounds checked
  std::int64_t non_finite = 0;      ///< robot-rounds with a NaN or infinite pose
  std::int64_t outside = 0;         ///< robot-rounds with the centre farther out than the tolerance
  std::int64_t overlapping = 0;     ///< pair-rounds overlapping by more than the tolerance
  std::int64_t count_changes = 0;   ///< rounds whose robot count or UIDs differ from the start
  double worst_overlap = 0.0;       ///< deepest overlap of two bodies (room units)
  double worst_wall = 0.0;          ///< deepest a body reached into a wall (room units)
  std::string first_problem;        ///< the first violation, in words (empty when none)
  /// True when no invariant was broken.
  bool Valid() const { return non_finite == 0 && outside == 0 && overlapping == 0 && count_changes == 0; }
};

/// Checks the invariants after every round (and at the start); tolerances are fractions of the diameter.
class WorldChecker final : public Observer {
 public:
  /// `overlap_tolerance` and `wall_tolerance` are fractions of robot.diameter.
  explicit WorldChecker(double overlap_tolerance = 0.1, double wall_tolerance = 0.1)
      : m_overlapTolerance(overlap_tolerance), m_wallTolerance(wall_tolerance) {}

  void OnStart(const World& world) override {
    m_count = world.Robots().size();
    Check(world);
  }
  void OnRound(const World& world) override {
    ++m_report.rounds;
    Check(world);
  }
  /// What was seen so far.
  const WorldCheckReport& Report() const { return m_report; }

 private:
  void Note(const World& world, const std::string& what) {
    if (m_report.first_problem.empty()) m_report.first_problem = "round " + std::to_string(world.Round()) + ": " + what;
  }

  void Check(const World& world) {
    const auto robots = world.Robots();
    const double diameter = world.Def().robot.diameter;
    const double radius = diameter / 2.0;
    const double room = world.Def().room_size;
    if (robots.size() != m_count) {
      ++m_report.count_changes;
      Note(world, "robot count " + std::to_string(robots.size()) + " != " + std::to_string(m_count));
    }
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const RobotState& robot = robots[i];
      if (robot.uid != static_cast<Uid>(i + 1)) {
        ++m_report.count_changes;
        Note(world, "UID order broken at index " + std::to_string(i));
      }
      if (!std::isfinite(robot.x) || !std::isfinite(robot.y) || !std::isfinite(robot.heading)) {
        ++m_report.non_finite;
        Note(world, "robot " + std::to_string(robot.uid) + " has a non-finite pose");
        continue;
      }
      // How far the body reaches into a wall (positive) or stays clear of it (negative).
      const double into = std::max({radius - robot.x, radius - robot.y, robot.x + radius - room, robot.y + radius - room});
      m_report.worst_wall = std::max(m_report.worst_wall, into);
      if (into > m_wallTolerance * diameter) {
        ++m_report.outside;
        Note(world, "robot " + std::to_string(robot.uid) + " is " + std::to_string(into) + " into a wall");
      }
    }
    // A uniform grid of cells at least one diameter wide: only neighbouring cells can hold touching
    // bodies. No more cells than about 4 per robot, so a huge room does not mean a huge grid.
    const double per_side = std::min(room / diameter, 2.0 * std::ceil(std::sqrt(static_cast<double>(robots.size()))));
    const int cells = std::max(1, static_cast<int>(per_side));
    const double cell = room / cells;
    std::vector<std::vector<std::size_t>> grid(static_cast<std::size_t>(cells) * static_cast<std::size_t>(cells));
    auto cell_of = [&](double v) { return std::clamp(static_cast<int>(v / cell), 0, cells - 1); };
    for (std::size_t i = 0; i < robots.size(); ++i) {
      if (!std::isfinite(robots[i].x) || !std::isfinite(robots[i].y)) continue;
      grid[static_cast<std::size_t>(cell_of(robots[i].y) * cells + cell_of(robots[i].x))].push_back(i);
    }
    for (std::size_t i = 0; i < robots.size(); ++i) {
      if (!std::isfinite(robots[i].x) || !std::isfinite(robots[i].y)) continue;
      const int cx = cell_of(robots[i].x);
      const int cy = cell_of(robots[i].y);
      for (int y = std::max(0, cy - 1); y <= std::min(cells - 1, cy + 1); ++y) {
        for (int x = std::max(0, cx - 1); x <= std::min(cells - 1, cx + 1); ++x) {
          for (const std::size_t j : grid[static_cast<std::size_t>(y * cells + x)]) {
            if (j <= i) continue;
            const double depth = diameter - std::hypot(robots[i].x - robots[j].x, robots[i].y - robots[j].y);
            m_report.worst_overlap = std::max(m_report.worst_overlap, depth);
            if (depth > m_overlapTolerance * diameter) {
              ++m_report.overlapping;
              Note(world, "robots " + std::to_string(robots[i].uid) + " and " + std::to_string(robots[j].uid) +
                              " overlap by " + std::to_string(depth));
            }
          }
        }
      }
    }
  }

  double m_overlapTolerance;
  double m_wallTolerance;
  std::size_t m_count = 0;
  WorldCheckReport m_report;
};

}  // namespace bristle::reliability
