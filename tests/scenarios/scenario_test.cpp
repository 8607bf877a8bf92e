// SPDX-License-Identifier: MIT
// The loader: defaults, overrides, and an error naming file, line, key and what is allowed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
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

TEST(ScenarioTest, ThreeLineFileTakesThePaperDefaults) {
  const Scenario s = ParseScenario("behavior.name = \"scripted\"\nrobots = 4\nseed = 7\n", "three.toml");
  EXPECT_EQ(s.name, "three");
  EXPECT_EQ(s.behavior, "scripted");
  EXPECT_EQ(s.robots, 4);
  EXPECT_EQ(s.world.seed, 7u);
  EXPECT_EQ(s.placement_seed, 7u);
  EXPECT_EQ(s.rounds, 3000);
  EXPECT_DOUBLE_EQ(s.world.room_size, 10.0);
  EXPECT_DOUBLE_EQ(s.world.robot.diameter, 0.25);
  EXPECT_DOUBLE_EQ(s.world.robot.max_step, 0.10);
  EXPECT_NEAR(s.world.robot.max_turn, 10.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.world.sensing.sigma, 0.0);
  EXPECT_TRUE(s.world.beacons.empty());
  EXPECT_DOUBLE_EQ(s.params.Real("speed"), 0.1);
  ASSERT_EQ(s.render.panels.size(), 2u);
  EXPECT_EQ(s.render.panels[0].kind, PanelSpec::Kind::Start);
}

TEST(ScenarioTest, DegreesInFilesRadiansInTheWorld) {
  const Scenario s = ParseScenario("behavior.name = \"scripted\"\n[robot]\nmax_turn_deg = 20\n", "t.toml");
  EXPECT_NEAR(s.world.robot.max_turn, 20.0 * std::numbers::pi / 180.0, 1e-15);
}

TEST(ScenarioTest, OverridesWinAndBareWordsAreText) {
  const std::vector<Override> overrides = {ParseSetOption("sensing.sigma=0.05"),
                                           ParseSetOption("behavior.params.speed=0.05"),
                                           ParseSetOption("behavior.name=scripted"), ParseSetOption("room.size = 12")};
  const Scenario s = ParseScenario("behavior.name = \"nonexistent\"\n[sensing]\nsigma = 0.2\n", "t.toml", overrides);
  EXPECT_DOUBLE_EQ(s.world.sensing.sigma, 0.05);
  EXPECT_DOUBLE_EQ(s.params.Real("speed"), 0.05);
  EXPECT_DOUBLE_EQ(s.world.room_size, 12.0);
  EXPECT_EQ(s.sources.at("sensing.sigma").where, "--set sensing.sigma=0.05");
}

TEST(ScenarioTest, MalformedTomlNamesTheLine) {
  const ScenarioError error = ErrorOf("robots = 3\n[room\nsize = 2\n");
  EXPECT_EQ(error.File(), "test.toml");
  EXPECT_EQ(error.Line(), 2);
  EXPECT_NE(std::string(error.what()).find("malformed TOML"), std::string::npos);
}

