// SPDX-License-Identifier: MIT
#include "figures.h"

#include <fmt/format.h>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bristle/render/render.h"
#include "bristle/scenarios/scenario.h"
#include "bristle/viewer/viewer.h"
#include "files.h"
#include "interrupt.h"
#include "run.h"

namespace bristle::app {
namespace {

struct FigureJob {
  const char* scenario;       // shipped scenario name
  const char* title;          // heading on the index page
  const char* caption;        // what the panels show (after the paper's caption)
  bool beyond_paper = false;  // not one of the paper's figures: listed after them, marked, with contacts.png
};

// The paper's figures, in its order; each scenario file sets its own panels and render settings.
constexpr FigureJob kFigures[] = {
    {"fig1_rendezvous_leader", "Fig. 1: rendezvous with a stationary leader (n = 15, no noise)",
     "(a) random placement at the start; (b) the end, every robot gathered and stopped around the leader (red). "
     "Searching robots are black, stopped grey."},
    {"fig2_follow_leader", "Fig. 2: follow the leader (n = 8, no noise)",
     "(a) initial random placement; (b) shortly before the robots first become close; (c) the first time all are "
     "close; (d) the second time all are close. Leader red, far robots black, close robots green."},
    {"fig3_circle", "Fig. 3: equidistant circular travel (n = 15, no noise)",
     "(a) initial random placement; (b) the circle begins to take shape; (c) a couple of rounds after the robots "
     "begin determining neighbours; (d) the end. Black: searching, green: in the band (Eqn. 6); in part 2 blue: "
     "aware of its neighbours, red: unaware."},
    {"fig4_com_rendezvous", "Fig. 4: center-of-mass rendezvous (n = 20, no noise)",
     "(a) initial random placement; (b) most robots heading for the center of mass; (c) shortly after the leader "
     "stops for the first time; (d) the end. Current leader red, searching black, close green."},
    {"crowded_follow_leader", "Beyond the paper: crowded follow the leader (n = 60 in a 6 x 6 room, no noise)",
     "Not a figure of the paper: its claim that collisions become a large problem when many robots follow the leader "
     "(docs/contacts.md). (a) initial random placement; (b) the end. Leader red, far robots black, close green. "
     "Below the panels, contacts.png: where contacts happened (robot-robot orange to dark red, robot-wall light to "
     "dark blue, log density) with the leader's path in black, ending at the dot.",
     true},
    // Worlds beyond the empty square (issue 34): an obstacle in the way, and a round arena.
    {"doorway_follow_leader", "Beyond the paper: follow the leader through a doorway (n = 8, door 1.0 wide)",
     "A wall across the room at x = 5 leaves one door, between the floor and the wall's lower end "
     "(obstacles.wall.y, the door's width); the leader (red) drives along the floor through it, then circles in the "
     "right half. (a) the listed start, followers left of the wall; (b) round 80, the leader in the door and the "
     "followers queued behind it; (c) round 300, through it; (d) the end. Below, contacts.png: where contacts "
     "happened.",
     true},
    {"pillar_com_rendezvous", "Beyond the paper: center-of-mass rendezvous around a pillar (n = 20)",
     "A pillar of radius 0.6 stands at the room centre, where the swarm would meet. Robots cannot sense it: they "
     "gather against it. (a) random placement; (b) most robots heading for the center of mass; (c) the end. Below, "
     "contacts.png: where contacts happened.",
     true},
    {"arena_rendezvous_leader", "Beyond the paper: rendezvous with a stationary leader in a round arena (n = 15)",
     "room.shape = \"circle\": the wall is a circle of diameter 10 (256 segments). (a) random placement inside it; "
     "(b) every follower stopped around the leader (red). Below, contacts.png: where contacts happened.",
     true},
};

struct FigureResult {
  const FigureJob* job = nullptr;
  std::string folder;
  RunReport report;
  std::string error;
};

std::string FormatValue(double value) {
  if (!std::isfinite(value)) return "n/a";
  if (value == std::floor(value) && std::abs(value) < 1e12) return fmt::format("{}", static_cast<long long>(value));
  return fmt::format("{:.4g}", value);
}

// Each panel's event and the round it shows, from summary.json's "panels" (the captions of figure.png).
std::string PanelList(const nlohmann::json& panels) {
  std::string html = "<ul>\n";
  for (const nlohmann::json& panel : panels) {
    std::string line =
        fmt::format("({}) {}", panel["label"].get<std::string>(), HtmlEscape(panel["caption"].get<std::string>()));
    const std::string description = panel["description"].get<std::string>();
    if (!description.empty()) {
      line += fmt::format(" &mdash; <code>{}</code>: {}", HtmlEscape(panel["event"].get<std::string>()),
                          HtmlEscape(description));
    }
    // A panel whose event never came says so in bold: it shows the end instead.
    if (!panel["reached"].get<bool>()) line = fmt::format("<strong>{}</strong>", line);
    html += fmt::format("<li>{}</li>\n", line);
  }
  return html + "</ul>\n";
}

std::string IndexHtml(const std::vector<FigureResult>& results, double total_seconds, bool have_video) {
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Bristle: the paper's figures</title>\n"
      "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
      "img,video{max-width:100%;border:1px solid #ccc}table{border-collapse:collapse;margin:.5em 0 2em}"
      "td,th{border:1px solid #ccc;padding:.2em .6em;text-align:left}th{background:#f3f3f3}"
      "code{background:#f3f3f3;padding:0 .2em}</style></head><body>\n"
      "<h1>Bristle: Figs. 1-4 of the paper, reproduced</h1>\n";
  html += fmt::format(
      "<p>Made by <code>bristle figures</code> (version {}) in {:.1f} s. Each figure is one run of the "
      "shipped scenario named below; <code>bristle run NAME</code> repeats it.{}</p>\n",
      kVersion, total_seconds, have_video ? "" : " ffmpeg was not found, so each animation is a folder of PNG frames.");
  bool marked_beyond = false;
  for (const FigureResult& result : results) {
    if (result.job->beyond_paper && !marked_beyond) {
      html +=
          "<hr>\n<h1>Beyond the paper</h1>\n<p>The figures below are not in the paper; they show what Bristle "
          "measures beyond it.</p>\n";
      marked_beyond = true;
    }
    html += "<h2>" + HtmlEscape(result.job->title) + "</h2>\n";
    if (!result.error.empty()) {
      html += "<p><strong>This figure failed:</strong> " + HtmlEscape(result.error) + "</p>\n";
      continue;
    }
    const RunReport& report = result.report;
    html += "<p>" + HtmlEscape(result.job->caption) + "</p>\n";
    html += PanelList(report.summary["panels"]);
    if (report.figure)
      html +=
          fmt::format("<p><img src=\"{}/figure.png\" alt=\"{}\"></p>\n", result.folder, HtmlEscape(result.job->title));
    if (result.job->beyond_paper) {
      html += fmt::format("<p><img src=\"{}/contacts.png\" alt=\"where contacts happened: {}\" width=\"480\"></p>\n",
                          result.folder, HtmlEscape(result.job->title));
    }
    if (report.video) {
      const std::string name = report.video->filename().string();
      html += fmt::format(
          "<p><video src=\"{0}/{1}\" controls loop muted playsinline width=\"480\"></video><br>"
          "<a href=\"{0}/{1}\">animation</a></p>\n",
          result.folder, name);
    } else if (report.frames) {
      html += fmt::format("<p>Animation: <a href=\"{0}/frames/\">{0}/frames/</a> (PNG frames)</p>\n", result.folder);
    }
    if (report.viewer) {
      html +=
          fmt::format("<p><a href=\"{0}/viewer.html\">Replay in the browser</a> (scrub, pause, click a robot)</p>\n",
                      result.folder);
    }
    const nlohmann::json& summary = report.summary;
    html += "<table><tr><th>scenario</th><td><code>" + HtmlEscape(summary["scenario"].get<std::string>()) +
            "</code> (" + HtmlEscape(summary["behavior"].get<std::string>()) + ", seed " +
            std::to_string(summary["seed"].get<std::uint64_t>()) + ")</td></tr>\n";
    html +=
        fmt::format("<tr><th>success</th><td>{}</td></tr>\n",
                    report.outcome.success ? fmt::format("yes, at round {}", report.outcome.success_round.value_or(-1))
                                           : std::string("no"));
    html += fmt::format("<tr><th>rounds run</th><td>{}</td></tr>\n", report.rounds);
    for (const auto& [name, value] : report.outcome.metrics) {
      // The contact counts and the radio bytes have their own rows below, from summary.json.
      if (name.starts_with("contacts_robot_") || name == "bytes_per_robot_round") continue;
      html += "<tr><th>" + HtmlEscape(name) + "</th><td>" + FormatValue(value) + "</td></tr>\n";
    }
    // Robot-obstacle contacts only for a run that had any, so the page of the paper's figures is as before.
    const std::int64_t obstacle_contacts = summary["contacts"].value("robot_obstacle", std::int64_t{0});
    html += fmt::format("<tr><th>contacts</th><td>{} robot-robot, {} robot-wall{}</td></tr>\n",
                        summary["contacts"]["robot_robot"].get<std::int64_t>(),
                        summary["contacts"]["robot_wall"].get<std::int64_t>(),
                        obstacle_contacts > 0 ? fmt::format(", {} robot-obstacle", obstacle_contacts) : std::string());
    html += fmt::format("<tr><th>bytes per robot per round</th><td>{:.3g}</td></tr>\n",
                        summary["bytes_per_robot_round"].get<double>());
    html += fmt::format("<tr><th>wall time</th><td>{:.2f} s</td></tr>\n", report.wall_seconds);
    html += fmt::format(
        "<tr><th>files</th><td><a href=\"{0}/summary.json\">summary.json</a>, "
        "<a href=\"{0}/trace.csv\">trace.csv</a>, <a href=\"{0}/contacts.csv\">contacts.csv</a></td></tr>"
        "</table>\n",
        result.folder);
  }
  html += "</body></html>\n";
  return html;
}

}  // namespace

int RunFigures(const FiguresOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const bool have_video = render::FindFfmpeg().has_value();
  std::vector<Scenario> scenarios;
  std::vector<FigureResult> results(std::size(kFigures));
  // Load them all first: a broken scenario file stops everything before any output is written.
  for (std::size_t i = 0; i < std::size(kFigures); ++i) {
    const auto file = FindScenarioFile(kFigures[i].scenario);
    if (!file) {
      throw UsageError(
          fmt::format("shipped scenario '{}' not found in {} (set BRISTLE_SCENARIOS to the scenarios folder)",
                      kFigures[i].scenario, ShippedScenarioDir().string()));
    }
    std::vector<Override> overrides = {
        {"output.figure", "true", "bristle figures"},
        {"output.trace", "true", "bristle figures"},
        {"output.contacts", "true", "bristle figures"},
    };
    if (have_video) {
      overrides.push_back({"output.video", "\"animation.mp4\"", "bristle figures"});
    } else {
      overrides.push_back({"output.frames", "true", "bristle figures"});
    }
    scenarios.push_back(LoadScenarioFile(*file, overrides));
    results[i].job = &kFigures[i];
    results[i].folder = scenarios.back().name;
  }
  PrepareOutputDir(options.out_dir);
  if (!have_video && !options.quiet) {
    std::fputs("bristle: ffmpeg not found; animations are written as PNG frames (install ffmpeg for MP4)\n", stderr);
  }

  std::atomic<std::size_t> next{0};
  std::mutex print;
  auto worker = [&] {
    for (std::size_t i = next++; i < scenarios.size(); i = next++) {
      FigureResult& result = results[i];
      try {
        RunOptions run;
        run.out_dir = options.out_dir / result.folder;
        run.quiet = options.quiet;
        run.viewer = true;  // every figure run can be scrubbed in the browser (docs/viewer.md)
        result.report = ExecuteRun(scenarios[i], run);
      } catch (const std::exception& error) {
        result.error = error.what();
      }
      if (!options.quiet) {
        const std::lock_guard lock(print);
        if (result.error.empty()) {
          const Outcome& outcome = result.report.outcome;
          fmt::print(stderr, "bristle: {}: {} after {} rounds ({:.1f} s)\n", result.folder,
                     outcome.success ? fmt::format("success at round {}", outcome.success_round.value_or(-1))
                                     : std::string("no success"),
                     result.report.rounds, result.report.wall_seconds);
        } else {
          fmt::print(stderr, "bristle: {}: failed: {}\n", result.folder, result.error);
        }
      }
    }
  };
  std::vector<std::thread> threads;
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(scenarios.size())));
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (std::thread& thread : threads) thread.join();
  ThrowIfInterrupted();  // figures finished before a Ctrl-C are kept; no index.html for a partial set

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteFileAtomic(options.out_dir / "index.html", IndexHtml(results, seconds, have_video));
  bool failed = false;
  for (const FigureResult& result : results) failed = failed || !result.error.empty();
  fmt::print(stdout, "{}{}\n", (options.out_dir / "index.html").string(),
             failed ? " (some figures failed; see above)" : "");
  return failed ? 1 : 0;
}

}  // namespace bristle::app
