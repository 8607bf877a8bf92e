// SPDX-License-Identifier: MIT
// The one place that reads a World into a Scene.
#include "bristle/render/render.h"

namespace bristle::render {

Scene SceneFromWorld(const World& world, const TrailBuffer* trails, bool contacts) {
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
  if (contacts && world.Contacts().OpenCount() > 0) {
    // Where they touch now, not where they first did: robots slide along each other and walls.
    for (const ContactEvent& event : world.Contacts().Events()) {
      if (event.end_round >= 0) continue;
      const RobotState& a = robots[event.a - 1];
      if (event.kind == ContactKind::Robot) {
        const RobotState& b = robots[event.b - 1];
        scene.contacts.push_back({(a.x + b.x) / 2.0, (a.y + b.y) / 2.0});
        continue;
      }
      switch (event.wall) {
        case WallSide::Left:
          scene.contacts.push_back({0.0, a.y});
          break;
        case WallSide::Right:
          scene.contacts.push_back({def.room_size, a.y});
          break;
        case WallSide::Bottom:
          scene.contacts.push_back({a.x, 0.0});
          break;
        case WallSide::Top:
          scene.contacts.push_back({a.x, def.room_size});
          break;
      }
    }
  }
  return scene;
}

}  // namespace bristle::render
