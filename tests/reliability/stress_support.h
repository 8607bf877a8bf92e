// SPDX-License-Identifier: MIT
// Scenes for the stress and soak runs, built from scenario text like a user's file, and run
// under a WorldChecker.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "bristle/scenarios/scenario.h"
#include "bristle/scenarios/setup.h"
#include "world_check.h"

namespace bristle::reliability {

/// Runs the scenario `text` for its round limit under a WorldChecker; `rounds_run` gets the rounds done.
inline WorldCheckReport RunChecked(const std::string& text, std::int64_t* rounds_run = nullptr) {
  const Scenario scenario = ParseScenario(text, "stress.toml");
  std::unique_ptr<World> world = BuildWorld(scenario);
  WorldChecker checker;
  Observer* const observers[] = {&checker};
  const std::int64_t rounds = RunRounds(*world, scenario.rounds, observers);
  if (rounds_run != nullptr) *rounds_run = rounds;
  return checker.Report();
}

/// The soak scene: `robots` robots circling the beacon with noisy readings, so they never settle.
inline std::string SoakScenario(int robots, std::int64_t rounds, std::uint64_t seed) {
  return "behavior.name = \"circle\"\nrobots = " + std::to_string(robots) + "\nrounds = " + std::to_string(rounds) +
         "\nseed = " + std::to_string(seed) + "\nsensing.sigma = 0.05\n";
}

/// `robots` robots in a grid over the room, each heading straight for the corner (0, 0) at full speed.
inline std::string CornerScenario(int robots, std::int64_t rounds) {
  std::string text = "behavior.name = \"scripted\"\nbehavior.params.speed = 0.1\nbehavior.params.turn_deg = 0\n";
  text += "robots = " + std::to_string(robots) + "\nrounds = " + std::to_string(rounds) + "\n";
  const int side = static_cast<int>(std::ceil(std::sqrt(robots)));
  const double spacing = 8.0 / side;
  for (int i = 0; i < robots; ++i) {
    const double x = 1.5 + spacing * (i % side);
    const double y = 1.5 + spacing * (i / side);
    const double heading = std::atan2(-y, -x) * 180.0 / std::numbers::pi;
    text += "[[placement.robots]]\nx = " + std::to_string(x) + "\ny = " + std::to_string(y) +
            "\nheading_deg = " + std::to_string(heading) + "\n";
  }
  return text;
}

/// A crowd near jamming: `robots` robots placed at random in the 10 x 10 room, driving in tight circles.
inline std::string CrowdScenario(int robots, std::int64_t rounds) {
  return "behavior.name = \"scripted\"\nbehavior.params.speed = 0.1\nbehavior.params.turn_deg = 5\nrobots = " +
         std::to_string(robots) + "\nrounds = " + std::to_string(rounds) + "\n";
}

}  // namespace bristle::reliability
