// SPDX-License-Identifier: MIT
// Small controllers and world builders shared by the engine tests.
#pragma once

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

/// The default definition, with physics.adaptive_substeps on when the environment has
/// BRISTLE_TEST_ADAPTIVE_SUBSTEPS=1 (ctest runs the contact and motion tests both ways).
inline WorldDef Def() {
  WorldDef def;
  const char* flag =
      std::getenv("BRISTLE_TEST_ADAPTIVE_SUBSTEPS");  // NOLINT(concurrency-mt-unsafe): read before any thread starts
  def.physics.adaptive_substeps = flag != nullptr && std::string_view(flag) == "1";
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

}  // namespace bristle::test
