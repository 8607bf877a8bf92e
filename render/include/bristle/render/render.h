// SPDX-License-Identifier: MIT
// Off-screen rendering of a room of robots, drawn as arrows like the paper's figures:
// OSMesa (no display, no GPU) draws a plain-data Scene, libpng writes it, ffmpeg makes video.
// The frame style is in style.h, the scene and image in scene.h (both included here), and the
// CPU-only triangle mesh the renderer draws in mesh.h.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bristle/engine/observer.h"
#include "bristle/engine/world.h"
#include "bristle/render/scene.h"
#include "bristle/render/style.h"

namespace bristle::render {

/// Draws scenes with OpenGL into an OSMesa off-screen buffer. No display, X server or GPU is used.
/// Each thread gets its own GL context, created on first use and reused for every later frame;
/// a Renderer may be used from any thread, one frame at a time per thread.
class Renderer {
 public:
  /// A renderer; the GL context is made on the first frame drawn on each thread.
  Renderer();
  /// Contexts stay with their threads (freed when the thread ends), so nothing is released here.
  ~Renderer() = default;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws `scene` with `style` and reads the pixels back once. Throws RenderError.
  Image Render(const Scene& scene, const FrameStyle& style);
  /// As Render, reusing `out`'s storage.
  void RenderInto(const Scene& scene, const FrameStyle& style, Image& out);
  /// GL_VERSION and GL_RENDERER of this thread's context, such as "4.5 (Compatibility Profile) Mesa 22.3.6, llvmpipe".
  std::string GlInfo();
  /// Samples drawn per output pixel for `style` on this thread's context (Coverage at 4 draws 1 and feathers edges).
  int EffectiveSamples(const FrameStyle& style);
};

/// Draws `text` onto `image` with its top-left corner at pixel (x, y); glyphs `pixel_height` pixels tall.
/// `font_path` empty = DejaVu Sans. Throws RenderError when no font can be loaded.
void DrawText(Image& image, int x, int y, int pixel_height, std::string_view text, Rgba color,
              const std::filesystem::path& font_path = {});

/// Width in pixels `text` would take at `pixel_height` (same font rules as DrawText).
int TextWidth(int pixel_height, std::string_view text, const std::filesystem::path& font_path = {});

/// PNG bytes of `image` at zlib `compression_level` (0 .. 9). Throws RenderError.
std::vector<std::uint8_t> EncodePng(const Image& image, int compression_level = 1);

/// Writes `image` as a PNG: to a temporary name beside `path`, then renamed, so a reader never
/// sees half a file. Creates missing parent folders. Throws RenderError naming the path.
void WritePng(const std::filesystem::path& path, const Image& image, int compression_level = 1);

/// Reads a PNG (any bit depth or colour type) as RGBA. Throws RenderError naming the path.
Image ReadPng(const std::filesystem::path& path);

/// Output video container, chosen from the file extension.
enum class VideoFormat : std::uint8_t {
  Mp4,  ///< H.264 in MP4 (yuv420p, plays everywhere)
  Gif,  ///< animated GIF with a palette made from the frames
};

/// How a video is made.
struct VideoOptions {
  std::filesystem::path output;  ///< file to write; ".mp4" or ".gif" picks the format
  double fps = 30.0;             ///< frames per second of the video (playback rate, not simulation rate)
  int crf = 20;                  ///< H.264 quality (0 best .. 51 worst); MP4 only
  std::string ffmpeg = "ffmpeg"; ///< program to run (searched on PATH when it has no slash)
};

/// Format for a file name's extension; nullopt when it is neither .mp4 nor .gif.
std::optional<VideoFormat> VideoFormatFor(const std::filesystem::path& path);

/// Full path of the ffmpeg program, or nullopt when it is not installed (not on PATH or not executable).
std::optional<std::filesystem::path> FindFfmpeg(const std::string& program = "ffmpeg");

/// Pipes raw RGBA frames to ffmpeg's standard input (no temporary PNGs). ffmpeg writes to a
/// temporary name that is renamed to the output only when it exits cleanly.
class VideoSink {
 public:
  /// Starts ffmpeg for frames of width x height pixels. Throws RenderError when ffmpeg is
  /// missing (the message says so and how to install it) or the extension is not .mp4/.gif.
  VideoSink(const VideoOptions& options, int width, int height);
  /// If Finish was not called (an aborted run), stops ffmpeg and removes the partial file.
  ~VideoSink();
  VideoSink(const VideoSink&) = delete;
  VideoSink& operator=(const VideoSink&) = delete;

  /// Sends one frame (must be width x height). Throws RenderError when ffmpeg has gone away.
  void Push(const Image& frame);
  /// Ends the stream and waits for ffmpeg; throws RenderError when it failed (nothing left at output).
  void Finish();
  /// Stops ffmpeg without finishing the video and removes the partial file (no output appears).
  void Abort();
  /// Frames sent so far.
  std::int64_t Frames() const { return m_frames; }

