// SPDX-License-Identifier: MIT
// PNG files read back with libpng at the configured size.
#include <gtest/gtest.h>

#include <filesystem>

#include "render_test_support.h"

namespace bristle::render {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / test::Cat("bristle_render_", name, "_", ::getpid());
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(render_Png, RenderedFrameReadsBackAtItsSize) {
  FrameStyle style = test::SmallStyle();
  style.width = 240;
  style.height = 160;
  const Scene scene = test::OneRobot(0.0);
  const Image image = Renderer().Render(scene, style);
  const auto dir = TempDir("png");
  const auto path = dir / "sub" / "frame.png";
  WritePng(path, image, style.png_compression);
  const Image back = ReadPng(path);
  EXPECT_EQ(back.width, 240);
  EXPECT_EQ(back.height, 160);
  EXPECT_TRUE(test::Near(test::PixelAt(back, scene, style, 5.0, 5.0), style.palette.For(Status::Leader)));
  EXPECT_EQ(back.At(3, 3), image.At(3, 3)) << "lossless";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "sub")) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1) << "no temporary file left behind";
  std::filesystem::remove_all(dir);
}

TEST(render_Png, EveryCompressionLevelDecodesToTheSamePixels) {
  Image image = Image::Filled(37, 23, Rgba{1, 2, 3, 255});
  image.Set(5, 7, Rgba{200, 100, 50, 128});
  const auto dir = TempDir("levels");
  for (int level : {0, 1, 6, 9}) {
    const auto path = dir / test::Cat("l", level, ".png");
    WritePng(path, image, level);
    const Image back = ReadPng(path);
    ASSERT_EQ(back.width, 37);
    ASSERT_EQ(back.height, 23);
    EXPECT_EQ(back.At(5, 7), (Rgba{200, 100, 50, 128}));
    EXPECT_EQ(back.At(0, 0), (Rgba{1, 2, 3, 255}));
  }
  EXPECT_FALSE(EncodePng(image, 1).empty());
  std::filesystem::remove_all(dir);
}

TEST(render_Png, ErrorsNameThePath) {
  const Image image = Image::Filled(4, 4, Rgba{});
  try {
    WritePng("/proc/bristle_cannot_write_here/x.png", image);
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("bristle_cannot_write_here"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadPng("/nonexistent/bristle.png"), RenderError);
  EXPECT_THROW(WritePng("/tmp/x.png", image, 10), RenderError);
}

}  // namespace
}  // namespace bristle::render
