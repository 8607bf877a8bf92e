// SPDX-License-Identifier: MIT
// contacts.png's heat map: a contact colours the pixels at its point in its kind's ramp, and only there.
#include <gtest/gtest.h>

#include <vector>

#include "bristle/render/heatmap.h"

namespace bristle::render {
namespace {

ContactEvent At(ContactKind kind, double x, double y) {
  ContactEvent event;
  event.kind = kind;
  event.a = 1;
  event.b = kind == ContactKind::Robot ? 2 : 0;
  event.x = x;
  event.y = y;
  return event;
}

Rgba PixelAtRoom(const Image& image, double room_size, const HeatMapStyle& style, double x, double y) {
  Scene scene;
  scene.room_size = room_size;
  FrameStyle frame;
  frame.width = style.width;
  frame.height = style.height;
  const Point p = RoomToPixel(scene, frame, {x, y});
  return image.At(static_cast<int>(p.x), static_cast<int>(p.y));
}

TEST(render_HeatMap, RobotAndWallContactsColourTheirPointInTheirOwnRamp) {
  HeatMapStyle style;
  style.width = 400;
  style.height = 400;
  const std::vector<ContactEvent> contacts{At(ContactKind::Robot, 3.0, 3.0), At(ContactKind::Wall, 7.0, 7.0)};
  const Image image = ContactHeatMap(10.0, contacts, {}, style);
  ASSERT_EQ(image.width, 400);
  ASSERT_EQ(image.height, 400);

  const Rgba robot = PixelAtRoom(image, 10.0, style, 3.0, 3.0);
  EXPECT_NE(robot, style.background);
  EXPECT_GT(robot.r, robot.b + 60) << "robot-robot contacts are in the warm ramp";
  const Rgba wall = PixelAtRoom(image, 10.0, style, 7.0, 7.0);
  EXPECT_NE(wall, style.background);
  EXPECT_GT(wall.b, wall.r + 60) << "wall contacts are in the cool ramp";
  EXPECT_EQ(PixelAtRoom(image, 10.0, style, 5.0, 8.0), style.background) << "far from every contact: background";
  EXPECT_EQ(PixelAtRoom(image, 10.0, style, 3.5, 3.0), style.background) << "beyond the smudge radius (0.125)";
}

TEST(render_HeatMap, DenserSpotsAreDarkerInTheSameRamp) {
  HeatMapStyle style;
  style.width = 200;
  style.height = 200;
  std::vector<ContactEvent> contacts(20, At(ContactKind::Robot, 2.0, 2.0));
  contacts.push_back(At(ContactKind::Robot, 8.0, 8.0));
  const Image image = ContactHeatMap(10.0, contacts, {}, style);
  const Rgba dense = PixelAtRoom(image, 10.0, style, 2.0, 2.0);
  const Rgba single = PixelAtRoom(image, 10.0, style, 8.0, 8.0);
  EXPECT_LT(dense.g, single.g);
  EXPECT_NE(single, style.background) << "one contact still shows";
}

TEST(render_HeatMap, LeaderPathIsDrawnOverTheMapAndNoPathDrawsNothing) {
  HeatMapStyle style;
  style.width = 300;
  style.height = 300;
  const std::vector<std::vector<Point>> path{{{1.0, 5.0}, {9.0, 5.0}}};
  const Image with = ContactHeatMap(10.0, {}, path, style);
  EXPECT_EQ(PixelAtRoom(with, 10.0, style, 5.0, 5.0), style.path);
  EXPECT_EQ(PixelAtRoom(with, 10.0, style, 5.0, 7.0), style.background);
  const Image without = ContactHeatMap(10.0, {}, {}, style);
  EXPECT_EQ(PixelAtRoom(without, 10.0, style, 5.0, 5.0), style.background);
}

TEST(render_HeatMap, SizeOutsideTheRangeIsARenderError) {
  HeatMapStyle style;
  style.width = 8;
  EXPECT_THROW(ContactHeatMap(10.0, {}, {}, style), RenderError);
}

}  // namespace
}  // namespace bristle::render
