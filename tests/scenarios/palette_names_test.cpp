// SPDX-License-Identifier: MIT
// The loader checks render.palette names and colour texts itself (bristle_scenarios does not
// link the renderer); these tests keep its copy equal to the renderer's.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "bristle/render/render.h"
#include "bristle/scenarios/scenario.h"

namespace bristle {
namespace {

TEST(ScenarioPalette, NamesEqualTheRenderersPaletteColorNames) {
  const std::span<const std::string> loader = PaletteNames();
  EXPECT_EQ(std::vector<std::string>(loader.begin(), loader.end()), render::PaletteColorNames());
  render::Palette palette;
  for (const std::string& name : loader) EXPECT_NE(render::PaletteColor(palette, name), nullptr) << name;
}

TEST(ScenarioPalette, ColourTextsAreWhatParseColorReads) {
  for (const char* text : {"#ffffff", "#000000", "#D62728", "#d62728ff", "#7878c828", "#aBcDeF", "#12345g", "#1234567",
                           "ffffff", "#fff", "", "#", "#+12345", "#-12345", " #ffffff", "#ffffff ", "#0x1234", "#ff ff ff",
                           "#gggggggg", "#ffffffff0"}) {
    EXPECT_EQ(IsColorText(text), render::ParseColor(text).has_value()) << "'" << text << "'";
  }
}

TEST(ScenarioPalette, EveryPaletteNameLoads) {
  for (const std::string& name : PaletteNames()) {
    const Scenario s =
        ParseScenario("behavior.name = \"scripted\"\nrender.palette." + name + " = \"#102030\"\n", "t.toml");
    if (name == "background") {
      EXPECT_EQ(s.render.background, "#102030");
    } else {
      EXPECT_EQ(s.render.palette.at(name), "#102030") << name;
    }
  }
}

}  // namespace
}  // namespace bristle
