// SPDX-License-Identifier: MIT
// The Box2D side of a room: the walls, one robot body per robot tied by a friction joint to a
// kinematic control body, and one round of the car force model. World steps its robots with
// it; bench/engine steps the same bodies with it alone to measure the physics limit.
//
// Units. Scenario and API values are in room units and rounds (the paper's). Box2D wants
// bodies of about 0.1-10 m, and its slop (0.005 m) must be small against the 0.01 overlap
// tolerance, so lengths are scaled by kMetersPerUnit = 4 (a robot is 1 m across, the room
// 40 m) and one round lasts one Box2D second. Robot mass is 1.
#pragma once

#include <box2d/box2d.h>

#include <cstdint>
#include <span>
#include <vector>

#include "bristle/api/controller.h"
#include "bristle/engine/defs.h"
#include "grid.h"

namespace bristle::detail {

/// Box2D metres per room unit.
inline constexpr double kMetersPerUnit = 4.0;
/// Fixture tag bit of the walls (robots are tagged index + 1; walls this bit plus their WallSide).
inline constexpr std::uintptr_t kWallTag = std::uintptr_t{1} << 30U;

/// Room units to Box2D metres.
inline b2Vec2 ToBox2d(double x, double y) {
  return {static_cast<float>(x * kMetersPerUnit), static_cast<float>(y * kMetersPerUnit)};
}

/// The Box2D bodies of one room and the car force model that moves them.
class RoomPhysics {
 public:
  /// An empty Box2D world (no gravity, no sleeping).
  RoomPhysics();
  RoomPhysics(const RoomPhysics&) = delete;
  RoomPhysics& operator=(const RoomPhysics&) = delete;

  /// Builds `def`'s room: the four walls (boxes outside it, tagged kWallTag | side), then one
  /// robot per pose (room units, radians) with its control body and joint, tagged index + 1.
  /// Call once, on an empty room.
  void Populate(const WorldDef& def, std::span<const Pose> poses);
  /// One round: moves every robot by its command (one per robot, as the motors realize it).
  void Round(const PhysicsDef& physics, std::span<const Command> commands);
  /// The Box2D world (for the contact listener).
  b2World& Box2d() { return m_world; }
  /// Robot `i`'s pose in room units (x, y) and radians (Box2D's angle, not wrapped).
  Pose PoseOf(std::size_t i) const;
  /// Hash of every robot body's exact position, angle and velocities.
  std::uint64_t StateHash() const;
  /// Robot-rounds moved in closed form so far (physics.adaptive_substeps).
  std::uint64_t FreeRobotRounds() const { return m_freeRobotRounds; }
  /// Robot-rounds moved in closed form that something touched after all (Box2D took them over).
  std::uint64_t AdaptiveMisses() const { return m_adaptiveMisses; }
  /// Robots tied to their control body by a drive joint now (all of them unless physics.lazy_joints).
  std::size_t JointCount() const { return m_world.GetJointCount(); }
  /// Robot-substeps physics.lazy_joints stepped without a joint that touched something anyway (0 if sound).
  std::uint64_t LazyMisses() const { return m_lazyMisses; }
  /// Slack of the free test beyond two radii and twice the round's reach (room units; tests
  /// shrink it to force misses).
  void SetFreeMargin(double margin) { m_freeMargin = margin; }

 private:
  // A robot nothing can touch this round: its body sleeps in Box2D while this state moves.
  struct FreeFlight {
    std::size_t index = 0;
    b2Vec2 centre;       // Box2D metres
    float angle = 0.0F;  // radians
    b2Vec2 velocity;     // metres per second
    float spin = 0.0F;   // radians per second
  };
  void BuildWalls(const WorldDef& def);
  void AddRobot(const WorldDef& def, const Pose& pose);
  // A robot's motion state for the closed-form drive.
  struct Motion {
    float angle = 0.0F;  // radians
    b2Vec2 velocity;     // metres per second
    float spin = 0.0F;   // radians per second
  };
  void Attach(std::size_t i);
  void Detach(std::size_t i);
  void MatchJoints();
  void CountLazyMisses();
  void DriveAlone(Motion& motion, const Command& command, std::size_t i, double dt) const;
  void SplitFree(std::span<const Command> commands);
  void AdvanceFree(bool no_reverse, std::span<const Command> commands, double dt);
  void Land(const FreeFlight& flight);
  void LandFree();
  void Ratchet();
  double m_room = 0.0;      // room side (room units)
  double m_diameter = 0.0;  // robot diameter (room units)
  // Position correction of an overlap moves a Box2D-stepped robot up to ~0.02 a round beyond
  // its speed at the default ten substeps; this is more than twice that.
  double m_freeMargin = 0.05;
  b2World m_world{b2Vec2(0.0F, 0.0F)};
  std::vector<b2Body*> m_bodies;
  std::vector<b2Body*> m_controls;         // null while a lazy joint is not needed
  std::vector<b2FrictionJoint*> m_joints;  // null while a lazy joint is not needed
  std::vector<float> m_maxForce;           // this round's joint caps (Box2D units)
  std::vector<float> m_maxTorque;
  std::vector<std::size_t> m_active;  // robots Box2D steps this round, ascending
  std::vector<FreeFlight> m_free;     // robots moved in closed form this round
  std::vector<double> m_x, m_y;       // round-start centres (room units), for the split
  UniformGrid m_grid;
  std::uint64_t m_freeRobotRounds = 0;
  std::uint64_t m_adaptiveMisses = 0;
  std::uint64_t m_lazyMisses = 0;
};

}  // namespace bristle::detail
