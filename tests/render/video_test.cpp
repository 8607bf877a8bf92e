// SPDX-License-Identifier: MIT
// Video through ffmpeg: run only when ffmpeg is installed (the set-up script installs it).
#include <gtest/gtest.h>

#include <filesystem>

#include "render_test_support.h"
#include "support/process.h"

namespace bristle::render {
namespace {

void WriteVideo(const std::filesystem::path& path, int frames) {
  FrameStyle style = test::SmallStyle(120);
  style.height = 90;
  VideoSink sink({path, 10.0}, style.width, style.height);
  Renderer renderer;
  for (int i = 0; i < frames; ++i) sink.Push(renderer.Render(test::OneRobot(0.3 * i), style));
  sink.Finish();
  EXPECT_EQ(sink.Frames(), frames);
}

TEST(render_Video, WritesMp4AndGifThroughAPipe) {
  if (!FindFfmpeg()) GTEST_SKIP() << "ffmpeg is not on PATH; install it (apt-get install ffmpeg) to test video";
  const auto dir = std::filesystem::temp_directory_path() / test::Cat("bristle_video_", ::getpid());
  std::filesystem::remove_all(dir);
  for (const char* name : {"run.mp4", "run.gif"}) {
    const auto path = dir / name;
    WriteVideo(path, 12);
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    EXPECT_GT(std::filesystem::file_size(path), 100u);
    EXPECT_FALSE(std::filesystem::exists(dir / test::Cat(".", name, ".part")));
    // ffprobe comes with ffmpeg (the same Debian package); its output files go beside the videos.
    EXPECT_EQ(bristle::test::CountVideoFrames(path, dir), 12) << name;
  }
  std::filesystem::remove_all(dir);
}

TEST(render_Video, MissingFfmpegIsAClearError) {
  EXPECT_FALSE(FindFfmpeg("/nonexistent/ffmpeg"));
  try {
    VideoSink sink({"/tmp/never.mp4", 30.0, 20, "/nonexistent/ffmpeg"}, 64, 64);
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg not found"), std::string::npos) << e.what();
  }
  EXPECT_THROW(VideoSink({"/tmp/never.avi"}, 64, 64), RenderError);
  EXPECT_EQ(VideoFormatFor("a/b.GIF"), VideoFormat::Gif);
  EXPECT_FALSE(VideoFormatFor("a/b.webm"));
}

TEST(render_Video, AbortLeavesNoFile) {
  if (!FindFfmpeg()) GTEST_SKIP() << "ffmpeg is not on PATH; install it (apt-get install ffmpeg) to test video";
  const auto path = std::filesystem::temp_directory_path() / test::Cat("bristle_abort_", ::getpid(), ".mp4");
  {
    VideoSink sink({path}, 64, 64);
    sink.Push(Image::Filled(64, 64, Rgba{255, 0, 0, 255}));
  }  // destroyed without Finish: an aborted run
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path.parent_path() / test::Cat(".", path.filename().string(), ".part")));
}

TEST(render_Video, WrongFrameSizeIsRejected) {
  if (!FindFfmpeg()) GTEST_SKIP() << "ffmpeg is not on PATH; install it (apt-get install ffmpeg) to test video";
  const auto path = std::filesystem::temp_directory_path() / test::Cat("bristle_bad_", ::getpid(), ".mp4");
  VideoSink sink({path}, 64, 64);
  EXPECT_THROW(sink.Push(Image::Filled(32, 32, Rgba{})), RenderError);
  EXPECT_THROW(sink.Finish(), RenderError) << "no frames: nothing written";
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace bristle::render