// toml++ 3.3's whitespace table is undefined behaviour for U+00A1..U+0499 and U+FCE6..U+FEFE; the loader
// refuses those characters where toml++ would test them, and names the place (FirstUnsafeCharacter).
TEST(ScenarioTest, NonAsciiWhereTomlAllowsOnlyAsciiIsRefusedWithItsPlace) {
  const ScenarioError outside = ErrorOf("robots = 3\n  \xC2\xA7 = 2\n");  // U+00A7 as a key
  EXPECT_EQ(outside.Line(), 2);
  EXPECT_EQ(outside.Column(), 3);
  EXPECT_NE(std::string(outside.what()).find("U+00A7 outside a string or comment"), std::string::npos);
  EXPECT_NE(std::string(outside.what()).find("test.toml:2:3"), std::string::npos);

  const ScenarioError start = ErrorOf("\xEF\xB9\xBF# U+FE7F first, as the fuzzer found it\nrobots = 3\n");
  EXPECT_EQ(start.Line(), 1);
  EXPECT_NE(std::string(start.what()).find("U+FE7F"), std::string::npos);

  // marzer/tomlplusplus #190: a line-ending backslash, then a non-ASCII character first on the next line.
  const ScenarioError continued = ErrorOf("behavior.name = \"\"\"\\\n    \xC2\xA7\"\"\"\n");
  EXPECT_EQ(continued.Line(), 2);
  EXPECT_EQ(continued.Column(), 5);
  EXPECT_NE(std::string(continued.what()).find("line-ending backslash"), std::string::npos);

  const ScenarioError escape = ErrorOf("behavior.name = \"a\\ \xC3\xA9\"\n");
  EXPECT_NE(std::string(escape.what()).find("U+00E9 after a backslash"), std::string::npos);

  const ScenarioError not_utf8 = ErrorOf("robots = 3 \xFF\n");
  EXPECT_NE(std::string(not_utf8.what()).find("byte 0xFF"), std::string::npos);

  // A quote inside a bare value opens no string: toml++ scans "0a'..." to its end, testing each
  // character as a possible terminator (the CLI fuzzer found this through --set).
  const ScenarioError bare = ErrorOf("robots = 0a'\xD1\x89'\n");
  EXPECT_EQ(bare.Line(), 1);
  EXPECT_EQ(bare.Column(), 13);
  EXPECT_NE(std::string(bare.what()).find("U+0449 in a bare value"), std::string::npos) << bare.what();
  for (const char* inside :
       {"robots = 1a['\xD1\x89']\n", "robots = [1, 2a\"\xD1\x89\"]\n", "a = {b = 1c'\xD1\x89'}\n"}) {
    EXPECT_NE(std::string(ErrorOf(inside).what()).find("U+0449 in a bare value"), std::string::npos) << inside;
  }
  // A string where an array element starts still holds any character: the scan lets it through.
  EXPECT_NE(std::string(ErrorOf("name = [\"\xD1\x89\", '\xD1\x89']\n").what()).find("must be a string, found an array"),
            std::string::npos);
  const Scenario text = ParseScenario("behavior.name = \"scripted\"\n", "t.toml",
                                      std::vector<Override>{ParseSetOption("name=0a'\xD1\x89'")});
  EXPECT_EQ(text.name, "0a'\xD1\x89'") << "taken as text, never handed to toml++";
}

// A --set value taken as text must be UTF-8 like a file: a stray byte would be written back as a \u escape
// of another character, and the resolved TOML would not load back to the same scenario.
TEST(ScenarioTest, SetValuesThatAreNotUtf8AreRefused) {
  for (const char* bad : {"name=lea\x96" "er", "name=\xC0\xAF", "name=\xED\xA0\x80", "name=\xF4\x90\x80\x80",
                          "name=\xE2\x82"}) {
    const ScenarioError error = ErrorOf("robots = 3\n", {ParseSetOption(bad)});
    EXPECT_EQ(error.Key(), "name") << bad;
    EXPECT_NE(std::string(error.what()).find("not UTF-8 text (byte 0x"), std::string::npos) << error.what();
  }
  const ScenarioError stray = ErrorOf("robots = 3\n", {ParseSetOption("name=lea\x96" "er")});
  EXPECT_NE(std::string(stray.what()).find("byte 0x96 at byte 4 of the value"), std::string::npos) << stray.what();
  const Scenario s = ParseScenario("behavior.name = \"scripted\"\n", "t.toml",
                                   std::vector<Override>{ParseSetOption("name=Schw\xC3\xA4rme-\xF0\x9F\x90\x9C")});
  EXPECT_EQ(s.name, "Schw\xC3\xA4rme-\xF0\x9F\x90\x9C");
  EXPECT_EQ(ParseScenario(ResolvedToml(s), "r.toml").name, s.name);
}

