// SPDX-License-Identifier: MIT
// Figure panels timed by events (render.panels, docs/scenarios.md): the shipped fig1-fig4 reach
// every event they name, and trace.csv read at each panel's round shows the event holding there
// (and at no earlier round), so the captions are true. An event never reached is captioned so.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "support/files.h"
#include "support/process.h"

namespace {

namespace fs = std::filesystem;

using bristle::test::ReadFile;

struct Row {
  int uid = 0;
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;
  std::string status;
};

// trace.csv as rows per round, in UID order.
using Trace = std::map<std::int64_t, std::vector<Row>>;

Trace ReadTrace(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  Trace trace;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string round, uid, x, y, heading, status;
    std::getline(fields, round, ',');
    std::getline(fields, uid, ',');
    std::getline(fields, x, ',');
    std::getline(fields, y, ',');
    std::getline(fields, heading, ',');
    std::getline(fields, status, ',');
    trace[std::stoll(round)].push_back({std::stoi(uid), std::stod(x), std::stod(y), std::stod(heading), status});
  }
  return trace;
}

int Count(const std::vector<Row>& rows, const std::function<bool(const Row&)>& test) {
  int count = 0;
  for (const Row& row : rows) count += test(row) ? 1 : 0;
  return count;
}

bool AllFollowers(const std::vector<Row>& rows, const std::string& status) {
  for (const Row& row : rows) {
    if (row.uid != 1 && row.status != status) return false;
  }
  return true;
}

// More than half the robots head within 30 degrees of the bearing to the centre of mass.
bool HeadingIn(const std::vector<Row>& rows) {
  double cx = 0.0;
  double cy = 0.0;
  for (const Row& row : rows) {
    cx += row.x / static_cast<double>(rows.size());
    cy += row.y / static_cast<double>(rows.size());
  }
  const int in = Count(rows, [&](const Row& row) {
    const double off = std::remainder(std::atan2(cy - row.y, cx - row.x) - row.heading, 2.0 * std::numbers::pi);
    return std::abs(off) < 30.0 * std::numbers::pi / 180.0;
  });
  return 2 * in > static_cast<int>(rows.size());
}

const Row* LeaderOf(const std::vector<Row>& rows) {
  for (const Row& row : rows) {
    if (row.status == "leader") return &row;
  }
  return nullptr;
}

// The first round at which `holds` is true, read from the trace alone (from round `from`).
std::optional<std::int64_t> FirstRound(const Trace& trace, const std::function<bool(std::int64_t)>& holds,
                                       std::int64_t from = 0) {
  for (const auto& [round, rows] : trace) {
    if (round >= from && holds(round)) return round;
  }
  return std::nullopt;
}

// Each event's definition recomputed from trace.csv: the first round it holds (docs/scenarios.md).
std::optional<std::int64_t> EventFromTrace(const std::string& event, const Trace& trace, std::int64_t rounds) {
  const int n = static_cast<int>(trace.at(0).size());
  if (event == "start") return 0;
  if (event == "end") return rounds;
  if (event == "all_stopped" || event == "first_close") {
    const std::string status = event == "all_stopped" ? "stopped" : "close";
    return FirstRound(trace, [&](std::int64_t r) { return r > 0 && AllFollowers(trace.at(r), status); });
  }
  if (event == "second_close") {
    const auto first = EventFromTrace("first_close", trace, rounds);
    if (!first) return std::nullopt;
    std::int64_t split = 0;
    for (auto it = trace.upper_bound(*first); it != trace.end(); ++it) {
      if (!AllFollowers(it->second, "close")) {
        ++split;
      } else if (split >= 10) {
        return it->first;
      } else {
        split = 0;
      }
    }
    return std::nullopt;
  }
  if (event == "half_on_circle") {
    return FirstRound(trace, [&](std::int64_t r) {
      return 2 * Count(trace.at(r), [](const Row& row) { return row.status == "on_circle"; }) >= n;
    });
  }
  if (event == "part2") {
    return FirstRound(trace, [&](std::int64_t r) {
      return Count(trace.at(r), [](const Row& row) { return row.status == "aware" || row.status == "unaware"; }) > 0;
    });
  }
  if (event == "first_aware" || event == "all_aware") {
    const int want = event == "first_aware" ? 1 : n;
    return FirstRound(trace, [&](std::int64_t r) {
      return Count(trace.at(r), [](const Row& row) { return row.status == "aware"; }) >= want;
    });
  }
  if (event == "heading_in") return FirstRound(trace, [&](std::int64_t r) { return r > 0 && HeadingIn(trace.at(r)); });
  if (event == "leader_stop") {
    // Standing still: the leader's position did not change in the round (a robot commanded to speed 0
    // is not moved by its own drive; in these runs nobody shoves it in that round).
    return FirstRound(trace, [&](std::int64_t r) {
      const Row* leader = r > 0 ? LeaderOf(trace.at(r)) : nullptr;
      if (leader == nullptr) return false;
      const Row& before = trace.at(r - 1)[static_cast<std::size_t>(leader->uid - 1)];
      return std::hypot(leader->x - before.x, leader->y - before.y) < 1e-9;
    });
  }
  ADD_FAILURE() << "the test does not know event " << event;
  return std::nullopt;
}

