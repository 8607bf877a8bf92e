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

// A 400 x 400 map of the paper's 10 x 10 room.
HeatMapStyle Square400() {
  HeatMapStyle style;
  style.width = 400;
  style.height = 400;
  return style;
}

WorldDef PaperRoom() {
  WorldDef def;
  def.room_size = 10.0;
  return def;
}

TEST(render_HeatMap, TheScaleSaysWhatTheShadesMeanInContactsPerUnitArea) {
  const HeatMapStyle style = Square400();
  const WorldDef def = PaperRoom();
  std::vector<ContactEvent> contacts(20, At(ContactKind::Robot, 2.0, 2.0));
  contacts.push_back(At(ContactKind::Wall, 8.0, 8.0));
  HeatMapScale scale;
  ContactHeatMap(def, contacts, {}, style, &scale);
  // A smudge of radius 0.125 holds one contact: its centre is 3 / (pi 0.125^2) = 61.1 contacts per unit area.
  EXPECT_NEAR(scale.robot.single, 3.0 / (3.14159265358979 * 0.125 * 0.125), 1e-6);
  EXPECT_TRUE(scale.robot.any);
  EXPECT_LE(scale.robot.peak, 20.0 * scale.robot.single);
  EXPECT_GE(scale.robot.peak, 18.0 * scale.robot.single)
      << "20 contacts at one point, read at the nearest pixel centre";
  EXPECT_TRUE(scale.wall.any);
  EXPECT_LE(scale.wall.peak, scale.wall.single);
  EXPECT_FALSE(scale.obstacle.any);
  // Doubling the contacts doubles the peak: two maps read on one scale.
  contacts.insert(contacts.end(), 20, At(ContactKind::Robot, 2.0, 2.0));
  HeatMapScale doubled;
  ContactHeatMap(def, contacts, {}, style, &doubled);
  EXPECT_NEAR(doubled.robot.peak, 2.0 * scale.robot.peak, 1e-6 * scale.robot.peak);
}

TEST(render_HeatMap, ContactsPngHasItsColourScaleUnderTheMap) {
  HeatMapStyle style = Square400();
  const WorldDef def = PaperRoom();
  const std::vector<ContactEvent> contacts(5, At(ContactKind::Robot, 5.0, 5.0));
  const Image image = ContactHeatMapWithScale(def, contacts, {}, style);
  ASSERT_EQ(image.width, 400);
  ASSERT_EQ(image.height, 400);
  // Somewhere in the bottom rows the robot-robot ramp ends in its darkest shade, and the wall ramp (no contacts) is
  // blank; the map above is the plain heat map of a shorter image.
  bool hot = false;
  for (int y = 300; y < 400 && !hot; ++y) {
    for (int x = 0; x < 400 && !hot; ++x) hot = image.At(x, y) == style.robot_hot;
  }
  EXPECT_TRUE(hot) << "the robot-robot scale reaches robot_hot";
  bool wall_hot = false;
  for (int y = 300; y < 400; ++y) {
    for (int x = 0; x < 400; ++x) wall_hot = wall_hot || image.At(x, y) == style.wall_hot;
  }
  EXPECT_FALSE(wall_hot) << "no wall contacts: the wall scale has no dark end";
  HeatMapStyle shorter = style;
  shorter.height = 400 - HeatMapScaleHeight(400, false);
  EXPECT_EQ(HeatMapScaleHeight(400, false), 13 + 2 * 13 + 6) << "rows of 400 / 30 pixels";
  const Image map = ContactHeatMap(def, contacts, {}, shorter);
  for (int y = 0; y < shorter.height; y += 37) {
    for (int x = 0; x < 400; x += 41) EXPECT_EQ(image.At(x, y), map.At(x, y)) << x << "," << y;
  }
  style.height = 40;
  EXPECT_THROW(ContactHeatMapWithScale(def, contacts, {}, style), RenderError) << "no room for the map";
}

TEST(render_HeatMap, SizeOutsideTheRangeIsARenderError) {
  HeatMapStyle style;
  style.width = 8;
  EXPECT_THROW(ContactHeatMap(10.0, {}, {}, style), RenderError);
}

}  // namespace
}  // namespace bristle::render