TEST(ScenarioTest, NonAsciiInStringsAndCommentsStillLoads) {
  const Scenario s = ParseScenario(
      "\xEF\xBB\xBF# \xCF\x83 = 0.05 (U+03C3), \xEF\xB9\xBF\nbehavior.name = \"scripted\" # \xC2\xA7\n"
      "robots = 4\n",
      "utf8.toml");
  EXPECT_EQ(s.robots, 4);
  // A quoted key may hold any character: toml++ reads it, and the loader reports the unknown key.
  const ScenarioError quoted = ErrorOf("robots = 3\n\"\xC3\xA9\" = 1\n");
  EXPECT_EQ(quoted.Key(), "\xC3\xA9");
  EXPECT_EQ(std::string(quoted.what()).find("malformed TOML"), std::string::npos);
  // A --set value toml++ cannot scan is text, as any value that is not TOML is.
  const ScenarioError error = ErrorOf("robots = 3\n", {ParseSetOption("behavior.name=Schw\xC3\xA4rme")});
  EXPECT_NE(std::string(error.what()).find("Schw\xC3\xA4rme"), std::string::npos);
}

TEST(ScenarioTest, UnknownKeySuggestsTheNearest) {
  const ScenarioError error = ErrorOf("behavior.name = \"scripted\"\n\n[robot]\ndiamter = 0.3\n");
  EXPECT_EQ(error.Key(), "robot.diamter");
  EXPECT_EQ(error.Line(), 4);
  EXPECT_EQ(error.Suggestion(), "robot.diameter");
  EXPECT_NE(std::string(error.what()).find("test.toml:4:"), std::string::npos) << error.what();
  EXPECT_EQ(ErrorOf("robts = 3\n").Suggestion(), "robots");
  EXPECT_EQ(ErrorOf("diameter = 0.3\n").Suggestion(), "robot.diameter");
}

TEST(ScenarioTest, UnknownBehaviorParameterSuggestsTheNearest) {
  const ScenarioError error = ErrorOf("behavior.name = \"scripted\"\n[behavior.params]\nsped = 0.05\n");
  EXPECT_EQ(error.Key(), "behavior.params.sped");
  EXPECT_EQ(error.Line(), 3);
  EXPECT_EQ(error.Suggestion(), "speed");
}

TEST(ScenarioTest, UnknownBehaviorListsTheRegisteredOnes) {
  const ScenarioError error = ErrorOf("behavior.name = \"scriptd\"\n");
  EXPECT_EQ(error.Key(), "behavior.name");
  EXPECT_EQ(error.Suggestion(), "scripted");
  EXPECT_NE(error.Allowed().find("scripted"), std::string::npos);
}

TEST(ScenarioTest, WrongTypeSaysWhatIsAllowed) {
  const ScenarioError error = ErrorOf("behavior.name = \"scripted\"\nrobots = \"many\"\n");
  EXPECT_EQ(error.Key(), "robots");
  EXPECT_EQ(error.Line(), 2);
  EXPECT_NE(error.Problem().find("must be an integer"), std::string::npos);
  EXPECT_NE(error.Allowed().find("[1, 1000000]"), std::string::npos);
  EXPECT_EQ(ErrorOf("behavior.name = \"scripted\"\nrobots = 2.5\n").Key(), "robots");
  EXPECT_EQ(ErrorOf("behavior.name = \"scripted\"\n[behavior.params]\nspeed = \"fast\"\n").Key(),
            "behavior.params.speed");
}

TEST(ScenarioTest, OutOfRangeValuesAreErrors) {
  EXPECT_EQ(ErrorOf("behavior.name = \"scripted\"\nrobots = 0\n").Key(), "robots");
  EXPECT_EQ(ErrorOf("behavior.name = \"scripted\"\n[sensing]\nsigma = -0.1\n").Key(), "sensing.sigma");
  EXPECT_EQ(ErrorOf("behavior.name = \"scripted\"\n[robot]\ndiameter = 6\n").Key(), "robot.diameter");
  EXPECT_EQ(ErrorOf("behavior.name = \"scripted\"\n[robot]\nmax_step = 2\n").Key(), "robot.max_step");
  EXPECT_EQ(ErrorOf("behavior.name = \"scripted\"\n[behavior.params]\nspeed = 5\n").Key(), "behavior.params.speed");
  const ScenarioError error = ErrorOf("behavior.name = \"scripted\"\n", {ParseSetOption("sensing.sigma=-1")});
  EXPECT_EQ(error.File(), "--set sensing.sigma=-1");
  EXPECT_EQ(error.Line(), 0);
}

