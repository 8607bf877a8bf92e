// SPDX-License-Identifier: MIT
// Builds a world for one of the paper's behaviors, runs it with its evaluator and returns
// the outcome: the integration tests' shared scene builder.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <map>
#include <string>
#include <vector>

#include "bristle/api/params.h"
#include "bristle/behaviors/registry.h"
#include "bristle/engine/observer.h"
#include "bristle/engine/world.h"
#include "bristle/registry/registry.h"

namespace bristle::testing {

/// One run: behavior, swarm size, seed, noise, behavior parameters and round limit.
struct RunSpec {
  std::string behavior;                                        ///< registry name
  int n = 15;                                                  ///< robots
  std::uint64_t seed = 1;                                      ///< placement and noise seed
  double sigma = 0.0;                                          ///< distance noise (room units)
  std::map<std::string, ParamValue, std::less<>> params;       ///< behavior.params
  std::int64_t max_rounds = 2000;                              ///< round limit
  bool beacon = false;                                         ///< add the potential field P at the room centre
  bool leader_at_centre = false;                               ///< put robot 1 at the room centre, heading +x
  std::function<void(const World&)> on_finish;                 ///< called with the world after the run, if set
  NoiseKind noise = NoiseKind::Gaussian;                       ///< distance error model
  double outlier_fraction = 0.0;                               ///< Outlier noise: share of readings replaced by uniform values
};

/// Runs `spec` and returns the evaluator's outcome (rounds run in `rounds`, if given).
inline Outcome RunBehavior(const RunSpec& spec, std::int64_t* rounds = nullptr) {
  const BehaviorInfo* info = FindBehavior(spec.behavior);
  if (info == nullptr) throw std::invalid_argument("no behavior " + spec.behavior);
  const Params params = ResolveParams(info->params, spec.params);
  WorldDef def;
  def.seed = spec.seed;
  def.sensing.sigma = spec.sigma;
  def.sensing.noise = spec.noise;
  def.sensing.outlier_fraction = spec.outlier_fraction;
  if (spec.beacon) {
    BeaconDef p;
    p.ring_radius = params.Has("radius") ? params.Real("radius") : 0.0;
    def.beacons.push_back(p);
  }
  std::vector<Pose> poses = RandomPlacement(def, spec.n, spec.seed);
  if (spec.leader_at_centre) {
    // Move robot 1 to the centre; a robot already there swaps into robot 1's old place.
    const Pose old = poses[0];
    const Pose centre{0.5 * def.room_size, 0.5 * def.room_size, 0.0};
    for (std::size_t i = 1; i < poses.size(); ++i) {
      if (std::hypot(poses[i].x - centre.x, poses[i].y - centre.y) < 1.1 * def.robot.diameter) {
        poses[i] = old;
      }
    }
    poses[0] = centre;
  }
  World world(def, poses, [&](const ControllerContext& context) { return info->make(context, params); });
  auto evaluator = MakeEvaluator(spec.behavior, params, def);
  Observer* observers[] = {evaluator.get()};
  const std::int64_t ran = RunRounds(world, spec.max_rounds, observers);
  if (rounds != nullptr) *rounds = ran;
  if (spec.on_finish) spec.on_finish(world);
  return evaluator->Result();
}

/// The value of metric `name` in `outcome` (NaN when absent).
inline double MetricOf(const Outcome& outcome, const std::string& name) {
  for (const auto& [key, value] : outcome.metrics) {
    if (key == name) return value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace bristle::testing
