// SPDX-License-Identifier: MIT
// From a resolved scenario to a running world: poses, controllers, the world itself.
// The CLI, the tests and the benchmarks all build worlds through these.
#pragma once

#include <memory>
#include <vector>

#include "bristle/engine/world.h"
#include "bristle/scenarios/scenario.h"

namespace bristle {

/// The robots' starting poses: the listed ones, or RandomPlacement(world, robots, placement_seed);
/// throws ScenarioError (key "robots", at its line) when the swarm does not fit in the room.
std::vector<Pose> InitialPoses(const Scenario& scenario);

/// Builds each robot's controller from the registry with the scenario's resolved parameters.
ControllerFactory MakeControllerFactory(const Scenario& scenario);

/// The world of `scenario` with its robots placed and controllers built; throws ScenarioError
/// for a placement or parameter the engine rejects.
std::unique_ptr<World> BuildWorld(const Scenario& scenario);

/// The same world with every robot's controller built by `controllers` instead of the scenario's behavior;
/// its context carries the scenario's swarm size, robot limits and radio cap, as the behavior's factory gets them.
std::unique_ptr<World> BuildWorld(const Scenario& scenario, const ControllerFactory& controllers);

}  // namespace bristle