TEST(ScenarioTest, TooManyRobotsForTheRoom) {
  const ScenarioError error = ErrorOf("behavior.name = \"scripted\"\nrobots = 5000\n");
  EXPECT_EQ(error.Key(), "robots");
  EXPECT_EQ(error.Line(), 2);
  EXPECT_NE(error.Problem().find("cannot fit"), std::string::npos);
}

TEST(ScenarioTest, ListedPlacementSetsTheSwarm) {
  const Scenario s = ParseScenario(
      "behavior.name = \"scripted\"\n"
      "[[placement.robots]]\nx = 1\ny = 2\nheading_deg = 90\n"
      "[[placement.robots]]\nx = 3.5\ny = 2\n",
      "t.toml");
  EXPECT_EQ(s.robots, 2);
  ASSERT_EQ(s.poses.size(), 2u);
  EXPECT_NEAR(s.poses[0].heading, std::numbers::pi / 2.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.poses[1].x, 3.5);
  EXPECT_EQ(InitialPoses(s).size(), 2u);
}

TEST(ScenarioTest, ListedPlacementIsChecked) {
  const std::string two = "behavior.name = \"scripted\"\n[[placement.robots]]\nx = 1\ny = 1\n[[placement.robots]]\n";
  EXPECT_EQ(ErrorOf(two + "x = 1.1\ny = 1\n").Key(), "placement.robots[1]");               // overlap
  EXPECT_EQ(ErrorOf(two + "x = 10\ny = 5\n").Key(), "placement.robots[1].x");              // outside
  EXPECT_EQ(ErrorOf(two + "x = 5\ny = 5\nheadng_deg = 3\n").Suggestion(), "heading_deg");  // misspelt
  EXPECT_EQ(ErrorOf("robots = 3\n" + two + "x = 5\ny = 5\n").Key(), "robots");             // count
}

TEST(ScenarioTest, FieldFollowsTheBehaviorsCircle) {
  const Scenario s =
      ParseScenario("behavior.name = \"scripted\"\n[field]\nenabled = true\nx = 4\nradius = 2\n", "t.toml");
  ASSERT_EQ(s.world.beacons.size(), 1u);
  EXPECT_EQ(s.world.beacons[0].name, "P");
  EXPECT_DOUBLE_EQ(s.world.beacons[0].x, 4.0);
  EXPECT_DOUBLE_EQ(s.world.beacons[0].y, 5.0);
  EXPECT_DOUBLE_EQ(s.world.beacons[0].ring_radius, 2.0);
  EXPECT_EQ(ErrorOf("behavior.name = \"scripted\"\n[field]\nenabled = true\nx = 11\n").Key(), "field.x");
}

TEST(ScenarioTest, PanelsTakeRoundsAndEvents) {
  const Scenario s = ParseScenario(
      "behavior.name = \"scripted\"\n[render]\npanels = [\"start\", 40, \"success\", \"end\"]\n", "t.toml");
  ASSERT_EQ(s.render.panels.size(), 4u);
  EXPECT_EQ(s.render.panels[1].kind, PanelSpec::Kind::Round);
  EXPECT_EQ(s.render.panels[1].round, 40);
  EXPECT_EQ(s.render.panels[2].kind, PanelSpec::Kind::Success);
  EXPECT_EQ(ErrorOf("behavior.name = \"scripted\"\n[render]\npanels = [\"sucess\"]\n").Suggestion(), "success");
}

