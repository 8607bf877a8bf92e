// SPDX-License-Identifier: MIT
// Hand-made scenes and colour checks shared by the render tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>

#include "bristle/render/render.h"

namespace bristle::render::test {

/// Concatenates anything printable (sidesteps a GCC 12 -Wrestrict false positive on "literal" + std::string).
template <class... T>
std::string Cat(const T&... parts) {
  std::ostringstream out;
  (out << ... << parts);
  return out.str();
}

/// Channels differ by at most `tolerance` (anti-aliasing and Mesa versions move edges, not flat fills).
inline bool Near(Rgba a, Rgba b, int tolerance = 6) {
  return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance && std::abs(a.b - b.b) <= tolerance;
}

/// Pixel of `image` under room point (x, y).
inline Rgba PixelAt(const Image& image, const Scene& scene, const FrameStyle& style, double x, double y) {
  const Point p = RoomToPixel(scene, style, {x, y});
  return image.At(static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y)));
}

/// Whether some pixel within `radius` pixels of (x, y) is near `color` (for robots only a few pixels wide).
inline bool AnyNear(const Image& image, Point p, int radius, Rgba color, int tolerance) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = static_cast<int>(std::floor(p.x)) + dx;
      const int y = static_cast<int>(std::floor(p.y)) + dy;
      if (x >= 0 && y >= 0 && x < image.width && y < image.height && Near(image.At(x, y), color, tolerance)) return true;
    }
  return false;
}

/// A 10 x 10 room with one large robot (diameter 2) at the centre, so every check lands far from an edge.
inline Scene OneRobot(double heading, Status status = Status::Leader) {
  Scene scene;
  scene.room_size = 10.0;
  scene.robot_diameter = 2.0;
  scene.robots.push_back({5.0, 5.0, heading, status});
  return scene;
}

/// A small style without text, for pixel checks.
inline FrameStyle SmallStyle(int size = 200) {
  FrameStyle style;
  style.width = size;
  style.height = size;
  style.show_round = false;
  return style;
}

/// A controller that drives straight at half speed and shows `status`.
class Cruise final : public Controller {
 public:
  explicit Cruise(Status status) : m_status(status) {}
  Decision Decide(const Perception&) override { return {{0.05, 0.02}, m_status}; }

 private:
  Status m_status;
};

}  // namespace bristle::render::test
