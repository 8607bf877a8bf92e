// SPDX-License-Identifier: MIT
// Scenario values at the edges: each is either a clear ScenarioError (naming the key and what is
// allowed) or a scenario that loads and runs with finite results. None may crash, hang or
// allocate without bound.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "bristle/scenarios/scenario.h"
#include "bristle/scenarios/setup.h"
#include "world_check.h"

namespace bristle::reliability {
namespace {

const std::string kBase = "behavior.name = \"com_rendezvous\"\nrobots = 10\nrounds = 50\n";

// The error message for `text` (fails the test when it loads).
std::string ErrorOf(const std::string& text, const std::vector<Override>& overrides = {}) {
  try {
    ParseScenario(text, "edge.toml", overrides);
  } catch (const ScenarioError& error) {
    return error.what();
  }
  ADD_FAILURE() << "loaded without error:\n" << text.substr(0, 200);
  return {};
}

std::string ErrorOfSet(const std::string& set) { return ErrorOf(kBase, {ParseSetOption(set)}); }

// Loads, builds and runs `text`; returns the checker's report.
WorldCheckReport RunEdge(const std::string& text, const std::vector<Override>& overrides = {}) {
  const Scenario scenario = ParseScenario(text, "edge.toml", overrides);
  std::unique_ptr<World> world = BuildWorld(scenario);
  WorldChecker checker;
  Observer* const observers[] = {&checker};
  RunRounds(*world, scenario.rounds, observers);
  return checker.Report();
}

TEST(EdgeInput, HugeSwarmIsRefusedBeforePlacement) {
  EXPECT_NE(ErrorOfSet("robots=1000000").find("cannot fit"), std::string::npos);
  EXPECT_NE(ErrorOfSet("robots=1000001").find("allowed: an integer in [1, 1000000]"), std::string::npos);
  EXPECT_NE(ErrorOfSet("robots=99999999999999999999").find("robots"), std::string::npos);
}

TEST(EdgeInput, TinyAndHugeRooms) {
  EXPECT_NE(ErrorOfSet("room.size=0").find("room.size"), std::string::npos);
  EXPECT_NE(ErrorOfSet("room.size=1e-9").find("robot.diameter"), std::string::npos);
  EXPECT_NE(ErrorOfSet("room.size=1e300").find("allowed: a number in [0, 10000]"), std::string::npos);
  EXPECT_NE(ErrorOfSet("room.size=-5").find("room.size"), std::string::npos);
  // The largest room allowed runs, and every robot stays in it.
  EXPECT_TRUE(RunEdge(kBase, {ParseSetOption("room.size=10000")}).Valid());
  // The smallest room that holds the swarm runs too.
  EXPECT_TRUE(RunEdge("behavior.name = \"scripted\"\nrobots = 1\nrounds = 50\nroom.size = 0.5\n").Valid());
}

TEST(EdgeInput, HugeNoiseRunsWithFiniteResults) {
  const WorldCheckReport report = RunEdge(kBase, {ParseSetOption("sensing.sigma=1e6")});
  EXPECT_TRUE(report.Valid()) << report.first_problem;
  EXPECT_NE(ErrorOfSet("sensing.sigma=1e10").find("sensing.sigma"), std::string::npos);
}

TEST(EdgeInput, ZeroRoundsAndZeroRanges) {
  EXPECT_NE(ErrorOfSet("rounds=0").find("allowed: an integer in [1, 1000000000]"), std::string::npos);
  EXPECT_NE(ErrorOfSet("rounds=-1").find("rounds"), std::string::npos);
  // Ranges of 0 mean unlimited.
  EXPECT_TRUE(RunEdge(kBase, {ParseSetOption("sensing.range=0"), ParseSetOption("radio.range=0")}).Valid());
  // The smallest positive ranges: nobody reads or hears anybody, and the run still finishes.
  EXPECT_TRUE(RunEdge(kBase, {ParseSetOption("sensing.range=1e-9"), ParseSetOption("radio.range=1e-9")}).Valid());
}

TEST(EdgeInput, NanAndInfinityAsText) {
  for (const char* value : {"nan", "+nan", "-nan", "inf", "+inf", "-inf"}) {
    EXPECT_NE(ErrorOfSet(std::string("sensing.sigma=") + value).find("sensing.sigma"), std::string::npos) << value;
    EXPECT_NE(ErrorOf(kBase + "room.size = " + value + "\n").find("edge.toml:4"), std::string::npos) << value;
    EXPECT_NE(ErrorOf(kBase + "[[placement.robots]]\nx = " + value + "\ny = 1\n").find("x"), std::string::npos) << value;
  }
  EXPECT_NE(ErrorOfSet("robots=inf").find("must be an integer"), std::string::npos);
  EXPECT_NE(ErrorOfSet("behavior.params.stop_scale=nan").find("stop_scale"), std::string::npos);
}

TEST(EdgeInput, DuplicateKeys) {
  EXPECT_NE(ErrorOf(kBase + "robots = 11\n").find("edge.toml:4"), std::string::npos);
  EXPECT_NE(ErrorOf(kBase + "[room]\nsize = 5\n[room]\nsize = 6\n").find("malformed TOML"), std::string::npos);
  EXPECT_NE(ErrorOf(kBase + "robot.diameter = 0.2\n[robot]\ndiameter = 0.3\n").find("malformed TOML"), std::string::npos);
}

TEST(EdgeInput, DeeplyNestedTablesAndArrays) {
  std::string dotted = "a";
  for (int i = 0; i < 100'000; ++i) dotted += ".a";
  EXPECT_NE(ErrorOf(dotted + " = 1\n").find("nested more than 64 levels"), std::string::npos);
  std::string headers;
  for (int i = 1; i <= 200; ++i) {
    headers += "[t";
    for (int j = 1; j < i; ++j) headers += ".t";
    headers += "]\n";
  }
  EXPECT_NE(ErrorOf(headers).find("edge.toml:"), std::string::npos);
  std::string inline_tables = "x = ";
  for (int i = 0; i < 250; ++i) inline_tables += "{a.a.a.a.a.a.a.a.a = ";
  inline_tables += "1" + std::string(250, '}') + "\n";
  EXPECT_NE(ErrorOf(inline_tables).find("nested more than 64 levels"), std::string::npos);
  const std::string arrays = "x = " + std::string(100'000, '[') + std::string(100'000, ']') + "\n";
  EXPECT_NE(ErrorOf(arrays).find("malformed TOML"), std::string::npos);
  EXPECT_NE(ErrorOfSet("a" + dotted.substr(0, 400) + "=1").find("nested more than 64 levels"), std::string::npos);
  // Dots inside strings and comments are not nesting.
  EXPECT_NO_THROW(ParseScenario(kBase + "description = \"" + dotted.substr(0, 1000) + "\" # " + dotted.substr(0, 500) +
                                    "\nname = '''\n" + dotted.substr(0, 300) + "\n'''\n",
                                "edge.toml"));
}

TEST(EdgeInput, HugeFileIsRefusedWithoutReadingIt) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("bristle-edge-huge-" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream out(file, std::ios::binary);
    out << kBase;
  }
  std::filesystem::resize_file(file, 100'000'000);  // sparse: 100 MB of zero bytes after the keys
  try {
    LoadScenarioFile(file);
    ADD_FAILURE() << "a 100 MB file loaded";
  } catch (const ScenarioError& error) {
    EXPECT_NE(std::string(error.what()).find("100000000 bytes long; allowed: at most 1048576 bytes"), std::string::npos)
        << error.what();
  }
  std::filesystem::remove(file);
  EXPECT_NE(ErrorOf(kBase + "# " + std::string(2'000'000, 'x') + "\n").find("at most 1048576 bytes"), std::string::npos);
  EXPECT_NE(ErrorOfSet("description=" + std::string(100'000, 'x')).find("at most 65536 bytes"), std::string::npos);
}

TEST(EdgeInput, HugeListsAndCountsAreBounded) {
  // Every fault list names robots by UID: a UID beyond the swarm is an error, not an allocation.
  EXPECT_NE(ErrorOfSet("faults.stuck=[99999999]").find("faults.stuck"), std::string::npos);
  EXPECT_NE(ErrorOfSet("render.panels=[" + std::string("1,", 2) + "1,1,1,1,1,1,1,1]").find("render.panels"),
            std::string::npos);
  EXPECT_NE(ErrorOfSet("render.width=100000").find("render.width"), std::string::npos);
  EXPECT_NE(ErrorOfSet("render.trail=100000000").find("render.trail"), std::string::npos);
}

}  // namespace
}  // namespace bristle::reliability
