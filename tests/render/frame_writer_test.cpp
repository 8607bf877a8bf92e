// SPDX-License-Identifier: MIT
// Frames of a real (small) run: names, round order, the state they show, and video alongside.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bristle/engine/observer.h"
#include "render_test_support.h"
#include "support/files.h"
#include "support/process.h"

namespace bristle::render {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / test::Cat("bristle_frames_", name, "_", ::getpid());
  std::filesystem::remove_all(dir);
  return dir;
}

std::unique_ptr<World> SmallWorld(Status status = Status::Close) {
  WorldDef def;
  def.beacons.push_back({"P", 5.0, 5.0, 2.0, 0.3});
  const auto poses = RandomPlacement(def, 6, 7);
  return std::make_unique<World>(def, poses,
                                 [status](const ControllerContext&) { return std::make_unique<test::Cruise>(status); });
}

using bristle::test::ReadFile;

TEST(render_FrameWriter, WritesEveryKRoundsInRoundOrderWithTheFinalRound) {
  const auto dir = TempDir("every");
  auto world = SmallWorld();
  FrameWriterOptions options;
  options.folder = dir;
  options.every = 3;
  options.threads = 2;
  options.style.width = 400;
  options.style.height = 400;
  options.style.trail_length = 4;
  const Pose start{world->Robots()[0].x, world->Robots()[0].y, world->Robots()[0].heading};
  FrameWriter writer(options);
  Observer* observers[] = {&writer};
  RunRounds(*world, 10, observers);
  // Rounds 0, 3, 6, 9 and the final 10.
  for (int i = 0; i < 5; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06d.png", i);
    ASSERT_TRUE(std::filesystem::exists(dir / name)) << name;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "frame_000005.png"));
  EXPECT_EQ(ReadFile(dir / "frames.csv"),
            "frame,round,file\n0,0,frame_000000.png\n1,3,frame_000001.png\n2,6,frame_000002.png\n"
            "3,9,frame_000003.png\n4,10,frame_000004.png\n");
  // Frame 0 is the initial placement: robot 1 is where it started, drawn with the status it had
  // before any decision (searching, black).
  const Image first = ReadPng(dir / "frame_000000.png");
  EXPECT_EQ(first.width, 400);
  EXPECT_EQ(first.height, 400);
  Scene scene;
  const Point p = RoomToPixel(scene, options.style, {start.x, start.y});
  EXPECT_TRUE(test::AnyNear(first, p, 1, options.style.palette.For(Status::Searching), 20));
  // The last frame shows the state after round 10, with the status the controller set.
  const Image last = ReadPng(dir / "frame_000004.png");
  const RobotState& robot = world->Robots()[0];
  const Point q = RoomToPixel(scene, options.style, {robot.x, robot.y});
  EXPECT_TRUE(test::AnyNear(last, q, 1, options.style.palette.For(Status::Close), 20));
  EXPECT_FALSE(test::AnyNear(first, q, 1, options.style.palette.For(Status::Close), 20)) << "the robot moved";
  std::filesystem::remove_all(dir);
}

TEST(render_FrameWriter, SubmittedScenesAndBadOptions) {
  const auto dir = TempDir("submit");
  FrameWriterOptions options;
  options.folder = dir;
  options.style = test::SmallStyle(64);
  {
    FrameWriter writer(options);
    for (int i = 0; i < 3; ++i) {
      Scene scene = test::OneRobot(0.0);
      scene.round = 10 * i;
      writer.Submit(scene);
    }
    writer.Finish();
    EXPECT_EQ(writer.FramesQueued(), 3);
    EXPECT_THROW(writer.Submit(Scene{}), RenderError);
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "frame_000002.png"));
  options.every = 0;
  EXPECT_THROW(FrameWriter{options}, RenderError);
  FrameWriterOptions none;
  EXPECT_THROW(FrameWriter{none}, RenderError);
  std::filesystem::remove_all(dir);
}

