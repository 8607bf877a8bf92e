// SPDX-License-Identifier: MIT
// [[obstacles]], room.shape and sensing.occlusion in scenario files: per-shape fields, errors at the line (the
// loader's and the engine's), --set obstacles.NAME.FIELD / obstacles[K].FIELD, and the resolved text (unchanged
// for a scenario without them).
#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "bristle/scenarios/scenario.h"
#include "bristle/scenarios/setup.h"
#include "support/files.h"

namespace bristle {
namespace {

ScenarioError ErrorOf(const std::string& text, std::vector<Override> overrides = {}) {
  try {
    ParseScenario(text, "test.toml", overrides);
  } catch (const ScenarioError& error) {
    return error;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return ScenarioError("", "", 0, 0, "", "", "", "");
}

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A box named door, a circle named pillar, an unnamed polygon and an unnamed wall ([[obstacles]] at lines 3, 12, 19, 24).
const std::string kDoorway =
    "behavior.name = \"scripted\"\n"
    "robots = 4\n"
    "[[obstacles]]\n"                        // 3
    "shape = \"box\"\n"                      // 4
    "x = 5.0\n"                              // 5
    "y = 5.0\n"                              // 6
    "width = 2.0\n"                          // 7
    "height = 0.2\n"                         // 8
    "angle_deg = 90\n"                       // 9
    "name = \"door\"\n"                      // 10
    "\n"                                     // 11
    "[[obstacles]]\n"                        // 12
    "shape = \"circle\"\n"                   // 13
    "x = 2\n"                                // 14
    "y = 2\n"                                // 15
    "radius = 0.5\n"                         // 16
    "name = \"pillar\"\n"                    // 17
    "\n"                                     // 18
    "[[obstacles]]\n"                        // 19
    "shape = \"polygon\"\n"                  // 20
    "x = 8\n"                                // 21
    "y = 8\n"                                // 22
    "points = [[0, 0], [1, 0], [0.5, 1]]\n"  // 23
    "[[obstacles]]\n"                        // 24
    "shape = \"wall\"\n"                     // 25
    "points = [[0, 9], [3, 9], [3, 10]]\n";  // 26

TEST(ObstaclesTest, TablesBecomeTheWorldsObstacles) {
  const Scenario s = ParseScenario(kDoorway, "door.toml");
  ASSERT_EQ(s.world.obstacles.size(), 4u);
  const ObstacleDef& box = s.world.obstacles[0];
  EXPECT_EQ(box.shape, ObstacleShape::Box);
  EXPECT_DOUBLE_EQ(box.width, 2.0);
  EXPECT_DOUBLE_EQ(box.height, 0.2);
  EXPECT_NEAR(box.angle, std::numbers::pi / 2.0, 1e-15);  // degrees in the file, radians in the world
  EXPECT_EQ(box.name, "door");
  EXPECT_EQ(s.world.obstacles[1].shape, ObstacleShape::Circle);
  EXPECT_DOUBLE_EQ(s.world.obstacles[1].radius, 0.5);
  const ObstacleDef& polygon = s.world.obstacles[2];
  EXPECT_EQ(polygon.shape, ObstacleShape::Polygon);
  ASSERT_EQ(polygon.points.size(), 3u);
  EXPECT_DOUBLE_EQ(polygon.points[2][0], 0.5);
  EXPECT_TRUE(polygon.name.empty());
  EXPECT_EQ(ObstacleName(s.world.obstacles, 2), "obstacle-3");
  EXPECT_EQ(s.world.obstacles[3].shape, ObstacleShape::Wall);
  EXPECT_EQ(s.world.obstacles[3].points.size(), 3u);
  EXPECT_EQ(s.world.room_shape, RoomShape::Square);
  EXPECT_FALSE(s.world.sensing.occlusion);
  EXPECT_EQ(s.sources.at("obstacles[0].width").line, 7);
  EXPECT_EQ(s.sources.at("obstacles[1]").line, 12);  // a table's [[obstacles]] line
  EXPECT_EQ(InitialPoses(s).size(), 4u);             // random placement keeps clear of them
}

TEST(ObstaclesTest, RoomShapeAndOcclusion) {
  const Scenario s = ParseScenario(
      "behavior.name = \"scripted\"\n[room]\nshape = \"circle\"\n[sensing]\nocclusion = true\n", "r.toml");
  EXPECT_EQ(s.world.room_shape, RoomShape::Circle);
  EXPECT_TRUE(s.world.sensing.occlusion);
  const ScenarioError error = ErrorOf("behavior.name = \"scripted\"\n[room]\nshape = \"circel\"\n");
  EXPECT_EQ(error.Key(), "room.shape");
  EXPECT_EQ(error.Line(), 3);
  EXPECT_EQ(error.Suggestion(), "circle");
  EXPECT_TRUE(Has(error.Allowed(), "\"square\"")) << error.Allowed();
  EXPECT_EQ(ErrorOf("behavior.name = \"scripted\"\n[sensing]\nocclusion = 1\n").Key(), "sensing.occlusion");
}

TEST(ObstaclesTest, EachShapeTakesOnlyItsFields) {
  const std::string head = "behavior.name = \"scripted\"\n[[obstacles]]\n";
  // A field of another shape: named, with the shapes that take it and this shape's list.
  ScenarioError error = ErrorOf(head + "shape = \"box\"\nx = 1\ny = 1\nwidth = 1\nheight = 1\nradius = 0.5\n");
  EXPECT_EQ(error.File(), "test.toml");
  EXPECT_EQ(error.Key(), "obstacles[0].radius");
  EXPECT_EQ(error.Line(), 8);
  EXPECT_TRUE(Has(error.Problem(), "a box has no radius (only circle obstacles do)")) << error.what();
  EXPECT_EQ(error.Allowed(), "a box takes shape, x, y, width, height, angle_deg, name");
  // A wall's points are room coordinates: no x.
  error = ErrorOf(head + "shape = \"wall\"\nx = 1\npoints = [[0, 1], [2, 1]]\n");
  EXPECT_EQ(error.Key(), "obstacles[0].x");
  EXPECT_EQ(error.Allowed(), "a wall takes shape, points, name");
  // A misspelt field: the nearest of this shape's.
  error = ErrorOf(head + "shape = \"box\"\nx = 1\ny = 1\nwidh = 1\nheight = 1\n");
  EXPECT_EQ(error.Key(), "obstacles[0].widh");
  EXPECT_EQ(error.Suggestion(), "width");
  // A required field missing: the table's line.
  error = ErrorOf(head + "shape = \"box\"\nx = 1\ny = 1\nwidth = 1\n");
  EXPECT_EQ(error.Key(), "obstacles[0].height");
  EXPECT_EQ(error.Line(), 2);
  EXPECT_TRUE(Has(error.Problem(), "a box needs height")) << error.what();
  error = ErrorOf(head + "shape = \"circle\"\nx = 1\ny = 1\n");
  EXPECT_EQ(error.Key(), "obstacles[0].radius");
  error = ErrorOf(head + "shape = \"polygon\"\nx = 1\n");
  EXPECT_EQ(error.Key(), "obstacles[0].points");
  // No shape, a bad shape, sizes <= 0, a malformed point, not a table.
  EXPECT_EQ(ErrorOf(head + "x = 1\n").Key(), "obstacles[0].shape");
  error = ErrorOf(head + "shape = \"cirlce\"\n");
  EXPECT_EQ(error.Suggestion(), "circle");
  EXPECT_EQ(error.Allowed(), "\"box\", \"circle\", \"polygon\", \"wall\"");
  error = ErrorOf(head + "shape = \"circle\"\nx = 1\ny = 1\nradius = 0\n");
  EXPECT_EQ(error.Key(), "obstacles[0].radius");
  EXPECT_EQ(error.Line(), 6);
  EXPECT_EQ(error.Allowed(), "a number > 0 (room units)");
  error = ErrorOf(head + "shape = \"wall\"\npoints = [[0, 1], [2]]\n");
  EXPECT_EQ(error.Key(), "obstacles[0].points");
  EXPECT_TRUE(Has(error.Problem(), "[x, y]")) << error.what();
  EXPECT_EQ(ErrorOf("behavior.name = \"scripted\"\nobstacles = 3\n").Key(), "obstacles");
  EXPECT_EQ(ErrorOf("behavior.name = \"scripted\"\nobstacles = [1]\n").Key(), "obstacles[0]");
  // The second table counts from 0 too, as the engine's keys do.
  error = ErrorOf(head + "shape = \"circle\"\nx = 1\ny = 1\nradius = 1\n[[obstacles]]\nshape = \"box\"\n");
  EXPECT_EQ(error.Key(), "obstacles[1].x");
  EXPECT_EQ(error.Line(), 7);
}

TEST(ObstaclesTest, EngineRefusalsComeBackAtTheLine) {
  const std::string head = "behavior.name = \"scripted\"\nrobots = 2\n";
  // Not convex: the points line (the engine's key obstacles[0].points).
  ScenarioError error = ErrorOf(head +
                                "[[obstacles]]\nshape = \"polygon\"\nx = 5\ny = 5\n"
                                "points = [[0, 0], [2, 0], [1, 0.2], [1, 2]]\n");
  EXPECT_EQ(error.Key(), "obstacles[0].points");
  EXPECT_EQ(error.Line(), 7);
  EXPECT_TRUE(Has(error.Problem(), "not convex")) << error.what();
  EXPECT_TRUE(Has(error.Allowed(), "a polygon takes shape, x, y, angle_deg, points, name")) << error.Allowed();
  // A taken name: the second name's line.
  error = ErrorOf(head +
                  "[[obstacles]]\nshape = \"circle\"\nx = 1\ny = 1\nradius = 0.2\nname = \"p\"\n"
                  "[[obstacles]]\nshape = \"circle\"\nx = 3\ny = 1\nradius = 0.2\nname = \"p\"\n");
  EXPECT_EQ(error.Key(), "obstacles[1].name");
  EXPECT_EQ(error.Line(), 14);
  // Wholly outside the room: the table (the engine names no field).
  error = ErrorOf(head + "[[obstacles]]\nshape = \"circle\"\nx = 20\ny = 1\nradius = 0.2\n");
  EXPECT_EQ(error.Key(), "obstacles[0]");
  EXPECT_EQ(error.Line(), 3);
  EXPECT_TRUE(Has(error.Problem(), "wholly outside the room")) << error.what();
  // Wall-only physics options with obstacles: the option's line.
  error =
      ErrorOf(head + "[physics]\nlazy_joints = true\n[[obstacles]]\nshape = \"circle\"\nx = 2\ny = 2\nradius = 1\n");
  EXPECT_EQ(error.Key(), "physics.lazy_joints");
  EXPECT_EQ(error.Line(), 4);
  EXPECT_EQ(ErrorOf(head + "[physics]\nregions = 2\n[room]\nshape = \"circle\"\n").Key(), "physics.regions");
  // A name of the form obstacle-K is refused unless it is the obstacle's own (which the resolved text writes).
  const Scenario own = ParseScenario(head +
                                         "[[obstacles]]\nshape = \"circle\"\nx = 2\ny = 2\nradius = 1\n"
                                         "name = \"obstacle-1\"\n",
                                     "t.toml");
  EXPECT_TRUE(own.world.obstacles[0].name.empty());
  EXPECT_EQ(
      ErrorOf(head + "[[obstacles]]\nshape = \"circle\"\nx = 2\ny = 2\nradius = 1\nname = \"obstacle-2\"\n").Key(),
      "obstacles[0].name");
}

TEST(ObstaclesTest, AListedRobotOnAnObstacleIsNamedAtItsLine) {
  const Scenario s = ParseScenario(
      "behavior.name = \"scripted\"\n"
      "[[obstacles]]\nshape = \"circle\"\nx = 5\ny = 5\nradius = 1\nname = \"pillar\"\n"
      "[[placement.robots]]\nx = 1\ny = 1\n"
      "[[placement.robots]]\nx = 5.5\ny = 5\n",  // line 11
      "t.toml");
  try {
    BuildWorld(s);
    ADD_FAILURE() << "a robot on the pillar was placed";
  } catch (const ScenarioError& error) {
    EXPECT_EQ(error.Key(), "placement.robots[1]");
    EXPECT_EQ(error.File(), "t.toml");
    EXPECT_EQ(error.Line(), 11);
    EXPECT_TRUE(Has(error.what(), "obstacles[0] (pillar)")) << error.what();
  }
}

TEST(ObstaclesTest, SetOneFieldByNameOrPosition) {
  const std::vector<Override> overrides = {ParseSetOption("obstacles.door.width=0.5"),
                                           ParseSetOption("obstacles[1].x=3"),
                                           ParseSetOption("obstacles.obstacle-3.angle_deg=45")};
  const Scenario s = ParseScenario(kDoorway, "door.toml", overrides);
  EXPECT_DOUBLE_EQ(s.world.obstacles[0].width, 0.5);
  EXPECT_DOUBLE_EQ(s.world.obstacles[1].x, 3.0);
  EXPECT_NEAR(s.world.obstacles[2].angle, std::numbers::pi / 4.0, 1e-15);
  EXPECT_EQ(s.sources.at("obstacles[0].width").where, "--set obstacles.door.width=0.5");
  EXPECT_EQ(s.sources.at("obstacles[0].height").line, 8);  // the rest still the file's
  // A whole obstacle replaced by an inline table.
  const Scenario replaced = ParseScenario(kDoorway, "door.toml",
                                          {{ParseSetOption("obstacles.pillar={shape = \"box\", x = 2, y = 2, "
                                                           "width = 1, height = 1}")}});
  EXPECT_EQ(replaced.world.obstacles[1].shape, ObstacleShape::Box);
  EXPECT_TRUE(replaced.world.obstacles[1].name.empty());
  // Errors name the option, the key and what is allowed.
  ScenarioError error = ErrorOf(kDoorway, {ParseSetOption("obstacles.dor.width=0.5")});
  EXPECT_EQ(error.File(), "--set obstacles.dor.width=0.5");
  EXPECT_EQ(error.Line(), 0);
  EXPECT_EQ(error.Key(), "obstacles.dor.width");
  EXPECT_EQ(error.Suggestion(), "door");
  EXPECT_EQ(error.Allowed(), "an obstacle's name: door, pillar, obstacle-3, obstacle-4");
  error = ErrorOf(kDoorway, {ParseSetOption("obstacles[4].x=1")});
  EXPECT_EQ(error.Allowed(), "obstacles[0] .. obstacles[3] (K from 0)");
  error = ErrorOf(kDoorway, {ParseSetOption("obstacles[x].x=1")});
  EXPECT_TRUE(Has(error.Problem(), "K a whole number")) << error.what();
  error = ErrorOf(kDoorway, {ParseSetOption("obstacles.door.width.x=1")});
  EXPECT_TRUE(Has(error.Problem(), "one field name")) << error.what();
  // A field the shape does not take: the file's check, placed at the option.
  error = ErrorOf(kDoorway, {ParseSetOption("obstacles.door.radius=1")});
  EXPECT_EQ(error.Key(), "obstacles[0].radius");
  EXPECT_EQ(error.File(), "--set obstacles.door.radius=1");
  EXPECT_EQ(error.Allowed(), "a box takes shape, x, y, width, height, angle_deg, name");
  error = ErrorOf(kDoorway, {ParseSetOption("obstacles.door.width=0")});
  EXPECT_EQ(error.Key(), "obstacles[0].width");
  EXPECT_EQ(error.File(), "--set obstacles.door.width=0");
  // No obstacles to set.
  error = ErrorOf("behavior.name = \"scripted\"\n", {ParseSetOption("obstacles.door.width=1")});
  EXPECT_TRUE(Has(error.Problem(), "no [[obstacles]]")) << error.what();
  // The whole array from the command line (what Python's set={"obstacles": [...]} sends).
  const Scenario whole = ParseScenario(
      "behavior.name = \"scripted\"\n", "t.toml",
      {{ParseSetOption("obstacles=[{shape = \"circle\", x = 5, y = 5, radius = 1, name = \"pillar\"}]")}});
  ASSERT_EQ(whole.world.obstacles.size(), 1u);
  EXPECT_EQ(whole.world.obstacles[0].name, "pillar");
}

TEST(ObstaclesTest, ResolvedTextListsThemAndLoadsBack) {
  const Scenario s = ParseScenario(kDoorway + "[room]\nshape = \"circle\"\n[sensing]\nocclusion = true\n", "door.toml");
  const std::string text = ResolvedToml(s);
  EXPECT_TRUE(Has(text, "[[obstacles]]")) << text;
  EXPECT_TRUE(Has(text, "name = \"obstacle-3\"")) << text;  // the resolved name
  EXPECT_TRUE(Has(text, "shape = \"circle\"")) << text;
  EXPECT_TRUE(Has(text, "occlusion = true")) << text;
  const Scenario again = ParseScenario(text, "again.toml");
  EXPECT_EQ(ResolvedToml(again), text);
  ASSERT_EQ(again.world.obstacles.size(), 4u);
  EXPECT_TRUE(again.world.obstacles[2].name.empty());
  const nlohmann::json json = ResolvedJson(s);
  ASSERT_EQ(json["obstacles"].size(), 4u);
  EXPECT_EQ(json["obstacles"][0]["name"], "door");
  EXPECT_DOUBLE_EQ(json["obstacles"][0]["angle_deg"].get<double>(), 90.0);
  EXPECT_FALSE(json["obstacles"][0].contains("radius"));
  EXPECT_EQ(json["obstacles"][3]["points"].size(), 3u);
  EXPECT_EQ(json["room"]["shape"], "circle");
  // Without them the text has none of the new keys.
  const std::string plain = ResolvedToml(ParseScenario("behavior.name = \"scripted\"\n", "p.toml"));
  EXPECT_FALSE(Has(plain, "obstacles")) << plain;
  EXPECT_FALSE(Has(plain, "occlusion")) << plain;
  EXPECT_FALSE(Has(plain, "shape")) << plain;
}

// The shipped scenarios' resolved text (so their sweep fingerprints, and the resume of older sweep folders) is the
// bytes it was before obstacles, room shapes and occlusion: tests/scenarios/resolved/ holds `bristle validate`'s text
// from before the change (the follow_leader ones regenerated when its robust variant gained the leader tracker, which
// changes its decisions, so older sweep folders of it must not resume).
TEST(ObstaclesTest, ShippedScenariosResolveAsBefore) {
  const std::filesystem::path source(BRISTLE_SOURCE_DIR);
  int compared = 0;
  for (const auto& entry : std::filesystem::directory_iterator(source / "tests" / "scenarios" / "resolved")) {
    const std::filesystem::path shipped = source / "scenarios" / entry.path().filename();
    ASSERT_TRUE(std::filesystem::is_regular_file(shipped)) << shipped;
    EXPECT_EQ(ResolvedToml(LoadScenarioFile(shipped)), test::ReadFile(entry.path())) << shipped;
    ++compared;
  }
  EXPECT_GE(compared, 6);
}

}  // namespace
}  // namespace bristle
