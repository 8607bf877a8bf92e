// SPDX-License-Identifier: MIT
// GoogleTest assertions for contact handling: record a run's trajectory, then check overlaps,
// when contacts began, halting and sliding against an obstruction, and that resting robots hold.
//
//   bristle::testing::Trajectory trajectory;
//   bristle::Observer* observers[] = {&trajectory};
//   bristle::RunRounds(world, 40, observers);
//   EXPECT_TRUE(bristle::testing::NoOverlap(trajectory, 0.01));
//   EXPECT_TRUE(bristle::testing::ContactBegan(world, trajectory, 1, 2, {10, 15}));
//
// Each returns a ::testing::AssertionResult whose failure message says what happened instead:
// the round, the pair and the distance.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bristle/engine/contacts.h"
#include "bristle/engine/observer.h"
#include "bristle/engine/world.h"

namespace bristle::testing {

/// Every robot's state after every round an observer saw (round 0 is the placement when recorded from the start).
class Trajectory final : public Observer {
 public:
  /// Records the placement (round 0).
  void OnStart(const World& world) override;
  /// Records the round just completed.
  void OnRound(const World& world) override;
  /// Records `world` now (for a world stepped by hand: call after each Step).
  void Record(const World& world);

  /// First round recorded (-1 when nothing is).
  std::int64_t FirstRound() const { return m_rounds.empty() ? -1 : m_first; }
  /// Last round recorded (-1 when nothing is).
  std::int64_t LastRound() const {
    return m_rounds.empty() ? -1 : m_first + static_cast<std::int64_t>(m_rounds.size()) - 1;
  }
  /// Robots per recorded round.
  std::size_t RobotCount() const { return m_rounds.empty() ? 0 : m_rounds.front().size(); }
  /// Robot `uid`'s state after `round`; throws std::out_of_range when it was not recorded.
  const RobotState& At(Uid uid, std::int64_t round) const;
  /// Side of the room (room units).
  double RoomSize() const { return m_room_size; }
  /// Robot diameter (room units).
  double Diameter() const { return m_diameter; }

 private:
  std::int64_t m_first = 0;
  double m_room_size = 10.0;
  double m_diameter = 0.25;
  std::vector<std::vector<RobotState>> m_rounds;
};

/// Rounds `first` to `last`, both included.
struct RoundRange {
  std::int64_t first = 0;  ///< first round (inclusive)
  std::int64_t last = 0;   ///< last round (inclusive)
};

/// What a robot halts against: one of the room's walls, or another robot.
struct Obstruction {
  /// The wall named "left", "right", "bottom" or "top" (a wrong name fails the assertion that uses it).
  static Obstruction Wall(std::string_view name);
  /// Robot `uid`.
  static Obstruction Robot(Uid uid);
  std::optional<WallSide> wall;  ///< the wall, when it is one
  Uid robot = 0;                 ///< the robot's UID, when it is one (0 for walls)
  std::string name;              ///< as given, for messages
};

/// No two robots' bodies, and no body and a wall, overlap by more than `tolerance` (room units) in any recorded
/// round. Fails with the worst case: round, pair (or robot and wall), centre distance and overlap.
::testing::AssertionResult NoOverlap(const Trajectory& trajectory, double tolerance = 0.01);

/// A contact between robots `a` and `b` began in `rounds`. Fails with the rounds their contacts did begin in,
/// or, when they never touched, their closest centre distance and its round.
::testing::AssertionResult ContactBegan(const World& world, const Trajectory& trajectory, Uid a, Uid b,
                                        RoundRange rounds);

/// A contact between robot `robot` and the wall named `wall` ("left", "right", "bottom", "top") began in `rounds`.
/// Fails with the rounds it touched that wall in, or its closest approach to it (round, distance of its surface).
::testing::AssertionResult WallContactBegan(const World& world, const Trajectory& trajectory, Uid robot,
                                            std::string_view wall, RoundRange rounds);

/// In every round of `rounds` (after the first), robot `robot` was against `obstruction` (its surface within
/// `tolerance` of it), did not move into it by more than `tolerance`, and slid along it at least `min_slide`
/// (room units per round). Fails with the first round that broke one of these, the distance and the motion.
::testing::AssertionResult HaltedWhileSliding(const Trajectory& trajectory, Uid robot, const Obstruction& obstruction,
                                              RoundRange rounds, double min_slide = 0.01, double tolerance = 0.01);

/// Robot `robot` stayed within `tolerance` (room units) of where it was at `rounds.first` until `rounds.last`.
/// Fails with the first round it was beyond that, how far it was moved by the end, and the robot (or wall) that
/// was touching it then with their centre distance.
::testing::AssertionResult NotShoved(const World& world, const Trajectory& trajectory, Uid robot, RoundRange rounds,
                                     double tolerance = 0.01);

}  // namespace bristle::testing
