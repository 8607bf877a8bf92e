// SPDX-License-Identifier: MIT
// The outcome of one finished run as JSON: the fields `bristle run`'s summary.json and every record of a
// sweep's runs.jsonl share, built in one place so the two cannot drift apart.
#pragma once

#include <nlohmann/json.hpp>

#include "bristle/engine/world.h"
#include "bristle/scenarios/scenario.h"

namespace bristle {

/// scenario, behavior, robots, seed, noise (room units), rounds, round_limit, success (null without a criterion),
/// success_round (null if none), metrics{name: value, null for NaN}, contacts{robot_robot, robot_wall, jam_rounds},
/// bytes_per_robot_round and wall_seconds (s) of `scenario` run in `world` to `outcome`.
nlohmann::json RunSummary(const Scenario& scenario, const World& world, const Outcome& outcome, double wall_seconds);

}  // namespace bristle