TEST(ScenarioTest, PanelsNameTheBehaviorsEventsWithShifts) {
  const Scenario s = ParseScenario(
      "behavior.name = \"follow_leader\"\n[render]\npanels = [\"start\", \"first_close-10\", \"first_close + 3\", "
      "\"second_close\", 40, \"end - 2\"]\n",
      "t.toml");
  ASSERT_EQ(s.render.panels.size(), 6u);
  EXPECT_EQ(s.render.panels[1].kind, PanelSpec::Kind::Event);
  EXPECT_EQ(s.render.panels[1].event, "first_close");
  EXPECT_EQ(s.render.panels[1].offset, -10);
  EXPECT_EQ(s.render.panels[2].offset, 3);
  EXPECT_EQ(s.render.panels[3].event, "second_close");
  EXPECT_EQ(s.render.panels[4].kind, PanelSpec::Kind::Round);
  EXPECT_EQ(s.render.panels[5].kind, PanelSpec::Kind::End);
  EXPECT_EQ(s.render.panels[5].offset, -2);
  std::vector<std::string> texts;
  for (const PanelSpec& panel : s.render.panels) texts.push_back(PanelText(panel));
  EXPECT_EQ(texts,
            (std::vector<std::string>{"start", "first_close-10", "first_close+3", "second_close", "40", "end-2"}));
  // The resolved scenario writes them back in the same syntax.
  const Scenario again = ParseScenario(ResolvedToml(s), "again.toml");
  ASSERT_EQ(again.render.panels.size(), 6u);
  EXPECT_EQ(again.render.panels[1].offset, -10);
  EXPECT_EQ(again.render.panels[2].event, "first_close");
}

TEST(ScenarioTest, PanelEventsAreTheBehaviorsOwnAndBadShiftsAreErrors) {
  const ScenarioError unknown = ErrorOf("behavior.name = \"follow_leader\"\n[render]\npanels = [\"frist_close\"]\n");
  EXPECT_EQ(unknown.Key(), "render.panels");
  EXPECT_EQ(unknown.Line(), 3);
  EXPECT_EQ(unknown.Suggestion(), "first_close");
  for (const char* name : {"start", "end", "success", "first_close", "second_close"}) {
    EXPECT_NE(unknown.Allowed().find(name), std::string::npos) << name;
  }
  EXPECT_EQ(unknown.Allowed().find("half_on_circle"), std::string::npos)
      << "the circle's events are not follow_leader's";
  // The shift examples name this behavior's own events, not another's.
  EXPECT_EQ(unknown.Allowed().find("part2"), std::string::npos) << unknown.Allowed();
  const ScenarioError scripted = ErrorOf("behavior.name = \"scripted\"\n[render]\npanels = [\"first_close\"]\n");
  EXPECT_EQ(scripted.Allowed().find("first_close"), std::string::npos) << scripted.Allowed();
  EXPECT_NE(scripted.Allowed().find("\"end-5\""), std::string::npos) << scripted.Allowed();
  for (const char* bad : {"\"part2\"", "\"start-1\"", "\"end+1\"", "\"first_close-1001\"", "\"first_close+0\"",
                          "\"first close\"", "\"first_close-\"", "\"first_close-2x\"", "-3", "1.5"}) {
    const ScenarioError error =
        ErrorOf(std::string("behavior.name = \"follow_leader\"\n[render]\npanels = [\"start\", ") + bad + "]\n");
    EXPECT_EQ(error.Key(), "render.panels") << bad;
    EXPECT_EQ(error.Line(), 3) << bad;
  }
  for (const char* behavior : {"circle", "com_rendezvous", "rendezvous_leader"}) {
    std::vector<std::string> names;
    for (const FigureEvent& event : PanelEventsOf(behavior)) names.push_back(event.name);
    EXPECT_GT(names.size(), 3u) << behavior;
    EXPECT_EQ(names[0], "start");
  }
  const Scenario circle = ParseScenario(
      "behavior.name = \"circle\"\n[render]\npanels = [\"part2+2\", \"all_aware\", \"first_aware\"]\n", "c.toml");
  EXPECT_EQ(circle.render.panels[0].event, "part2");
}

TEST(ScenarioTest, ResolvedTomlLoadsBackToTheSameScenario) {
  const Scenario first = ParseScenario(
      "behavior.name = \"scripted\"\nrobots = 5\nseed = 3\n[sensing]\nsigma = 0.05\n"
      "[behavior.params]\ntable = [[10, 0.05, 5]]\n[render]\npanels = [\"start\", 12]\n",
      "first.toml");
  const std::string text = ResolvedToml(first);
  const Scenario second = ParseScenario(text, "second.toml");
  EXPECT_EQ(ResolvedToml(second), text);
  EXPECT_EQ(second.name, "first");
  EXPECT_EQ(second.params.Table("table").at(0).at(2), 5.0);
  EXPECT_EQ(ResolvedJson(first)["sensing"]["sigma"], 0.05);
}

