// SPDX-License-Identifier: MIT
// Off-screen rendering of a room of robots, drawn as arrows like the paper's figures:
// OSMesa (no display, no GPU) draws a plain-data Scene, libpng writes it, ffmpeg makes video.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "bristle/api/controller.h"
#include "bristle/engine/observer.h"
#include "bristle/engine/world.h"

namespace bristle::render {

/// Anything the renderer cannot do (no GL context, unwritable file, missing font): says what and where.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An 8-bit-per-channel colour, straight (not premultiplied) alpha.
struct Rgba {
  std::uint8_t r = 0;    ///< red (0 .. 255)
  std::uint8_t g = 0;    ///< green (0 .. 255)
  std::uint8_t b = 0;    ///< blue (0 .. 255)
  std::uint8_t a = 255;  ///< opacity (0 transparent .. 255 opaque)
  /// Channel-wise equality.
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

/// Colour for "#rrggbb" or "#rrggbbaa"; nullopt when the text is not such a colour.
std::optional<Rgba> ParseColor(std::string_view text);

/// Colours of everything drawn. The defaults are the paper's palette (Figs. 1-4).
struct Palette {
  /// Arrow colour per display status, indexed by static_cast<int>(Status).
  std::array<Rgba, kStatusCount> status = {
      Rgba{0, 0, 0, 255},        // Searching: black
      Rgba{220, 30, 30, 255},    // Leader: red
      Rgba{20, 160, 40, 255},    // Close: green
      Rgba{20, 160, 40, 255},    // OnCircle: green
      Rgba{30, 70, 220, 255},    // Aware: blue
      Rgba{220, 30, 30, 255},    // Unaware: red
      Rgba{128, 128, 128, 255},  // Stopped: grey
      Rgba{150, 60, 170, 255},   // Scripted: purple
  };
  Rgba background{255, 255, 255, 255};  ///< floor of the room and the margin around it
  Rgba wall{60, 60, 60, 255};           ///< the four walls
  Rgba beacon{200, 120, 0, 255};        ///< beacon marker, such as the potential field P
  Rgba ring{120, 120, 200, 160};        ///< target circle around a beacon (drawn faintly)
  Rgba band{120, 120, 200, 40};         ///< band either side of the target circle (drawn very faintly)
  Rgba trail{150, 150, 150, 255};       ///< trail of past positions (faded towards the oldest)
  Rgba text{0, 0, 0, 255};              ///< round number and panel labels