class FigureEventsTest : public bristle::test::TempDirTest {
 protected:
  FigureEventsTest() : TempDirTest("bristle-panels") {}
  // Exit code of bristle `args` (shell words, split without a shell) run in the test folder; stderr in *err.
  int Bristle(const std::string& args, std::string* err = nullptr) {
    const bristle::test::Output result = bristle::test::RunCaptured(BRISTLE_BINARY, bristle::test::Words(args), m_dir);
    if (err != nullptr) *err = result.err;
    return result.code;
  }
};

TEST_F(FigureEventsTest, ShippedFiguresReachEveryEventAndTheTraceShowsItThere) {
  // fig3 panel (c) must show the paper's blue (aware) and red (unaware) robots together.
  for (const std::string name :
       {"fig1_rendezvous_leader", "fig2_follow_leader", "fig3_circle", "fig4_com_rendezvous"}) {
    SCOPED_TRACE(name);
    std::string err;
    ASSERT_EQ(Bristle("run " + name + " --trace --figure --quiet --out " + name, &err), 0) << err;
    const nlohmann::json summary = nlohmann::json::parse(ReadFile(m_dir / name / "summary.json"));
    const Trace trace = ReadTrace(m_dir / name / "trace.csv");
    const std::int64_t rounds = summary["rounds"].get<std::int64_t>();
    ASSERT_EQ(summary["panels"].size(), summary["resolved"]["render"]["panels"].size());
    int events = 0;
    for (const nlohmann::json& panel : summary["panels"]) {
      SCOPED_TRACE(panel.dump());
      ASSERT_TRUE(panel["reached"].get<bool>());
      ASSERT_FALSE(panel["event"].is_null()) << "the shipped figures time every panel by an event";
      const std::string event = panel["event"].get<std::string>();
      const std::int64_t at = panel["event_round"].get<std::int64_t>();
      const std::int64_t shown = panel["round"].get<std::int64_t>();
      EXPECT_EQ(shown, at + panel["offset"].get<std::int64_t>());
      EXPECT_EQ(EventFromTrace(event, trace, rounds), at) << "the event does not first hold at its round in trace.csv";
      EXPECT_NE(panel["caption"].get<std::string>().find(event), std::string::npos);
      EXPECT_NE(panel["caption"].get<std::string>().find("round " + std::to_string(shown)), std::string::npos);
      if (name == "fig3_circle" && panel["label"] == "c") {
        const auto& rows = trace.at(shown);
        EXPECT_GT(Count(rows, [](const Row& row) { return row.status == "aware"; }), 0);
        EXPECT_GT(Count(rows, [](const Row& row) { return row.status == "unaware"; }), 0);
      }
      events += event != "start" && event != "end" ? 1 : 0;
    }
    EXPECT_GT(events, 0) << "at least one panel names a behavior's own event";
    EXPECT_TRUE(fs::exists(m_dir / name / "figure.png"));
  }
}

