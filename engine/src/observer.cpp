// SPDX-License-Identifier: MIT
#include "bristle/engine/observer.h"

#include <algorithm>

namespace bristle {

std::int64_t RunRounds(World& world, std::int64_t max_rounds, std::span<Observer* const> observers) {
  if (world.Round() == 0) {
    for (Observer* observer : observers) observer->OnStart(world);
  }
  const std::int64_t first = world.Round();
  while (world.Round() < max_rounds) {
    world.Step();
    for (Observer* observer : observers) observer->OnRound(world);
    if (std::any_of(observers.begin(), observers.end(), [](const Observer* o) { return o->WantsStop(); })) break;
  }
  for (Observer* observer : observers) observer->OnFinish(world);
  return world.Round() - first;
}

}  // namespace bristle
