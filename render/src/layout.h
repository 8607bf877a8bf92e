// SPDX-License-Identifier: MIT
// Where the room sits in an image: shared by the GL drawing, text placement and RoomToPixel.
#pragma once

#include <algorithm>
#include <cmath>

#include "bristle/render/scene.h"
#include "bristle/render/style.h"

namespace bristle::render::detail {

/// The square room centred in the image, walls drawn just outside it.
struct Layout {
  double scale = 1.0;     ///< pixels per room unit
  double originX = 0.0;   ///< pixel x of room x = 0
  double originY = 0.0;   ///< pixel y of room y = room_size (the top edge; image y grows downwards)
  double side = 0.0;      ///< room side (pixels)
  double wall = 2.0;      ///< wall thickness (pixels)
  double roomSize = 10.0; ///< room side (room units)

  /// Pixel position of a room point (image y grows downwards, room y upwards).
  Point ToPixel(double x, double y) const { return {originX + x * scale, originY + (roomSize - y) * scale}; }
};

/// Layout of `scene` in an image of `style`'s size.
inline Layout MakeLayout(const Scene& scene, const FrameStyle& style) {
  Layout layout;
  const double shortSide = static_cast<double>(std::min(style.width, style.height));
  // The wall is sized from the image first so that the margin can hold it whatever the room.
  const double provisional = shortSide * 0.96;
  double wall = style.wall_thickness > 0.0 ? style.wall_thickness * provisional / scene.room_size
                                           : std::max(2.0, 0.006 * provisional);
  wall = std::min(wall, shortSide * 0.1);
  const double margin = std::ceil(wall) + std::max(3.0, std::round(0.01 * shortSide));
  layout.side = std::max(1.0, shortSide - 2.0 * margin);
  layout.roomSize = scene.room_size > 0.0 ? scene.room_size : 1.0;
  layout.scale = layout.side / layout.roomSize;
  layout.originX = (style.width - layout.side) / 2.0;
  layout.originY = (style.height - layout.side) / 2.0;
  layout.wall = wall;
  return layout;
}

}  // namespace bristle::render::detail