// Every event each paper behavior defines (not only those the shipped panels name) is reached on its
// shipped figure run, at the round trace.csv shows; "success" at the summary's success round.
TEST_F(FigureEventsTest, ShippedFiguresReachEveryEventTheirBehaviorDefines) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> figures = {
      {"fig1_rendezvous_leader", {"all_stopped"}},
      {"fig2_follow_leader", {"first_close", "second_close"}},
      {"fig3_circle", {"half_on_circle", "part2", "first_aware", "all_aware"}},
      {"fig4_com_rendezvous", {"heading_in", "leader_stop", "all_stopped"}},
  };
  for (const auto& [name, own] : figures) {
    SCOPED_TRACE(name);
    std::string panels = "[\"start\", \"success\"";
    for (const std::string& event : own) panels += ", \"" + event + "\"";
    panels += "]";
    std::string err;
    ASSERT_EQ(Bristle("run " + name + " --trace --figure --quiet --set render.width=64 --set render.height=64 --set " +
                          "'render.panels=" + panels + "' --out all-" + name,
                      &err),
              0)
        << err;
    const nlohmann::json summary = nlohmann::json::parse(ReadFile(m_dir / ("all-" + name) / "summary.json"));
    const Trace trace = ReadTrace(m_dir / ("all-" + name) / "trace.csv");
    ASSERT_EQ(summary["panels"].size(), own.size() + 2);
    for (const nlohmann::json& panel : summary["panels"]) {
      SCOPED_TRACE(panel.dump());
      EXPECT_TRUE(panel["reached"].get<bool>());
      const std::string event = panel["event"].get<std::string>();
      if (event == "success") {
        // The first round the criterion held on the run so far: where a run that stops on success ends
        // (fig1, fig3, fig4); follow_leader judges the whole run and keeps going (fig2).
        EXPECT_TRUE(summary["success"].get<bool>());
        if (name == "fig2_follow_leader") {
          EXPECT_LE(panel["event_round"].get<std::int64_t>(), summary["rounds"].get<std::int64_t>());
        } else {
          EXPECT_EQ(panel["event_round"], summary["rounds"]);
        }
      } else if (!(name == "fig4_com_rendezvous" && event == "all_stopped")) {
        // (D's all_stopped also needs speed 0, which trace.csv does not hold.)
        EXPECT_EQ(EventFromTrace(event, trace, summary["rounds"].get<std::int64_t>()), panel["event_round"]);
      }
    }
  }
}

TEST_F(FigureEventsTest, AnEventNeverReachedIsCaptionedSoAndShowsTheEnd) {
  std::ofstream(m_dir / "short.toml") << "behavior.name = \"follow_leader\"\nrobots = 8\nrounds = 30\n"
                                         "[render]\nwidth = 64\nheight = 64\n"
                                         "panels = [\"start\", \"first_close-5\", 20, 40, \"end - 3\"]\n";
  std::string err;
  ASSERT_EQ(Bristle("run short.toml --figure --quiet --out o", &err), 0) << err;
  const nlohmann::json panels = nlohmann::json::parse(ReadFile(m_dir / "o" / "summary.json"))["panels"];
  ASSERT_EQ(panels.size(), 5u);
  const nlohmann::json start = nlohmann::json::parse(
      R"json({"label": "a", "event": "start", "offset": 0, "event_round": 0, "round": 0, "reached": true,)json"
      R"json( "caption": "start: round 0", "description": "the initial placement (round 0)"})json");
  EXPECT_EQ(panels[0], start);
  EXPECT_FALSE(panels[1]["reached"].get<bool>());
  EXPECT_TRUE(panels[1]["round"].is_null());
  EXPECT_TRUE(panels[1]["event_round"].is_null());
  EXPECT_EQ(panels[1]["caption"], "first_close - 5: not reached (run ended at round 30; end shown)");
  EXPECT_EQ(panels[2]["caption"], "round 20");
  EXPECT_TRUE(panels[2]["event"].is_null());
  EXPECT_FALSE(panels[3]["reached"].get<bool>());
  EXPECT_EQ(panels[3]["caption"], "round 40: not reached (run ended at round 30; end shown)");
  EXPECT_EQ(panels[4]["round"], 27);
  EXPECT_EQ(panels[4]["caption"], "end (30) - 3: round 27");
  EXPECT_TRUE(fs::exists(m_dir / "o" / "figure.png"));
}

TEST_F(FigureEventsTest, ValidateRejectsAnUnknownEventNamingFileLineKeyAndTheBehaviorsEvents) {
  std::ofstream(m_dir / "bad.toml")
      << "behavior.name = \"follow_leader\"\n[render]\npanels = [\"start\", \"frist_close\"]\n";
  std::string err;
  EXPECT_EQ(Bristle("validate bad.toml", &err), 2);
  for (const char* word :
       {"bad.toml:3", "render.panels", "frist_close", "first_close", "second_close", "start", "end"}) {
    EXPECT_NE(err.find(word), std::string::npos) << word << " in: " << err;
  }
  // The circle's events are not follow_leader's.
  std::ofstream(m_dir / "other.toml") << "behavior.name = \"follow_leader\"\n[render]\npanels = [\"part2+2\"]\n";
  EXPECT_EQ(Bristle("validate other.toml", &err), 2);
  EXPECT_NE(err.find("unknown event 'part2'"), std::string::npos) << err;
}

}  // namespace
