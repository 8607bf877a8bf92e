// SPDX-License-Identifier: MIT
// `bristle run` with the render options: the background and palette reach the PNG frames (pixels
// checked, not whole images) and viewer.html; anti-aliasing 1 and the default both draw; bad
// colours and names exit 2 naming the key.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bristle/render/heatmap.h"
#include "bristle/render/render.h"
#include "support/files.h"
#include "support/process.h"

namespace {

namespace fs = std::filesystem;
using bristle::render::Rgba;

using bristle::test::ReadFile;
using Result = bristle::test::Output;

std::string Show(Rgba c) {
  char text[16];
  std::snprintf(text, sizeof text, "#%02x%02x%02x%02x", c.r, c.g, c.b, c.a);
  return text;
}

bool Near(Rgba a, Rgba b, int tolerance = 2) {
  return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance && std::abs(a.b - b.b) <= tolerance;
}

// One scripted robot standing still at the centre of a 10 x 10 room, heading +x, body 0.25 (the paper's).
const std::string kOneRobot =
    "behavior.name = \"scripted\"\nrounds = 2\n[behavior.params]\nspeed = 0.0\nturn_deg = 0.0\n"
    "[[placement.robots]]\nx = 5.0\ny = 5.0\nheading_deg = 0.0\n";

class CliRender : public bristle::test::TempDirTest {
 protected:
  CliRender() : TempDirTest("bristle-cli-render") {}
  void SetUp() override {
    TempDirTest::SetUp();
    Write("one.toml", kOneRobot);
  }

  // Runs bristle with `args` (shell words, split without a shell) in the test folder; stderr captured.
  Result Bristle(const std::string& args) {
    Result result = bristle::test::RunCaptured(BRISTLE_BINARY, bristle::test::Words(args), m_dir);
    fs::remove(m_dir / "stdout.txt");
    fs::remove(m_dir / "stderr.txt");
    return result;
  }

