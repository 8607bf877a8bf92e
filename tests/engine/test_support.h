// SPDX-License-Identifier: MIT
// Small controllers and world builders shared by the engine tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <numbers>
#include <string_view>
#include <vector>

#include "bristle/engine/world.h"

namespace bristle::test {

constexpr double kDeg = std::numbers::pi / 180.0;

/// Whether the environment variable `name` is "1".
inline bool EnvironmentFlag(const char* name) {
  const char* flag = std::getenv(name);  // NOLINT(concurrency-mt-unsafe): read before any thread starts
  return flag != nullptr && std::string_view(flag) == "1";
}

/// The default definition, with physics.adaptive_substeps on when the environment has
/// BRISTLE_TEST_ADAPTIVE_SUBSTEPS=1, physics.lazy_joints on with BRISTLE_TEST_LAZY_JOINTS=1 and
/// physics.regions = 2 with BRISTLE_TEST_REGIONS=1 (ctest runs the contact and motion tests with each).
inline WorldDef Def() {
  WorldDef def;
  def.physics.adaptive_substeps = EnvironmentFlag("BRISTLE_TEST_ADAPTIVE_SUBSTEPS");
  def.physics.lazy_joints = EnvironmentFlag("BRISTLE_TEST_LAZY_JOINTS");
  if (EnvironmentFlag("BRISTLE_TEST_REGIONS")) def.physics.regions = 2;
  return def;
}

/// Drives one fixed command forever.
class FixedController final : public Controller {
 public:
  explicit FixedController(Command command, Status status = Status::Scripted) : m_command(command), m_status(status) {}
  Decision Decide(const Perception&) override { return {m_command, m_status}; }

 private:
  Command m_command;
  Status m_status;
};

/// Runs a function of the perception each round to get its command.
class LambdaController final : public Controller {
 public:
  using DecideFn = std::function<Command(const Perception&)>;
  explicit LambdaController(DecideFn decide) : m_decide(std::move(decide)) {}
  Decision Decide(const Perception& perception) override { return {m_decide(perception), Status::Scripted}; }

 private:
  DecideFn m_decide;
};

/// A factory giving robot uid the command commands[uid - 1].
inline ControllerFactory Commands(std::vector<Command> commands) {
  return [commands = std::move(commands)](const ControllerContext& context) -> std::unique_ptr<Controller> {
    return std::make_unique<FixedController>(commands.at(context.uid - 1));
  };
}

/// A factory giving every robot the same command.
inline ControllerFactory Everyone(Command command) {
  return [command](const ControllerContext&) -> std::unique_ptr<Controller> {
    return std::make_unique<FixedController>(command);
  };
}

/// Largest overlap between any two robots, or between a robot and a wall (room units).
inline double WorstOverlap(const World& world) {
  const auto robots = world.Robots();
  const double d = world.Def().robot.diameter;
  const double r = d / 2.0;
  const double size = world.Def().room_size;
  double worst = 0.0;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    worst = std::max({worst, r - robots[i].x, r - robots[i].y, robots[i].x + r - size, robots[i].y + r - size});
    for (std::size_t j = i + 1; j < robots.size(); ++j) {
      const double gap = std::hypot(robots[i].x - robots[j].x, robots[i].y - robots[j].y);
      worst = std::max(worst, d - gap);
    }
  }
  return worst;
}

/// True when every robot centre lies inside the room.
inline bool AllInside(const World& world) {
  const double size = world.Def().room_size;
  for (const RobotState& robot : world.Robots()) {
    if (!(robot.x > 0.0 && robot.y > 0.0 && robot.x < size && robot.y < size)) return false;
  }
  return true;
}

/// A lone robot at (5, 5), heading 0.3 rad, in a world of `def`, whose command cycles through full
/// speed with turns both ways, a slow stretch and a stop: every case of a closed-form drive.
inline std::unique_ptr<World> LoneChangingRobot(const WorldDef& def) {
  const std::vector<Pose> poses{{5.0, 5.0, 0.3}};
  return std::make_unique<World>(def, poses, [](const ControllerContext&) -> std::unique_ptr<Controller> {
    auto round = std::make_shared<int>(0);
    return std::make_unique<LambdaController>([round](const Perception&) -> Command {
      switch ((*round)++ % 4) {
        case 0:
          return {0.1, 10.0 * kDeg};
        case 1:
          return {0.05, -5.0 * kDeg};
        case 2:
          return {0.0, 0.0};
        default:
          return {0.1, 3.0 * kDeg};
      }
    });
  });
}

/// Steps both worlds `rounds` times; fails at the first round robot 0's position or heading differs
/// by more than `tolerance` (room units, radians).
inline void ExpectSamePath(World& a, World& b, int rounds, double tolerance) {
  for (int round = 1; round <= rounds; ++round) {
    a.Step();
    b.Step();
    const RobotState& p = a.Robots()[0];
    const RobotState& q = b.Robots()[0];
    ASSERT_NEAR(p.x, q.x, tolerance) << "round " << round;
    ASSERT_NEAR(p.y, q.y, tolerance) << "round " << round;
    ASSERT_NEAR(std::remainder(p.heading - q.heading, 2.0 * std::numbers::pi), 0.0, tolerance) << "round " << round;
  }
}

}  // namespace bristle::test
