// SPDX-License-Identifier: MIT
#include "run.h"

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "bristle/engine/trace.h"
#include "bristle/registry/registry.h"
#include "bristle/render/heatmap.h"
#include "bristle/render/render.h"
#include "bristle/scenarios/setup.h"
#include "bristle/studies/summary.h"
#include "bristle/viewer/viewer.h"
#include "files.h"
#include "interrupt.h"
#include "panels.h"
#include "progress.h"

namespace bristle::app {
namespace {

// The scenario's colours (render.background, render.palette.*) over the paper's palette. The
// loader has checked the texts and names already; should it ever accept what the renderer does
// not, the key that set the value is still named.
render::Palette PaletteOf(const Scenario& scenario) {
  render::Palette palette;
  auto set = [&](const std::string& key, const std::string& name, const std::string& text) {
    render::Rgba* slot = render::PaletteColor(palette, name);
    if (slot == nullptr) {
      std::string names;
      for (const std::string& known : render::PaletteColorNames()) names += (names.empty() ? "" : ", ") + known;
      throw scenario.ErrorAt(key, "unknown palette name '" + name + "'", names);
    }
    const std::optional<render::Rgba> colour = render::ParseColor(text);
    if (!colour) throw scenario.ErrorAt(key, "'" + text + "' is not a colour", "\"#rrggbb\" or \"#rrggbbaa\"");
    *slot = *colour;
  };
  const bool from_palette = scenario.sources.count("render.palette.background") != 0;
  set(from_palette ? "render.palette.background" : "render.background", "background", scenario.render.background);
  for (const auto& [name, text] : scenario.render.palette) set("render.palette." + name, name, text);
  return palette;
}

}  // namespace

render::FrameStyle FrameStyleOf(const Scenario& scenario) {
  render::FrameStyle style;
  style.width = scenario.render.width;
  style.height = scenario.render.height;
  style.trail_length = scenario.render.trail;
  style.antialias = scenario.render.antialias;
  style.contact_rings = scenario.render.contact_rings;
  style.palette = PaletteOf(scenario);
  return style;
}

TraceOptions TraceOptionsOf(const Scenario& scenario) {
  TraceOptions options;
  const BehaviorEntry* entry = FindRegistered(scenario.behavior);
  options.led = entry != nullptr && entry->trace_led;
  return options;
}

namespace {

// The viewer draws with the PNG frames' palette (its ring and band keep their opacity; the
// other colours are drawn opaque, as the defaults are).
ViewerColors ViewerColorsOf(const render::Palette& palette) {
  const auto rgb = [](const render::Rgba& c) { return Rgb{c.r, c.g, c.b}; };
  ViewerColors colors;
  for (std::size_t s = 0; s < colors.status.size(); ++s) colors.status[s] = rgb(palette.status[s]);
  colors.background = rgb(palette.background);
  colors.wall = rgb(palette.wall);
  colors.beacon = rgb(palette.beacon);
  colors.ring = rgb(palette.ring);
  colors.ring_alpha = palette.ring.a;
  colors.band = rgb(palette.band);
  colors.band_alpha = palette.band.a;
  colors.trail = rgb(palette.trail);
  colors.obstacle = rgb(palette.obstacle);
  return colors;
}

// The leader's path for contacts.png: each round, the centre of the robot whose display status is
// Leader. A new stretch starts when the leader changes or there is none for a round, so two leaders
// are never joined by a line; a behavior without a leader leaves no path.
class LeaderPathRecorder : public Observer {
 public:
  void OnStart(const World& world) override { Record(world); }
  void OnRound(const World& world) override { Record(world); }
  const std::vector<std::vector<render::Point>>& Stretches() const { return m_stretches; }

