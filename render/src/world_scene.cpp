// SPDX-License-Identifier: MIT
// The one place that reads a World into a Scene.
#include "bristle/render/render.h"

namespace bristle::render {

Scene SceneFromWorld(const World& world, const TrailBuffer* trails) {
  Scene scene;
  const WorldDef& def = world.Def();
  scene.room_size = def.room_size;
  scene.robot_diameter = def.robot.diameter;
  scene.round = world.Round();
  const auto robots = world.Robots();
  scene.robots.reserve(robots.size());
  for (const RobotState& robot : robots) scene.robots.push_back({robot.x, robot.y, robot.heading, robot.status});
  scene.beacons.reserve(def.beacons.size());
  for (const BeaconDef& beacon : def.beacons)
    scene.beacons.push_back({beacon.name, beacon.x, beacon.y, beacon.ring_radius, beacon.ring_band});
  if (trails != nullptr && trails->Length() > 0) scene.trails = trails->Trails();
  return scene;
}

}  // namespace bristle::render