TEST(ScenarioTest, SetOptionNeedsAnEqualsSign) {
  EXPECT_THROW(ParseSetOption("robots"), ScenarioError);
  EXPECT_THROW(ParseSetOption("=3"), ScenarioError);
  const ScenarioError error = ErrorOf("behavior.name = \"scripted\"\n", {ParseSetOption("robot.diamter=0.3")});
  EXPECT_EQ(error.Suggestion(), "robot.diameter");
  EXPECT_EQ(error.File(), "--set robot.diamter=0.3");
}

TEST(ScenarioTest, RenderColoursAndAntialias) {
  const Scenario defaults = ParseScenario("behavior.name = \"scripted\"\n", "t.toml");
  EXPECT_EQ(defaults.render.background, "#ffffff");
  EXPECT_TRUE(defaults.render.palette.empty());
  EXPECT_EQ(defaults.render.antialias, 4);

  const Scenario s = ParseScenario(
      "behavior.name = \"scripted\"\n[render]\nbackground = \"#203040\"\nantialias = 9\n"
      "[render.palette]\nleader = \"#d62728\"\nring = \"#7878C880\"\n",
      "t.toml", std::vector<Override>{ParseSetOption("render.palette.searching=#ABCDEF")});
  EXPECT_EQ(s.render.background, "#203040");
  EXPECT_EQ(s.render.antialias, 9);
  ASSERT_EQ(s.render.palette.size(), 3u);
  EXPECT_EQ(s.render.palette.at("leader"), "#d62728");
  EXPECT_EQ(s.render.palette.at("ring"), "#7878C880");
  EXPECT_EQ(s.render.palette.at("searching"), "#ABCDEF");  // a bare --set value is text
  EXPECT_EQ(s.sources.at("render.palette.leader").line, 6);

  // render.palette.background is the background.
  const Scenario b = ParseScenario("behavior.name = \"scripted\"\nrender.palette.background = \"#000000\"\n", "t.toml");
  EXPECT_EQ(b.render.background, "#000000");
  EXPECT_TRUE(b.render.palette.empty());

  // The resolved scenario keeps them and loads back to the same text.
  const std::string text = ResolvedToml(s);
  EXPECT_NE(text.find("background = \"#203040\""), std::string::npos) << text;
  EXPECT_NE(text.find("[render.palette]"), std::string::npos) << text;
  EXPECT_EQ(ResolvedToml(ParseScenario(text, "again.toml")), text);
}

TEST(ScenarioTest, BadColourNamesKeyLineAndForms) {
  const ScenarioError error = ErrorOf("behavior.name = \"scripted\"\n[render]\nbackground = \"#12345g\"\n");
  EXPECT_EQ(error.Key(), "render.background");
  EXPECT_EQ(error.Line(), 3);
  EXPECT_NE(error.Allowed().find("#rrggbb"), std::string::npos) << error.what();
  EXPECT_NE(std::string(error.what()).find("test.toml:3:"), std::string::npos) << error.what();
  for (const char* bad :
       {"\"ffffff\"", "\"#fff\"", "\"#ff ff ff\"", "\"#1234567\"", "\"#-12345\"", "16777215", "\"\""}) {
    EXPECT_EQ(ErrorOf(std::string("behavior.name = \"scripted\"\nrender.palette.wall = ") + bad + "\n").Key(),
              "render.palette.wall")
        << bad;
  }
  const ScenarioError option =
      ErrorOf("behavior.name = \"scripted\"\n", {{"render.background", "\"#zz0000\"", "--background #zz0000"}});
  EXPECT_EQ(option.File(), "--background #zz0000");
  EXPECT_EQ(option.Key(), "render.background");
}

