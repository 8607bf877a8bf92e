// SPDX-License-Identifier: MIT
// The physics limit of a run: the same Box2D bodies, walls, joints, substeps, force caps and
// no-reverse ratchet as bristle::World, driven by the commands a World run actually issued,
// and nothing else (no sensing, radio, controllers or contact log). Bench-only.
//
// It copies world.cpp's Box2D set-up and Move(). A copy can drift from the original, so
// Matches() compares the replica's bodies bit for bit with a World's after replaying its
// commands (World::StateHash against the same hash of the replica's bodies); the benchmark
// refuses to report a ratio when they differ.
#pragma once

#include <box2d/box2d.h>

#include <cstdint>
#include <span>
#include <vector>

#include "bristle/engine/world.h"

namespace bristle::bench {

/// Bare Box2D twin of a World (same definition and poses), stepped by recorded commands.
class PhysicsReplica {
 public:
  /// Builds walls, bodies, control bodies and joints exactly as World does for `def` and `poses`.
  PhysicsReplica(const WorldDef& def, std::span<const Pose> poses);
  PhysicsReplica(const PhysicsReplica&) = delete;
  PhysicsReplica& operator=(const PhysicsReplica&) = delete;

  /// One round of World::Move with these commands (one per robot, already clamped).
  void Round(std::span<const Command> commands);
  /// World::StateHash's hash of the replica's bodies (position, angle, velocities, bit for bit).
  std::uint64_t StateHash() const;

 private:
  WorldDef m_def;
  b2World m_physics{b2Vec2(0.0F, 0.0F)};
  std::vector<b2Body*> m_bodies;
  std::vector<b2Body*> m_controls;
  std::vector<b2FrictionJoint*> m_joints;
};

/// The commands of every round of a World run: rounds[r][i] is robot i's command in round r + 1.
using CommandLog = std::vector<std::vector<Command>>;

/// Steps `world` `rounds` times and returns the commands its robots moved by.
CommandLog RecordCommands(World& world, int rounds);

}  // namespace bristle::bench