TEST(render_FrameWriter, MissingFfmpegSaysSoAndStillWritesFrames) {
  const auto dir = TempDir("noffmpeg");
  FrameWriterOptions options;
  options.folder = dir;
  options.style = test::SmallStyle(64);
  options.video = VideoOptions{dir / "run.mp4", 30.0, 20, "/nonexistent/ffmpeg"};
  std::vector<std::string> messages;
  options.on_message = [&](const std::string& m) { messages.push_back(m); };
  FrameWriter writer(options);
  EXPECT_FALSE(writer.VideoActive());
  writer.Submit(test::OneRobot(0.0));
  writer.Finish();
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_NE(messages[0].find("ffmpeg not found"), std::string::npos);
  EXPECT_NE(messages[0].find("PNG frames are still written"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "frame_000000.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "run.mp4"));
  std::filesystem::remove_all(dir);
}

TEST(render_FrameWriter, PipesTheRunToFfmpegInRoundOrder) {
  if (!FindFfmpeg()) GTEST_SKIP() << "ffmpeg is not on PATH; install it (apt-get install ffmpeg) to test video";
  const auto dir = TempDir("video");
  auto world = SmallWorld();
  FrameWriterOptions options;
  options.threads = 2;
  options.style.width = 128;
  options.style.height = 128;
  options.video = VideoOptions{dir / "run.gif", 20.0};
  FrameWriter writer(options);
  EXPECT_TRUE(writer.VideoActive());
  Observer* observers[] = {&writer};
  RunRounds(*world, 15, observers);
  ASSERT_TRUE(std::filesystem::exists(dir / "run.gif"));
  EXPECT_EQ(bristle::test::CountVideoFrames(dir / "run.gif", dir), 16) << "rounds 0 .. 15";
  EXPECT_FALSE(std::filesystem::exists(dir / "frame_000000.png")) << "video only: no PNGs";
  std::filesystem::remove_all(dir);
}

TEST(render_SceneFromWorld, CopiesRobotsBeaconsAndRound) {
  auto world = SmallWorld();
  world->Step();
  TrailBuffer trails(5);
  trails.Record(world->Robots());
  const Scene scene = SceneFromWorld(*world, &trails);
  EXPECT_EQ(scene.round, 1);
  EXPECT_DOUBLE_EQ(scene.room_size, 10.0);
  EXPECT_DOUBLE_EQ(scene.robot_diameter, 0.25);
  ASSERT_EQ(scene.robots.size(), 6u);
  EXPECT_DOUBLE_EQ(scene.robots[2].x, world->Robots()[2].x);
  EXPECT_EQ(scene.robots[2].status, Status::Close);
  ASSERT_EQ(scene.beacons.size(), 1u);
  EXPECT_DOUBLE_EQ(scene.beacons[0].ring_radius, 2.0);
  ASSERT_EQ(scene.trails.size(), 6u);
  EXPECT_EQ(scene.trails[0].size(), 1u);
}

// Shows a colour of its own (Decision::color) from round 2 on, robot 1 none.
class Glows final : public Controller {
 public:
  explicit Glows(Uid uid) : m_uid(uid) {}
  Decision Decide(const Perception& perception) override {
    if (m_uid == 1 || perception.Round() < 2) return {{0.0, 0.0}, Status::Searching};
    return {{0.0, 0.0}, Status::Searching, Rgb{static_cast<std::uint8_t>(40 * m_uid), 0, 255}};
  }

 private:
  Uid m_uid;
};

TEST(render_SceneFromWorld, CarriesEachRobotsOwnColour) {
  WorldDef def;
  def.robot.diameter = 0.5;  // arrows wide enough for a solid pixel at 400 x 400
  World world(def, RandomPlacement(def, 3, 7),
              [](const ControllerContext& context) { return std::make_unique<Glows>(context.uid); });
  EXPECT_FALSE(SceneFromWorld(world).robots[1].color.has_value()) << "round 0: nothing decided yet";
  world.Step();
  world.Step();
  const Scene scene = SceneFromWorld(world);
  ASSERT_EQ(scene.robots.size(), 3u);
  EXPECT_FALSE(scene.robots[0].color.has_value());
  ASSERT_TRUE(scene.robots[1].color.has_value()) << "the engine copies Decision::color into RobotState::color";
  EXPECT_EQ(*scene.robots[1].color, (Rgb{80, 0, 255}));
  EXPECT_EQ(*scene.robots[2].color, (Rgb{120, 0, 255}));
  // And the frame shows it.
  FrameStyle style = test::SmallStyle(400);
  const Image image = Renderer().Render(scene, style);
  const SceneRobot& robot = scene.robots[2];
  EXPECT_TRUE(test::AnyNear(image, RoomToPixel(scene, style, {robot.x, robot.y}), 3, Rgba{120, 0, 255, 255}, 6));
}

}  // namespace
}  // namespace bristle::render
