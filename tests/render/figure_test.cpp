// SPDX-License-Identifier: MIT
// Figures: panels laid out in a row or grid, labelled (a), (b) ...
#include <gtest/gtest.h>

#include "bristle/engine/observer.h"
#include "render_test_support.h"

namespace bristle::render {
namespace {

TEST(render_ComposeFigure, GridOfLabelledPanels) {
  const FrameStyle style = test::SmallStyle(100);
  Renderer renderer;
  std::vector<Image> panels;
  for (int i = 0; i < 4; ++i) panels.push_back(renderer.Render(test::OneRobot(i * 1.5), style));
  FigureOptions options;
  options.columns = 2;
  options.gap = 10;
  options.label_height = 14;
  const Image figure = ComposeFigure(panels, options);
  const int strip = 14 + 7;
  EXPECT_EQ(figure.width, 10 + 2 * (100 + 10));
  EXPECT_EQ(figure.height, 10 + 2 * (100 + strip + 10));
  // Panel (d) sits bottom right with its robot in the middle.
  const int x0 = 10 + 110;
  const int y0 = 10 + 100 + strip + 10;
  EXPECT_TRUE(test::Near(figure.At(x0 + 50, y0 + 50), Palette{}.For(Status::Leader)));
  // Each label strip has dark text; the gap between panels does not.
  auto dark = [&](int xa, int ya, int xb, int yb) {
    int n = 0;
    for (int y = ya; y < yb; ++y)
      for (int x = xa; x < xb; ++x) n += figure.At(x, y).r < 100 ? 1 : 0;
    return n;
  };
  EXPECT_GT(dark(10, 10 + 100, 110, 10 + 100 + strip), 10) << "label (a)";
  EXPECT_GT(dark(x0, y0 + 100, x0 + 100, y0 + 100 + strip), 10) << "label (d)";
  EXPECT_EQ(dark(0, 0, figure.width, 10), 0) << "top gap";
}

TEST(render_ComposeFigure, RowAndErrors) {
  const Image panel = Image::Filled(30, 20, Rgba{0, 0, 255, 255});
  const std::vector<Image> row(3, panel);
  FigureOptions options;
  options.labels = false;
  options.gap = 0;
  const Image figure = ComposeFigure(row, options);
  EXPECT_EQ(figure.width, 90);
  EXPECT_EQ(figure.height, 20);
  EXPECT_THROW(ComposeFigure({}, options), RenderError);
  const std::vector<Image> mixed = {panel, Image::Filled(10, 10, Rgba{})};
  EXPECT_THROW(ComposeFigure(mixed, options), RenderError);
}

TEST(render_FigureRecorder, KeepsChosenRoundsAndTheEnd) {
  WorldDef def;
  const auto poses = RandomPlacement(def, 8, 3);
  World world(def, poses, [](const ControllerContext&) { return std::make_unique<test::Cruise>(Status::Aware); });
  FigureRecorder recorder({0, 5, 99}, true);
  Observer* observers[] = {&recorder};
  RunRounds(world, 12, observers);
  ASSERT_EQ(recorder.Scenes().size(), 3u);
  EXPECT_EQ(recorder.Scenes()[0].round, 0);
  EXPECT_EQ(recorder.Scenes()[1].round, 5);
  EXPECT_EQ(recorder.Scenes()[2].round, 12);
  FrameStyle style = test::SmallStyle(120);
  const Image figure = recorder.Compose(style);
  EXPECT_GT(figure.width, 3 * 120);
  EXPECT_LT(figure.height, 2 * 120);
}

}  // namespace
}  // namespace bristle::render
