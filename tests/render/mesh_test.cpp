// SPDX-License-Identifier: MIT
// The CPU mesh builder without any GL context: triangle counts, where the vertices of shapes and
// of a robot lie (against RoomToPixel), colours by status and palette, trails fading, contact rings.
#include "bristle/render/mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

namespace bristle::render {
namespace {

constexpr Rgba kRed{200, 10, 20, 255};

Rgba ColorOf(const Vertex& v) { return {v.rgba[0], v.rgba[1], v.rgba[2], v.rgba[3]}; }

double Distance(const Vertex& v, Point c) { return std::hypot(v.x - c.x, v.y - c.y); }

std::vector<Vertex> Slice(const std::vector<Vertex>& all, std::size_t from, std::size_t count) {
  return {all.begin() + static_cast<std::ptrdiff_t>(from), all.begin() + static_cast<std::ptrdiff_t>(from + count)};
}

std::vector<Vertex> SceneVertices(const Scene& scene, const FrameStyle& style = {}, double feather = 0.0) {
  Mesh mesh;
  mesh.SetFeather(feather);
  BuildSceneMesh(scene, style, mesh);
  return mesh.Vertices();
}

// The wall: one closed frame, 4 edges of one hard quad each (24 vertices).
constexpr std::size_t kWallVertices = 24;

TEST(render_Mesh, HardPolygonIsAFanOfItsCorners) {
  Mesh mesh;
  mesh.Polygon({{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}}, kRed);
  const std::vector<Vertex>& v = mesh.Vertices();
  ASSERT_EQ(v.size(), 6U);
  const float expected[6][2] = {{0, 0}, {10, 0}, {10, 10}, {0, 0}, {10, 10}, {0, 10}};
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_FLOAT_EQ(v[i].x, expected[i][0]) << i;
    EXPECT_FLOAT_EQ(v[i].y, expected[i][1]) << i;
    EXPECT_EQ(ColorOf(v[i]), kRed) << i;
  }
  mesh.Clear();
  EXPECT_TRUE(mesh.Vertices().empty());
}

TEST(render_Mesh, FeatheredPolygonRampsOnePixelAcrossEachEdge) {
  Mesh mesh;
  mesh.SetFeather(1.0);
  mesh.Polygon({{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}}, kRed);
  const std::vector<Vertex>& v = mesh.Vertices();
  // The fill inset by half a pixel (2 triangles), then a ramp quad along each of the 4 edges.
  ASSERT_EQ(v.size(), 6U + 4U * 6U);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_FLOAT_EQ(std::abs(v[i].x - 5.0f), 4.5f) << i;
    EXPECT_FLOAT_EQ(std::abs(v[i].y - 5.0f), 4.5f) << i;
    EXPECT_EQ(v[i].rgba[3], 255) << i;
  }
  int clear = 0;
  for (std::size_t i = 6; i < v.size(); ++i) {
    const float reach = std::max(std::abs(v[i].x - 5.0f), std::abs(v[i].y - 5.0f));
    if (v[i].rgba[3] == 0) {
      ++clear;
      EXPECT_FLOAT_EQ(reach, 5.5f) << "clear half a pixel outside the edge, vertex " << i;
    } else {
      EXPECT_EQ(v[i].rgba[3], 255) << i;
      EXPECT_FLOAT_EQ(reach, 4.5f) << "opaque half a pixel inside the edge, vertex " << i;
    }
  }
  EXPECT_EQ(clear, 4 * 3);
  // A colour at most 48/255 opaque keeps hard edges (its steps do not show).
  mesh.Clear();
  mesh.Polygon({{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}}, Rgba{1, 2, 3, 48});
  EXPECT_EQ(mesh.Vertices().size(), 6U);
}

TEST(render_Mesh, DiscAndRingVerticesLieOnTheirCircles) {
  Mesh mesh;
  // Radius 20: ceil(pi * sqrt(5 * 20)) = 32 segments, a fan of 30 triangles.
  mesh.Annulus(100.0, 100.0, 0.0, 20.0, kRed);
  ASSERT_EQ(mesh.Vertices().size(), 3U * 30U);
  for (const Vertex& v : mesh.Vertices()) EXPECT_NEAR(Distance(v, {100.0, 100.0}), 20.0, 1e-4);
  mesh.Clear();
  // A ring 18 .. 20: one hard quad per segment, corners one unit along the miter from radius 19.
  mesh.Annulus(100.0, 100.0, 18.0, 20.0, kRed);
  ASSERT_EQ(mesh.Vertices().size(), 32U * 6U);
  const double miter = 1.0 / std::cos(std::numbers::pi / 32.0);
  for (const Vertex& v : mesh.Vertices()) EXPECT_NEAR(std::abs(Distance(v, {100.0, 100.0}) - 19.0), miter, 1e-4);
  mesh.Clear();
  mesh.Annulus(100.0, 100.0, 5.0, 5.0, kRed);       // empty ring
  mesh.Segment({1.0, 1.0}, {1.0, 1.0}, 2.0, kRed);  // zero-length segment
  EXPECT_TRUE(mesh.Vertices().empty());
}