 private:
  VideoOptions m_options;
  int m_width;
  int m_height;
  int m_pipe = -1;          // write end of ffmpeg's stdin
  int m_pid = -1;           // ffmpeg's process id
  std::int64_t m_frames = 0;
  std::filesystem::path m_temp;  // ffmpeg's output until it succeeds
};

/// What a FrameWriter does.
struct FrameWriterOptions {
  std::filesystem::path folder;   ///< where frame_000000.png ... go (created if missing); empty = no PNGs
  int every = 1;                  ///< write a frame every this many rounds (>= 1); round 0 is always written
  bool final_frame = true;        ///< also write the last round when it is not a multiple of `every`
  FrameStyle style;               ///< how frames look
  int threads = 1;                ///< worker threads that render and encode while the simulation goes on (>= 1)
  int queue_limit = 8;            ///< frames waiting before the simulation is held back (>= 1; bounds memory)
  std::optional<VideoOptions> video;  ///< also pipe every frame to ffmpeg
  /// Receives notes for the user (such as "ffmpeg not found: ..."); default prints to standard error.
  std::function<void(const std::string&)> on_message;
};

/// An observer that writes the frame of round t (the state after round t; 0 = initial placement)
/// as frame_NNNNNN.png, numbered 0, 1, 2 ... in round order, every `every` rounds, plus
/// frames.csv mapping each frame number to its round. Rendering and PNG encoding happen on
/// worker threads, overlapping the simulation; OnFinish waits for them and rethrows the first error.
class FrameWriter : public Observer {
 public:
  /// Validates the options (throws RenderError) and starts the workers. When `options.video` is set
  /// and ffmpeg is missing, a message says so and PNG frames are still written.
  explicit FrameWriter(FrameWriterOptions options);
  /// Destroying a writer that was not finished (an aborted run) keeps the whole PNG frames written
  /// so far, writes no frames.csv and leaves no video behind.
  ~FrameWriter() override;
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  /// Writes the frame of round 0.
  void OnStart(const World& world) override;
  /// Records trails; writes a frame when the round is a multiple of `every`.
  void OnRound(const World& world) override;
  /// Writes the last frame if due, waits for the workers, closes the video, writes frames.csv.
  void OnFinish(const World& world) override;

  /// Queues a frame of a hand-made scene (for replays and tests); frames keep the order of calls.
  void Submit(Scene scene);
  /// Waits for queued frames, closes the video and writes frames.csv; rethrows the first worker error.
  void Finish();
  /// Frames queued so far.
  std::int64_t FramesQueued() const;
  /// Whether a video is being written (false when none was asked for or ffmpeg is missing).
  bool VideoActive() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

/// How a figure is laid out.
struct FigureOptions {
  int columns = 0;                 ///< panels per row (0 = all in one row)
  int gap = 16;                    ///< space between panels and around the figure (pixels)
  bool labels = true;              ///< write (a), (b), (c) ... under the panels
  std::vector<std::string> captions;  ///< optional text after each label, such as "round 120"
  int label_height = 0;            ///< label glyph height (pixels; 0 = 4% of the panel height, at least 12)
  Rgba background{255, 255, 255, 255};  ///< figure background around the panels
  Rgba text{0, 0, 0, 255};         ///< label colour
  std::filesystem::path font_path; ///< font for labels (empty = DejaVu Sans)
};

/// Lays `panels` (all the same size) out in a row or grid with labels (a), (b) ... like the paper's Figs. 1-4.
/// Throws RenderError when there are no panels or their sizes differ.
Image ComposeFigure(std::span<const Image> panels, const FigureOptions& options = {});

/// An observer that keeps the scenes of chosen rounds (and optionally the last one) for a figure.
class FigureRecorder : public Observer {
 public:
  /// Keeps rounds `rounds` (0 = initial placement) and, when `capture_end`, the last round; `trail_length` as
  /// FrameStyle; with `contacts`, the scenes hold the touching points (for FrameStyle::contact_rings).
  explicit FigureRecorder(std::vector<std::int64_t> rounds, bool capture_end = true, int trail_length = 0,
                          bool contacts = false);
  /// Keeps round 0 if asked for.
  void OnStart(const World& world) override;
  /// Keeps this round if asked for.
  void OnRound(const World& world) override;
  /// Keeps the last round when `capture_end` (unless already kept).
  void OnFinish(const World& world) override;
  /// Keeps the scene of `world` now, whatever the round (for moments such as "first time all close").
  void Capture(const World& world);
  /// Scenes kept, in ascending round order.
  const std::vector<Scene>& Scenes() const { return m_scenes; }
  /// Renders every kept scene with `style` and composes them; captions default to "round N".
  Image Compose(const FrameStyle& style, FigureOptions options = {}) const;

 private:
  void Keep(const World& world);
  std::vector<std::int64_t> m_rounds;
  bool m_captureEnd;
  bool m_contacts;
  TrailBuffer m_trails;
  std::vector<Scene> m_scenes;
};

}  // namespace bristle::render