TEST(ScenarioTest, UnknownPaletteNameSuggestsTheNearest) {
  const ScenarioError error = ErrorOf("behavior.name = \"scripted\"\n\n[render.palette]\nleadr = \"#d62728\"\n");
  EXPECT_EQ(error.Key(), "render.palette.leadr");
  EXPECT_EQ(error.Line(), 4);
  EXPECT_EQ(error.Suggestion(), "leader");
  EXPECT_NE(error.Allowed().find("on_circle"), std::string::npos) << error.what();
  EXPECT_EQ(ErrorOf("behavior.name = \"scripted\"\nrender.palette = \"#d62728\"\n").Key(), "render.palette");
  EXPECT_EQ(ErrorOf("behavior.name = \"scripted\"\nrender.palete.leader = \"#d62728\"\n").Suggestion(),
            "render.palette");
  // Both spellings of the background at once is ambiguous.
  EXPECT_EQ(
      ErrorOf("behavior.name = \"scripted\"\n[render]\nbackground = \"#000000\"\npalette.background = \"#ffffff\"\n")
          .Key(),
      "render.palette.background");
}

TEST(ScenarioTest, AntialiasIsASquareSampleCount) {
  for (const int good : {1, 4, 9, 16}) {
    EXPECT_EQ(ParseScenario("behavior.name = \"scripted\"\nrender.antialias = " + std::to_string(good) + "\n", "t.toml")
                  .render.antialias,
              good);
  }
  for (const char* bad : {"0", "2", "3", "17", "4.0", "\"4\""}) {
    const ScenarioError error = ErrorOf(std::string("behavior.name = \"scripted\"\nrender.antialias = ") + bad + "\n");
    EXPECT_EQ(error.Key(), "render.antialias") << bad;
    EXPECT_EQ(error.Line(), 2) << bad;
  }
}

TEST(ScenarioTest, NormalSamplerIsBoxMullerUnlessZigguratIsAsked) {
  EXPECT_EQ(ParseScenario("behavior.name = \"scripted\"\n", "t.toml").world.sensing.normal_sampler,
            NormalSampler::BoxMuller);
  EXPECT_EQ(ParseScenario("behavior.name = \"scripted\"\n[sensing]\nnormal_sampler = \"ziggurat\"\n", "t.toml")
                .world.sensing.normal_sampler,
            NormalSampler::Ziggurat);
  const ScenarioError error = ErrorOf("behavior.name = \"scripted\"\n[sensing]\nnormal_sampler = \"zigurat\"\n");
  EXPECT_EQ(error.Key(), "sensing.normal_sampler");
  EXPECT_EQ(error.Line(), 3);
  const std::string message = error.what();
  EXPECT_NE(message.find("\"box_muller\" or \"ziggurat\""), std::string::npos) << message;
  EXPECT_NE(message.find("ziggurat"), std::string::npos) << message;
}

TEST(ScenarioTest, PhysicsRegionsIsOneUnlessAsked) {
  EXPECT_EQ(ParseScenario("behavior.name = \"scripted\"\n", "t.toml").world.physics.regions, 1);
  EXPECT_EQ(ParseScenario("behavior.name = \"scripted\"\n[physics]\nregions = 2\n", "t.toml").world.physics.regions, 2);
  for (const char* bad : {"0", "17", "\"two\"", "1.5"}) {
    const ScenarioError error =
        ErrorOf(std::string("behavior.name = \"scripted\"\n[physics]\nregions = ") + bad + "\n");
    EXPECT_EQ(error.Key(), "physics.regions") << bad;
    EXPECT_EQ(error.Line(), 3) << bad;
    const std::string message = error.what();
    EXPECT_NE(message.find("test.toml"), std::string::npos) << message;
  }
  const std::string message = ErrorOf("behavior.name = \"scripted\"\n[physics]\nregions = 17\n").what();
  EXPECT_NE(message.find("[1, 16]"), std::string::npos) << message;
}

TEST(ScenarioTest, DocsListEveryKey) {
  const std::filesystem::path page = std::filesystem::path(BRISTLE_SOURCE_DIR) / "docs" / "scenarios.md";
  ASSERT_TRUE(std::filesystem::is_regular_file(page)) << "docs/scenarios.md is missing";
  const std::string text = test::ReadFile(page);
  for (const KeySpec& key : ScenarioKeys()) {
    EXPECT_NE(text.find("`" + key.path + "`"), std::string::npos) << key.path << " is not documented";
  }
}

}  // namespace
}  // namespace bristle