  // Pixel of `image` (800 x 800, the default size) under room point (x, y).
  static Rgba PixelAt(const bristle::render::Image& image, double x, double y) {
    bristle::render::Scene scene;  // room 10, robot 0.25: only the layout matters
    bristle::render::FrameStyle style;
    style.width = image.width;
    style.height = image.height;
    const bristle::render::Point p = bristle::render::RoomToPixel(scene, style, {x, y});
    return image.At(static_cast<int>(p.x), static_cast<int>(p.y));
  }
};

TEST_F(CliRender, BackgroundAndPaletteReachTheFramesAndTheViewer) {
  const Rgba background{32, 48, 64, 255};
  const Rgba arrow{0, 200, 255, 255};
  for (const char* antialias : {"", " --antialias 1", " --antialias 16"}) {
    SCOPED_TRACE(std::string("options:") + antialias);
    fs::remove_all(m_dir / "o");
    const Result r =
        Bristle(std::string("run one.toml --out o --frames --viewer --quiet --every 1 --background '#203040'"
                            " --set 'render.palette.scripted=\"#00c8ff\"'") +
                antialias);
    ASSERT_EQ(r.code, 0) << r.err;
    const bristle::render::Image frame = bristle::render::ReadPng(m_dir / "o" / "frames" / "frame_000000.png");
    ASSERT_EQ(frame.width, 800);
    ASSERT_EQ(frame.height, 800);
    // The floor far from the robot, and a margin pixel outside the walls.
    EXPECT_TRUE(Near(PixelAt(frame, 2.0, 8.0), background)) << Show(PixelAt(frame, 2.0, 8.0));
    EXPECT_TRUE(Near(frame.At(2, 799), background)) << Show(frame.At(2, 799));
    // Inside the arrowhead (0.3 r ahead of the centre, on the axis; r = 0.125): the arrow colour.
    EXPECT_TRUE(Near(PixelAt(frame, 5.0 + 0.3 * 0.125, 5.0), arrow)) << Show(PixelAt(frame, 5.0 + 0.3 * 0.125, 5.0));
    const std::string html = ReadFile(m_dir / "o" / "viewer.html");
    EXPECT_NE(html.find("\"background\":\"#203040\""), std::string::npos);
    EXPECT_NE(html.find("\"#00c8ff\""), std::string::npos);
  }
}

TEST_F(CliRender, AntialiasingChangesEdgesOnly) {
  ASSERT_EQ(Bristle("run one.toml --out a1 --frames --quiet --antialias 1").code, 0);
  ASSERT_EQ(Bristle("run one.toml --out a4 --frames --quiet").code, 0);
  const bristle::render::Image off = bristle::render::ReadPng(m_dir / "a1" / "frames" / "frame_000000.png");
  const bristle::render::Image on = bristle::render::ReadPng(m_dir / "a4" / "frames" / "frame_000000.png");
  ASSERT_EQ(off.pixels.size(), on.pixels.size());
  EXPECT_NE(off.pixels, on.pixels);  // the default (4 samples) softens the edges
  const Rgba scripted = bristle::render::Palette{}.For(bristle::Status::Scripted);
  EXPECT_TRUE(Near(PixelAt(off, 5.0 + 0.3 * 0.125, 5.0), scripted));
  EXPECT_TRUE(Near(PixelAt(on, 5.0 + 0.3 * 0.125, 5.0), scripted));
  EXPECT_TRUE(Near(PixelAt(on, 2.0, 8.0), Rgba{255, 255, 255, 255}));
}

TEST_F(CliRender, BadColourOrNameExitsTwoNamingTheKey) {
  Result r = Bristle("run one.toml --out o --frames --quiet --background '#12345g'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("render.background"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("#rrggbb"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(m_dir / "o"));

  std::ofstream(m_dir / "bad.toml") << kOneRobot << "[render.palette]\nleadr = \"#d62728\"\n";
  for (const char* command : {"validate bad.toml", "run bad.toml --out o --quiet"}) {
    r = Bristle(command);
    EXPECT_EQ(r.code, 2) << command;
    EXPECT_NE(r.err.find("bad.toml:11:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("render.palette.leadr"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("did you mean 'leader'"), std::string::npos) << r.err;
  }
  r = Bristle("run one.toml --out o --quiet --antialias 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("render.antialias"), std::string::npos) << r.err;
}

}  // namespace

// --contacts also writes contacts.png at the frame size, warm where robots touched each other.
TEST_F(CliRender, ContactsWritesTheHeatMapAtTheFrameSize) {
  const Result r = Bristle("run contact_demo --out c --contacts --quiet --size 320x240");
  ASSERT_EQ(r.code, 0) << r.err;
  const bristle::render::Image png = bristle::render::ReadPng(m_dir / "c" / "contacts.png");
  EXPECT_EQ(png.width, 320);
  EXPECT_EQ(png.height, 240);
  // The map is the image above its colour scale (contact_demo has no obstacles).
  bristle::render::Image heat = png;
  heat.height = 240 - bristle::render::HeatMapScaleHeight(240, false);
  heat.pixels.resize(static_cast<std::size_t>(heat.width) * static_cast<std::size_t>(heat.height) * 4);
  EXPECT_NE(ReadFile(m_dir / "c" / "summary.json").find("\"contacts.png\""), std::string::npos);
  // The first robot-robot contact of contacts.csv: begin_round,end_round,a,b,kind,peak_impulse,x,y,approach_speed.
  std::istringstream csv(ReadFile(m_dir / "c" / "contacts.csv"));
  std::string line;
  std::getline(csv, line);
  bool found = false;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 9u) << line;
    if (cells[4] != "robot") continue;
    const Rgba at = PixelAt(heat, std::stod(cells[6]), std::stod(cells[7]));
    EXPECT_GT(at.r, at.b + 60) << Show(at) << " at " << cells[6] << ", " << cells[7];
    found = true;
    break;
  }
  EXPECT_TRUE(found) << "contact_demo has robot-robot contacts";
  EXPECT_EQ(PixelAt(heat, 5.0, 9.5), (Rgba{255, 255, 255, 255})) << "no contact near the top middle";
}

// --contact-rings marks touching bodies in the frames; without it the frames have no ring colour.
TEST_F(CliRender, ContactRingsMarkTouchingRobotsInFrames) {
  ASSERT_EQ(Bristle("run contact_demo --out on --frames --every 120 --quiet --contact-rings").code, 0);
  ASSERT_EQ(Bristle("run contact_demo --out off --frames --every 120 --quiet").code, 0);
  const bristle::render::Image on = bristle::render::ReadPng(m_dir / "on" / "frames" / "frame_000001.png");
  const bristle::render::Image off = bristle::render::ReadPng(m_dir / "off" / "frames" / "frame_000001.png");
  const Rgba ring = bristle::render::FrameStyle{}.contact_ring;
  const auto count = [&](const bristle::render::Image& image) {
    int n = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) n += Near(image.At(x, y), ring, 30) ? 1 : 0;
    return n;
  };
  EXPECT_GT(count(on), 20) << "robots 3 and 4 still touch head-on in round 120";
  EXPECT_EQ(count(off), 0);
  EXPECT_EQ(ReadFile(m_dir / "on" / "frames" / "frame_000000.png"),
            ReadFile(m_dir / "off" / "frames" / "frame_000000.png"))
      << "nothing touches in round 0: the same frame";
}