  /// Arrow colour for a status.
  const Rgba& For(Status s) const { return status[static_cast<std::size_t>(s)]; }
  /// Arrow colour for a status, to change it.
  Rgba& For(Status s) { return status[static_cast<std::size_t>(s)]; }
};

/// How edges are anti-aliased (docs/rendering.md has the measurements behind the default).
enum class AntialiasMethod : std::uint8_t {
  Coverage,  ///< edges ramp from opaque to clear over one pixel at the frame's size (9, 16: also 3x3, 4x4 supersampled)
  Supersample,  ///< draw at sqrt(samples) times the size on each side, then average blocks on the CPU
  Multisample,  ///< GL multisample framebuffer, resolved by glBlitFramebuffer (llvmpipe offers at most 4)
};

/// How a frame looks. The room fills the image, square, centred, inside a small margin.
struct FrameStyle {
  int width = 800;                 ///< image width (pixels, 16 .. 8192)
  int height = 800;                ///< image height (pixels, 16 .. 8192)
  Palette palette;                 ///< colours; palette.background is the background
  int trail_length = 0;            ///< rounds of past positions drawn behind each robot (0 = no trails)
  int antialias = 4;  ///< anti-aliasing (1 = off, 4 = default, 9 = 3x3, 16 = 4x4 samples; clamped to GL's limits)
  AntialiasMethod antialias_method = AntialiasMethod::Coverage;  ///< how edges are anti-aliased
  bool show_round = true;          ///< draw "round N" in the top-left corner
  int png_compression = 1;         ///< zlib level for PNG files (0 none .. 9 smallest; 1 is fast and good for flat frames)
  double wall_thickness = 0.0;     ///< wall line width (room units; 0 = 0.6% of the image side, at least 2 pixels)
  std::filesystem::path font_path; ///< TrueType font for text (empty = DejaVu Sans from fonts-dejavu-core)
  bool contact_rings = false;  ///< draw a small ring at each of Scene::contacts (off: frames as before, bit for bit)
  Rgba contact_ring{0, 180, 220, 255};  ///< colour of the contact rings (cyan: unlike every status colour)
};

/// The palette entry for a lower-case name: a status word ("searching", "leader", "close", "on_circle",
/// "aware", "unaware", "stopped", "scripted") or "background", "wall", "beacon", "ring", "band", "trail",
/// "text"; nullptr for any other name (for scenario tables and command-line overrides).
Rgba* PaletteColor(Palette& palette, std::string_view name);

/// The names PaletteColor accepts, in a stable order (for error messages listing allowed values).
std::vector<std::string> PaletteColorNames();

/// Throws RenderError naming the field when a value of `style` is out of range.
void Validate(const FrameStyle& style);

/// A position in the room (room units).
struct Point {
  double x = 0.0;  ///< room units
  double y = 0.0;  ///< room units
};

/// A robot as drawn.
struct SceneRobot {
  double x = 0.0;                     ///< centre (room units)
  double y = 0.0;                     ///< centre (room units)
  double heading = 0.0;               ///< direction of travel (radians, counterclockwise from +x)
  Status status = Status::Searching;  ///< picks the arrow colour
};

/// A beacon as drawn, with its optional target circle and band.
struct SceneBeacon {
  std::string name = "P";    ///< label drawn beside the marker
  double x = 5.0;            ///< position (room units)
  double y = 5.0;            ///< position (room units)
  double ring_radius = 0.0;  ///< target circle radius (room units; 0 = no circle)
  double ring_band = 0.0;    ///< width of the band centred on the circle (room units; 0 = no band)
};

/// Everything one frame shows: plain data, so a test or a replay can build it by hand.
struct Scene {
  double room_size = 10.0;                ///< side of the square room (room units); walls at 0 and room_size
  double robot_diameter = 0.25;           ///< body diameter (room units)
  std::vector<SceneRobot> robots;         ///< robots, in UID order
  std::vector<SceneBeacon> beacons;       ///< beacons
  std::vector<std::vector<Point>> trails; ///< per robot (same order as robots), past centres oldest first; may be empty
  std::int64_t round = 0;                 ///< round shown (0 = initial placement)
  std::vector<Point> contacts;            ///< where bodies touch now (room units); drawn when FrameStyle::contact_rings
};

/// Remembers the last `length` positions of every robot, for trails.
class TrailBuffer {
 public:
  /// Keeps `length` positions per robot (0 keeps none).
  explicit TrailBuffer(int length = 0);
  /// Appends the current position of every robot (call once per round, round 0 included).
  void Record(std::span<const RobotState> robots);
  /// Past positions per robot, oldest first (at most `length` each).
  std::vector<std::vector<Point>> Trails() const;
  /// Positions kept per robot.
  int Length() const { return m_length; }

 private:
  int m_length;
  std::size_t m_next = 0;                   // ring index of the next write
  std::size_t m_filled = 0;                 // entries in use (<= m_length)
  std::vector<std::vector<Point>> m_ring;   // [robot][slot]
};

/// The scene of `world` now: room, robots, beacons (with rings), round; trails from `trails` when given;
/// with `contacts`, the points where bodies touch now (midway between two robots, or on the wall).
Scene SceneFromWorld(const World& world, const TrailBuffer* trails = nullptr, bool contacts = false);

/// An RGBA image, rows top to bottom, 4 bytes per pixel, no padding.
struct Image {
  int width = 0;                     ///< pixels
  int height = 0;                    ///< pixels
  std::vector<std::uint8_t> pixels;  ///< width * height * 4 bytes, row 0 at the top

  /// Image of the given size filled with one colour.
  static Image Filled(int width, int height, Rgba color);
  /// Colour of pixel (x, y), (0, 0) at the top left; x < width, y < height.
  Rgba At(int x, int y) const;
  /// Sets pixel (x, y), (0, 0) at the top left.
  void Set(int x, int y, Rgba color);
};

/// Where room point (x, y) lands in an image of `style`'s size (pixels, (0, 0) at the top left, y down).
Point RoomToPixel(const Scene& scene, const FrameStyle& style, Point room);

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