 private:
  void Record(const World& world) {
    const auto robots = world.Robots();
    const auto leader =
        std::find_if(robots.begin(), robots.end(), [](const RobotState& r) { return r.status == Status::Leader; });
    if (leader == robots.end()) {
      m_last = 0;
      return;
    }
    if (leader->uid != m_last) m_stretches.emplace_back();
    m_stretches.back().push_back({leader->x, leader->y});
    m_last = leader->uid;
  }
  std::vector<std::vector<render::Point>> m_stretches;
  Uid m_last = 0;
};

}  // namespace

std::filesystem::path DefaultOutDir(const Scenario& scenario) {
  return std::filesystem::path("out") / scenario.name / ("seed-" + std::to_string(scenario.world.seed));
}

namespace {

// Where output.video goes (relative to the output folder unless absolute); nullopt when none is asked for.
std::optional<std::filesystem::path> VideoTarget(const Scenario& scenario, const std::filesystem::path& dir) {
  if (scenario.output.video.empty()) return std::nullopt;
  const std::filesystem::path video(scenario.output.video);
  return video.is_absolute() ? video : dir / video;
}

// The observers of one run and the outputs they write, in the order they see each round.
struct RunObservers {
  std::vector<Observer*> order;
  std::ofstream trace_file;
  std::unique_ptr<TraceWriter> trace;
  bool write_frames = false;
  std::unique_ptr<render::FrameWriter> frames;
  std::optional<PanelRecorder> panels;
  std::unique_ptr<ViewerRecorder> viewer;
  std::optional<LeaderPathRecorder> leader_path;
  std::optional<ProgressBar> progress;
  InterruptObserver interrupt;
};

// trace.csv, written to its temporary while the run goes.
void OpenTrace(const Scenario& scenario, const std::filesystem::path& dir, PendingOutputs& pending, RunObservers& run) {
  run.trace_file.open(pending.Add(TempPathFor(dir / "trace.csv"), dir / "trace.csv"), std::ios::binary);
  if (!run.trace_file) throw RunFailure("cannot write '" + (dir / "trace.csv").string() + "'");
  run.trace = std::make_unique<TraceWriter>(run.trace_file, TraceOptionsOf(scenario));
}

// The PNG frames (into a temporary folder) and the video, on the renderer's worker threads.
std::unique_ptr<render::FrameWriter> MakeFrameWriter(const Scenario& scenario, const RunOptions& options,
                                                     const render::FrameStyle& style,
                                                     const std::optional<std::filesystem::path>& video_target,
                                                     bool write_frames, PendingOutputs& pending) {
  const std::filesystem::path& dir = options.out_dir;
  render::FrameWriterOptions frame_options;
  if (write_frames) frame_options.folder = pending.Add(TempPathFor(dir / "frames"), dir / "frames");
  frame_options.every = static_cast<int>(std::min<std::int64_t>(scenario.render.every, 1'000'000'000));
  frame_options.style = style;
  frame_options.threads = std::max(1, options.render_threads);
  if (video_target) {
    render::VideoOptions video;
    video.output = *video_target;
    video.fps = scenario.render.fps;
    frame_options.video = video;
  }
  const bool quiet = options.quiet;
  frame_options.on_message = [quiet](const std::string& note) {
    if (!quiet) std::fputs(("bristle: " + note + "\n").c_str(), stderr);
  };
  try {
    return std::make_unique<render::FrameWriter>(std::move(frame_options));
  } catch (const render::RenderError& error) {
    throw RunFailure(std::string("renderer: ") + error.what());
  }
}

// viewer.html's recorder, in the frames' colours, told the world's layout before round 0.
std::unique_ptr<ViewerRecorder> MakeViewer(const Scenario& scenario, const RunOptions& options,
                                           const render::FrameStyle& style, World& world) {
  ViewerOptions viewer_options;
  viewer_options.readings = options.viewer_detail;
  viewer_options.messages = options.viewer_detail;
  viewer_options.title = fmt::format("{} (seed {})", scenario.name, scenario.world.seed);
  viewer_options.colors = ViewerColorsOf(style.palette);
  auto viewer = std::make_unique<ViewerRecorder>(std::move(viewer_options));
  viewer->Prepare(world);
  return viewer;
}

// Every observer the scenario and options ask for, after the evaluator and the caller's own.
void AddObservers(const Scenario& scenario, const RunOptions& options, const render::FrameStyle& style, World& world,
                  Evaluator& evaluator, PendingOutputs& pending, RunObservers& run) {
  const std::filesystem::path& dir = options.out_dir;
  const std::optional<std::filesystem::path> video_target = VideoTarget(scenario, dir);
  run.order.push_back(&evaluator);
  run.order.insert(run.order.end(), options.observers.begin(), options.observers.end());
  if (scenario.output.trace) {
    OpenTrace(scenario, dir, pending, run);
    run.order.push_back(run.trace.get());
  }
  // Without ffmpeg a requested video falls back to PNG frames, so the animation is never lost.
  run.write_frames = scenario.output.frames || (video_target && !render::FindFfmpeg());
  if (run.write_frames || video_target) {
    run.frames = MakeFrameWriter(scenario, options, style, video_target, run.write_frames, pending);
    run.order.push_back(run.frames.get());
  }
  // Always, for summary.json's panels; the scenes are kept only for figure.png. After the
  // evaluator, so an event is seen the round the evaluator detects it.
  run.order.push_back(&run.panels.emplace(scenario, evaluator, scenario.output.figure));
  if (options.viewer) {
    run.viewer = MakeViewer(scenario, options, style, world);
    run.order.push_back(run.viewer.get());
  }
  if (scenario.output.contacts) run.order.push_back(&run.leader_path.emplace());
  run.order.push_back(
      &run.progress.emplace(options.label.empty() ? scenario.name : options.label, scenario.rounds, options.progress));
  // Last, so a Ctrl-C ends the run after a whole round; unwinding then removes the temporaries.
  run.order.push_back(&run.interrupt);
}

// The rounds, with a broken controller contract or a renderer failure turned into a RunFailure.
void RunAllRounds(World& world, std::int64_t rounds, std::span<Observer* const> observers) {
  try {
    RunRounds(world, rounds, observers);
  } catch (const ControllerError& error) {
    throw RunFailure(fmt::format("robot {} broke the controller contract in round {}: {}", error.Robot(), error.Round(),
                                 error.what()));
  } catch (const render::RenderError& error) {
    throw RunFailure(std::string("renderer: ") + error.what());
  }
}

// contacts.csv, robots.csv and contacts.png (the heat map with the leader's path), each to its temporary.
void WriteContactOutputs(const World& world, const render::FrameStyle& style, const LeaderPathRecorder& leader_path,
                         const std::filesystem::path& dir, PendingOutputs& pending) {
  std::ofstream out(pending.Add(TempPathFor(dir / "contacts.csv"), dir / "contacts.csv"), std::ios::binary);
  WriteContactsCsv(world.Contacts(), world.Def().obstacles, out);
  out.flush();
  if (!out) throw RunFailure("cannot write '" + (dir / "contacts.csv").string() + "'");
  std::ofstream robots(pending.Add(TempPathFor(dir / "robots.csv"), dir / "robots.csv"), std::ios::binary);
  WriteRobotsCsv(world, robots);
  robots.flush();
  if (!robots) throw RunFailure("cannot write '" + (dir / "robots.csv").string() + "'");
  try {
    render::HeatMapStyle heat;
    heat.width = style.width;
    heat.height = style.height;
    heat.background = style.palette.background;
    heat.wall = style.palette.wall;
    heat.obstacle = style.palette.obstacle;
    heat.font_path = style.font_path;
    render::WritePng(
        pending.Add(TempPathFor(dir / "contacts.png"), dir / "contacts.png"),
        render::ContactHeatMapWithScale(world.Def(), world.Contacts().Events(), leader_path.Stretches(), heat),
        style.png_compression);
  } catch (const render::RenderError& error) {
    throw RunFailure(std::string("contacts.png: ") + error.what());
  }
}

// Everything written after the last round: trace closed, contact files, figure.png, viewer.html.
void WriteOutputsAfterRun(const Scenario& scenario, const World& world, const render::FrameStyle& style,
                          const std::filesystem::path& dir, PendingOutputs& pending, RunObservers& run,
                          RunReport& report) {
  if (run.trace) {
    run.trace_file.flush();
    if (!run.trace_file) throw RunFailure("cannot write '" + (dir / "trace.csv").string() + "'");
    run.trace_file.close();
  }
  if (scenario.output.contacts) WriteContactOutputs(world, style, *run.leader_path, dir, pending);
  if (scenario.output.figure) {
    try {
      render::FrameStyle figure_style = style;
      // The caption under each panel names its round; a corner label would repeat it (and can hide a robot).
      figure_style.show_round = false;
      render::WritePng(dir / "figure.png", run.panels->Compose(figure_style));
    } catch (const render::RenderError& error) {
      throw RunFailure(std::string("figure: ") + error.what());
    }
    report.figure = dir / "figure.png";
  }
  if (run.viewer) {
    try {
      run.viewer->WriteViewer(pending.Add(TempPathFor(dir / "viewer.html"), dir / "viewer.html"));
    } catch (const std::exception& error) {
      throw RunFailure(std::string("viewer: ") + error.what());
    }
    report.viewer = dir / "viewer.html";
  }
}

// summary.json's "files": what the run wrote, relative to its folder.
nlohmann::json FilesJson(const Scenario& scenario, const RunReport& report, bool trace,
                         const std::filesystem::path& dir) {
  nlohmann::json files = nlohmann::json::array();
  if (trace) files.push_back("trace.csv");
  if (scenario.output.contacts) {
    files.push_back("contacts.csv");
    files.push_back("robots.csv");
    files.push_back("contacts.png");
  }
  if (report.frames) files.push_back("frames/");
  if (report.figure) files.push_back("figure.png");
  if (report.viewer) files.push_back("viewer.html");
  if (report.video) files.push_back(std::filesystem::relative(*report.video, dir).string());
  return files;
}

// summary.json of a finished run: the fields a sweep's record shares (RunSummary), then the run's own.
nlohmann::json SummaryJson(const Scenario& scenario, const RunOptions& options, const World& world,
                           const PanelRecorder& panels, const RunReport& report, nlohmann::json files) {
  nlohmann::json summary = RunSummary(scenario, world, report.outcome, report.wall_seconds);
  summary["panels"] = PanelsJson(panels.Results());
  summary["files"] = std::move(files);
  summary["resolved"] = ResolvedJson(scenario);
  summary["version"] = kVersion;
  // A run whose controllers were not the behavior's own says so (the behavior still judged it).
  if (options.controllers) summary["controller"] = options.controller_name;
  return summary;
}

RunReport ExecuteRunIn(const Scenario& scenario, const RunOptions& options) {
  // Everything that can reject the input happens before the output folder is touched.
  const std::filesystem::path& dir = options.out_dir;
  // A robot may keep a log file in the run's folder, logs/ (behavior kilobot's debug printf).
  ControllerFactory controllers = options.controllers ? options.controllers : MakeControllerFactory(scenario);
  controllers = [make = std::move(controllers), logs = (dir / "logs").string()](const ControllerContext& given) {
    ControllerContext context = given;
    context.log_dir = logs;
    return make(context);
  };
  std::unique_ptr<World> world = BuildWorld(scenario, controllers);
  std::unique_ptr<Evaluator> evaluator = MakeEvaluator(scenario.behavior, scenario.params, scenario.world);
  const render::FrameStyle style = FrameStyleOf(scenario);
  const std::optional<std::filesystem::path> video_target = VideoTarget(scenario, dir);
  PrepareOutputDir(dir);
  if (video_target) PrepareOutputDir(video_target->parent_path());

  PendingOutputs pending;
  RunObservers run;
  AddObservers(scenario, options, style, *world, *evaluator, pending, run);

  const auto start = std::chrono::steady_clock::now();
  RunAllRounds(*world, scenario.rounds, run.order);
  RunReport report;
  report.rounds = world->Round();
  report.outcome = evaluator->Result();
  WriteOutputsAfterRun(scenario, *world, style, dir, pending, run, report);
  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ThrowIfInterrupted();  // a stop asked for while the outputs were finished: keep none of them
  pending.Commit();
  if (run.write_frames) report.frames = dir / "frames";
  if (video_target && std::filesystem::exists(*video_target) && run.frames && run.frames->VideoActive()) {
    report.video = *video_target;
  }
  report.summary = SummaryJson(scenario, options, *world, *run.panels, report,
                               FilesJson(scenario, report, run.trace != nullptr, dir));
  // Last, so that a summary.json on disk means every other output of the run is complete.
  WriteFileAtomic(dir / "summary.json", report.summary.dump(2) + "\n");
  return report;
}

}  // namespace

RunReport ExecuteRun(const Scenario& scenario, const RunOptions& options) {
  std::error_code error;
  const bool existed = std::filesystem::exists(options.out_dir, error);
  try {
    return ExecuteRunIn(scenario, options);
  } catch (...) {
    // A failed run leaves nothing behind: not even the folder, when this run made it and it is empty.
    if (!existed && std::filesystem::is_directory(options.out_dir, error) &&
        std::filesystem::is_empty(options.out_dir, error)) {
      std::filesystem::remove(options.out_dir, error);
    }
    throw;
  }
}

}  // namespace bristle::app