TEST(render_SceneMesh, RobotDiscAndArrowSitAtItsRoomPosition) {
  const FrameStyle style;  // 800 x 800
  Scene scene;
  ASSERT_EQ(SceneVertices(scene, style).size(), kWallVertices);
  for (const double heading : {0.0, std::numbers::pi / 2.0}) {
    SCOPED_TRACE(heading);
    scene.robots = {SceneRobot{5.0, 5.0, heading, Status::Leader}};
    const std::vector<Vertex> all = SceneVertices(scene, style);
    // Body radius 0.125 room units = 9.675 pixels: an outline ring of ceil(pi * sqrt(5 * 9.675)) = 22
    // segments (one quad each), the arrow head (1 triangle) and the shaft (2 triangles).
    ASSERT_EQ(all.size(), kWallVertices + 22U * 6U + 3U + 6U);
    const Point centre = RoomToPixel(scene, style, {5.0, 5.0});
    const double radius = RoomToPixel(scene, style, {5.125, 5.0}).x - centre.x;
    EXPECT_NEAR(radius, 9.675, 1e-9);
    const std::vector<Vertex> outline = Slice(all, kWallVertices, 22 * 6);
    for (const Vertex& v : outline) {
      EXPECT_GE(Distance(v, centre), radius - 1.05);  // the outline is max(1, 0.08 r) = 1 pixel wide
      EXPECT_LE(Distance(v, centre), radius + 0.05);
    }
    const std::vector<Vertex> arrow = Slice(all, kWallVertices + 22 * 6, 9);
    for (const Vertex& v : arrow) EXPECT_LT(Distance(v, centre), radius);
    // The tip, 0.92 r ahead: +x for heading 0; image up (y smaller) for heading pi/2, as the room's y is up.
    const Point tip =
        RoomToPixel(scene, style, {5.0 + 0.92 * 0.125 * std::cos(heading), 5.0 + 0.92 * 0.125 * std::sin(heading)});
    EXPECT_NEAR(arrow[0].x, tip.x, 1e-3);
    EXPECT_NEAR(arrow[0].y, tip.y, 1e-3);
  }
  EXPECT_LT(SceneVertices(scene, style)[kWallVertices + 22 * 6].y, RoomToPixel(scene, style, {5.0, 5.0}).y);
}

TEST(render_SceneMesh, ColoursFollowTheStatusAndThePalette) {
  FrameStyle style;
  style.palette.For(Status::Aware) = Rgba{1, 2, 3, 255};
  for (int s = 0; s < kStatusCount; ++s) {
    const auto status = static_cast<Status>(s);
    SCOPED_TRACE(s);
    Scene scene;
    scene.robots = {SceneRobot{5.0, 5.0, 0.0, status}};
    const std::vector<Vertex> all = SceneVertices(scene, style);
    const Rgba want = style.palette.For(status);
    const Vertex& outline = all[kWallVertices];
    EXPECT_EQ(ColorOf(outline), (Rgba{want.r, want.g, want.b, 89}))
        << "the body outline is the status colour at 35% opacity";
    for (std::size_t i = all.size() - 9; i < all.size(); ++i) {
      EXPECT_EQ(ColorOf(all[i]), want) << i;
    }
  }
  const std::vector<Vertex> walls = SceneVertices(Scene{}, style);
  for (const Vertex& v : walls) EXPECT_EQ(ColorOf(v), style.palette.wall);
}

TEST(render_SceneMesh, TrailsFadeFromTheOldestToTheNewest) {
  const FrameStyle style;
  Scene scene;
  scene.robots = {SceneRobot{4.0, 2.0, 0.0, Status::Searching}};
  const std::size_t without = SceneVertices(scene, style).size();
  scene.trails = {{{2.0, 2.0}, {3.0, 2.0}, {4.0, 2.0}}};
  const std::vector<Vertex> all = SceneVertices(scene, style);
  ASSERT_EQ(all.size(), without + 2U * 6U) << "two segments of one hard quad each";
  const double y = RoomToPixel(scene, style, {2.0, 2.0}).y;
  const double halfWidth = std::max(1.0, 0.18 * 9.675) / 2.0;
  // Alpha 0.15 + 0.85 k / 3 of the trail colour for segment k = 1, 2: 110 and 182 of 255.
  const std::uint8_t alphas[] = {110, 182};
  for (std::size_t k = 0; k < 2; ++k) {
    const double x0 = RoomToPixel(scene, style, {2.0 + static_cast<double>(k), 2.0}).x;
    const double x1 = RoomToPixel(scene, style, {3.0 + static_cast<double>(k), 2.0}).x;
    for (const Vertex& v : Slice(all, kWallVertices + 6 * k, 6)) {
      EXPECT_EQ(ColorOf(v), (Rgba{style.palette.trail.r, style.palette.trail.g, style.palette.trail.b, alphas[k]}))
          << k;
      EXPECT_NEAR(std::abs(v.y - y), halfWidth, 1e-3) << k;
      EXPECT_GE(v.x, x0 - 1e-3) << k;
      EXPECT_LE(v.x, x1 + 1e-3) << k;
    }
  }
}

TEST(render_SceneMesh, ContactRingsOnlyWhenAskedAndLast) {
  FrameStyle style;
  Scene scene;
  scene.robots = {SceneRobot{5.0, 5.0, 0.0, Status::Searching}};
  scene.contacts = {{5.0, 5.125}};
  const std::size_t off = SceneVertices(scene, style).size();
  style.contact_rings = true;
  const std::vector<Vertex> on = SceneVertices(scene, style);
  ASSERT_GT(on.size(), off);
  const Point at = RoomToPixel(scene, style, {5.0, 5.125});
  for (std::size_t i = off; i < on.size(); ++i) {
    EXPECT_EQ(ColorOf(on[i]), style.contact_ring) << i;
    EXPECT_LE(Distance(on[i], at), std::max(4.0, 0.5 * 9.675) + 0.05) << i;
  }
}

}  // namespace
}  // namespace bristle::render
