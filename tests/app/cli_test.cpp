// SPDX-License-Identifier: MIT
// The bristle command line, run as a user runs it: exit codes, messages, files written or not.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/files.h"
#include "support/process.h"

namespace {

// Whether this test (and so the bristle beside it) is built with AddressSanitizer, as the asan preset does.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizerBuild = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizerBuild = true;
#else
constexpr bool kAddressSanitizerBuild = false;
#endif
#else
constexpr bool kAddressSanitizerBuild = false;
#endif

namespace fs = std::filesystem;

using bristle::test::ReadFile;
using Result = bristle::test::Output;

class CliTest : public bristle::test::TempDirTest {
 protected:
  CliTest() : TempDirTest("bristle-cli") {}

  // Runs bristle with `args` (shell words, split without a shell) in the test folder; stdout and stderr captured apart.
  Result Bristle(const std::string& args) {
    Result result = bristle::test::RunCaptured(BRISTLE_BINARY, bristle::test::Words(args), m_dir);
    fs::remove(m_dir / "stdout.txt");
    fs::remove(m_dir / "stderr.txt");
    return result;
  }

  // True when nothing but the given files is in the test folder.
  std::vector<std::string> Entries() {
    std::vector<std::string> names;
    for (const auto& entry : fs::recursive_directory_iterator(m_dir))
      names.push_back(fs::relative(entry.path(), m_dir).string());
    return names;
  }
};

const std::string kScripted = "behavior.name = \"scripted\"\nrobots = 4\nrounds = 30\n";

TEST_F(CliTest, EveryShippedScenarioValidates) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(BRISTLE_SOURCE_DIR) / "scenarios")) {
    if (entry.path().extension() != ".toml") continue;
    ++count;
    const Result r = Bristle("validate '" + entry.path().string() + "'");
    EXPECT_EQ(r.code, 0) << entry.path() << "\n" << r.err;
    EXPECT_NE(r.out.find("valid"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("[behavior]"), std::string::npos) << r.out;
  }
  EXPECT_GE(count, 6);
}

TEST_F(CliTest, ShippedScenarioByName) {
  const Result r = Bristle("validate fig1_rendezvous_leader");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("robots = 15"), std::string::npos) << r.out;
}

TEST_F(CliTest, RunWritesTheDocumentedOutputs) {
  const Result r = Bristle("run contact_demo --out run --trace --contacts --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // not a terminal: no progress bar
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(m_dir / "run" / "summary.json"));
  for (const char* field : {"scenario", "behavior", "robots", "seed", "noise", "rounds", "success", "success_round",
                            "metrics", "contacts", "bytes_per_robot_round", "wall_seconds", "resolved", "version"}) {
    EXPECT_TRUE(summary.contains(field)) << field;
  }
  EXPECT_EQ(summary["scenario"], "contact_demo");
  EXPECT_EQ(summary["behavior"], "scripted");
  EXPECT_EQ(summary["robots"], 6);
  EXPECT_EQ(summary["rounds"], 120);
  EXPECT_TRUE(summary["metrics"].is_object());
  EXPECT_GT(summary["contacts"]["robot_robot"].get<int>(), 0);
  EXPECT_GT(summary["contacts"]["robot_wall"].get<int>(), 0);
  EXPECT_EQ(summary["resolved"]["behavior"]["name"], "scripted");
  const std::string trace = ReadFile(m_dir / "run" / "trace.csv");
  EXPECT_EQ(trace.substr(0, trace.find('\n')), "round,uid,x,y,heading,status");
  EXPECT_NE(trace.find("\n120,6,"), std::string::npos);
  const std::string contacts = ReadFile(m_dir / "run" / "contacts.csv");
  EXPECT_EQ(contacts.substr(0, contacts.find('\n')), "begin_round,end_round,a,b,kind,peak_impulse,x,y,approach_speed");
  const std::string robots = ReadFile(m_dir / "run" / "robots.csv");
  EXPECT_EQ(robots.substr(0, robots.find('\n')), "uid,contacts,contact_rounds,jam_rounds,path_length");
  EXPECT_NE(robots.find("\n6,"), std::string::npos) << robots;
  EXPECT_TRUE(summary["contacts"]["jam_rounds"].is_number_integer());
  EXPECT_NE(contacts.find(",left,wall,"), std::string::npos) << contacts;
  EXPECT_NE(contacts.find(",robot,"), std::string::npos) << contacts;
  for (const std::string& name : Entries()) EXPECT_EQ(name.find(".partial"), std::string::npos) << name;
}

TEST_F(CliTest, DefaultOutputFolderIsNamedByScenarioAndSeed) {
  Write("three.toml", kScripted);
  const Result r = Bristle("run three.toml --seed 4");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(m_dir / "out" / "three" / "seed-4" / "summary.json"));
}

TEST_F(CliTest, SetAndNoiseOverride) {
  Write("three.toml", kScripted);
  const Result r =
      Bristle("run three.toml --out o --noise 0.05 --set rounds=12 --set behavior.params.speed=0.04 --robots 3");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(m_dir / "o" / "summary.json"));
  EXPECT_DOUBLE_EQ(summary["noise"].get<double>(), 0.05);
  EXPECT_EQ(summary["rounds"], 12);
  EXPECT_EQ(summary["robots"], 3);
  EXPECT_DOUBLE_EQ(summary["resolved"]["behavior"]["params"]["speed"].get<double>(), 0.04);
  EXPECT_DOUBLE_EQ(summary["resolved"]["sensing"]["sigma"].get<double>(), 0.05);
}

struct BadInput {
  const char* name;
  const char* file;    // scenario text
  const char* args;    // extra arguments
  const char* expect;  // text the message must contain
};

TEST_F(CliTest, BadInputExitsTwoNamesTheProblemAndWritesNothing) {
  const BadInput cases[] = {
      {"malformed", "robots = 3\n[room\n", "", "bad.toml:2:"},
      {"unknown key", "behavior.name = \"scripted\"\n[robot]\ndiamter = 0.3\n", "", "did you mean 'robot.diameter'"},
      {"wrong type", "behavior.name = \"scripted\"\nrobots = \"ten\"\n", "", "robots: must be an integer"},
      {"n = 0", "behavior.name = \"scripted\"\n", "--robots 0", "--robots 0: robots: robots = 0 is out of range"},
      {"too many", "behavior.name = \"scripted\"\n", "--robots 5000", "cannot fit"},
      {"sigma < 0", "behavior.name = \"scripted\"\n", "--noise=-0.1", "sensing.sigma"},
      {"bad param", "behavior.name = \"scripted\"\n[behavior.params]\nsped = 1\n", "", "did you mean 'speed'"},
      {"unknown behavior", "behavior.name = \"circel\"\n", "", "did you mean 'circle'"},
  };
  for (const BadInput& c : cases) {
    Write("bad.toml", c.file);
    const Result r = Bristle(std::string("run bad.toml --out o --trace ") + c.args);
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(m_dir / "o")) << c.name;
    if (std::string(c.args).empty()) {
      EXPECT_EQ(Bristle("validate bad.toml").code, 2) << c.name;
    }
  }
}

TEST_F(CliTest, UnwritableOutExitsTwo) {
  Write("three.toml", kScripted);
  Write("plain-file", "x");
  const Result r = Bristle("run three.toml --out plain-file/sub");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("cannot create output folder"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(m_dir / "out"));
}

TEST_F(CliTest, BadUsageExitsTwo) {
  EXPECT_EQ(Bristle("run").code, 2);
  EXPECT_EQ(Bristle("run three.toml --no-such-option").code, 2);
  EXPECT_EQ(Bristle("frobnicate").code, 2);
  const Result missing = Bristle("run no_such_scenario");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("not found"), std::string::npos) << missing.err;
  Write("three.toml", kScripted);
  EXPECT_EQ(Bristle("run three.toml --size 800").code, 2);
  EXPECT_EQ(Bristle("run three.toml --set robots").code, 2);
  EXPECT_EQ(Bristle("--help").code, 0);
}

TEST_F(CliTest, SameSeedGivesIdenticalTrace) {
  const std::string args = " --seed 5 --noise 0.05 --rounds 150 --trace --quiet";
  ASSERT_EQ(Bristle("run fig1_rendezvous_leader --out a" + args).code, 0);
  ASSERT_EQ(Bristle("run fig1_rendezvous_leader --out b" + args).code, 0);
  const std::string a = ReadFile(m_dir / "a" / "trace.csv");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, ReadFile(m_dir / "b" / "trace.csv"));
  ASSERT_EQ(Bristle("run fig1_rendezvous_leader --out c --seed 6 --noise 0.05 --rounds 150 --trace --quiet").code, 0);
  EXPECT_NE(a, ReadFile(m_dir / "c" / "trace.csv"));
}

// physics.regions from the command line: the same trace and contacts on one thread or two, and
// summary.json says how many robots changed worlds and that none was missed.
TEST_F(CliTest, RegionsRunTheSameOnOneThreadOrTwoAndReportTheirMoves) {
  const std::string args =
      " --robots 300 --set room.size=18 --set physics.regions=2 --rounds 120 --trace --contacts --quiet";
  ASSERT_EQ(Bristle("run fig4_com_rendezvous --out one --set threads=1" + args).code, 0);
  ASSERT_EQ(Bristle("run fig4_com_rendezvous --out two --set threads=2" + args).code, 0);
  EXPECT_EQ(ReadFile(m_dir / "one" / "trace.csv"), ReadFile(m_dir / "two" / "trace.csv"));
  EXPECT_EQ(ReadFile(m_dir / "one" / "contacts.csv"), ReadFile(m_dir / "two" / "contacts.csv"));
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(m_dir / "two" / "summary.json"));
  ASSERT_TRUE(summary.contains("physics")) << summary.dump();
  EXPECT_EQ(summary["physics"]["regions"], 2);
  EXPECT_GT(summary["physics"]["migrations"].get<std::int64_t>(), 0) << "the swarm gathers across the strip edge";
  EXPECT_EQ(summary["physics"]["region_misses"], 0);
  EXPECT_EQ(summary["resolved"]["physics"]["regions"], 2);
  ASSERT_EQ(Bristle("run fig4_com_rendezvous --out default --robots 30 --rounds 5 --quiet").code, 0);
  EXPECT_FALSE(nlohmann::json::parse(ReadFile(m_dir / "default" / "summary.json")).contains("physics"));
}

TEST_F(CliTest, ListShowsBehaviorsParametersAndScenarios) {
  const Result r = Bristle("list");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* word : {"scripted", "rendezvous_leader", "follow_leader", "circle", "com_rendezvous", "turn_deg",
                           "fig1_rendezvous_leader", "contact_demo"}) {
    EXPECT_NE(r.out.find(word), std::string::npos) << word;
  }
  EXPECT_EQ(r.out.find("INVALID"), std::string::npos) << r.out;
}

TEST_F(CliTest, FramesAndFigure) {
  Write("three.toml", kScripted + "[render]\nwidth = 64\nheight = 64\nevery = 10\npanels = [\"start\", 10, \"end\"]\n");
  const Result r = Bristle("run three.toml --out o --frames --figure --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(m_dir / "o" / "frames" / "frame_000000.png"));
  EXPECT_TRUE(fs::exists(m_dir / "o" / "frames" / "frame_000003.png"));
  EXPECT_TRUE(fs::exists(m_dir / "o" / "figure.png"));
}

// budget's compute figures: Decide time on one thread with a spread, and instructions under callgrind.
TEST_F(CliTest, BudgetReportsComputePerDecideAndRobotRound) {
  Write("s.toml", "behavior.name = \"com_rendezvous\"\nrobots = 6\nrounds = 40\n");
  const Result r = Bristle("budget s.toml --json --instructions off --out b");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json json = nlohmann::json::parse(r.out);
  EXPECT_EQ(json, nlohmann::json::parse(ReadFile(m_dir / "b" / "budget.json")));
  const nlohmann::json& compute = json["compute"];
  EXPECT_EQ(compute["threads"], 1);
  EXPECT_EQ(compute["decide_calls_timed"], json["calls"]["decide"]);
  EXPECT_EQ(compute["decide_rounds"], json["rounds"]);
  EXPECT_GT(compute["decide_ns_median"].get<double>(), 0.0);  // com_rendezvous reads n - 1 robots every Decide
  EXPECT_LE(compute["decide_ns_p10"].get<double>(), compute["decide_ns_median"].get<double>());
  EXPECT_LE(compute["decide_ns_median"].get<double>(), compute["decide_ns_p90"].get<double>());
  EXPECT_GT(compute["ns_per_robot_round"].get<double>(), 0.0);
  EXPECT_TRUE(compute["instructions_per_robot_round"].is_null());
  const Result text = Bristle("budget s.toml --instructions off");
  EXPECT_NE(text.out.find("ns per Decide (median over 40 rounds"), std::string::npos) << text.out;
  EXPECT_EQ(Bristle("budget s.toml --instructions sometimes").code, 2);
}

TEST_F(CliTest, BudgetCountsInstructionsUnderCallgrindWhenValgrindIsInstalled) {
  Write("s.toml", "behavior.name = \"com_rendezvous\"\nrobots = 6\nrounds = 20\n");
  if (kAddressSanitizerBuild) {
    // Valgrind cannot run an AddressSanitizer program: auto leaves the count out, on says why.
    const Result automatic = Bristle("budget s.toml --json");
    ASSERT_EQ(automatic.code, 0) << automatic.err;
    EXPECT_TRUE(nlohmann::json::parse(automatic.out)["compute"]["instructions_per_robot_round"].is_null());
    const Result on = Bristle("budget s.toml --json --instructions on");
    EXPECT_EQ(on.code, 2);
    EXPECT_NE(on.err.find("AddressSanitizer"), std::string::npos) << on.err;
    return;
  }
  if (!bristle::test::OnPath("valgrind")) GTEST_SKIP() << "valgrind is not installed";
  const Result r = Bristle("budget s.toml --json --instructions on");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json compute = nlohmann::json::parse(r.out)["compute"];
  EXPECT_EQ(compute["instructions_counter"], "callgrind");
  // Each Decide at least looks at its 5 readings and its inbox: far more than a handful of instructions.
  EXPECT_GT(compute["instructions_per_robot_round"].get<double>(), 50.0);
  // The same run counted twice gives the same count (callgrind is deterministic; only the clock is not).
  const nlohmann::json again = nlohmann::json::parse(Bristle("budget s.toml --json --instructions on").out)["compute"];
  EXPECT_DOUBLE_EQ(again["instructions_per_robot_round"].get<double>(),
                   compute["instructions_per_robot_round"].get<double>());
}

}  // namespace

// The four paper figures come first, in order; the crowding figure follows, marked beyond the paper, with its
// contacts.png.
TEST_F(CliTest, FiguresPageEndsWithTheCrowdBeyondThePaper) {
  const Result r = Bristle("figures --out figs --quiet --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string index = ReadFile(m_dir / "figs" / "index.html");
  std::size_t at = 0;
  for (const char* heading :
       {"<h2>Fig. 1:", "<h2>Fig. 2:", "<h2>Fig. 3:", "<h2>Fig. 4:", "<h1>Beyond the paper</h1>",
        "<h2>Beyond the paper: crowded follow the leader", "<img src=\"crowded_follow_leader/contacts.png\"",
        "<h2>Beyond the paper: follow the leader through a doorway", "<h2>Beyond the paper: center-of-mass rendezvous "
        "around a pillar", "<h2>Beyond the paper: rendezvous with a stationary leader in a round arena"}) {
    const std::size_t found = index.find(heading, at);
    ASSERT_NE(found, std::string::npos) << heading << " after offset " << at;
    at = found;
  }
  EXPECT_TRUE(fs::exists(m_dir / "figs" / "crowded_follow_leader" / "contacts.png"));
  EXPECT_TRUE(fs::exists(m_dir / "figs" / "crowded_follow_leader" / "figure.png"));
  for (const char* name : {"doorway_follow_leader", "pillar_com_rendezvous", "arena_rendezvous_leader"}) {
    EXPECT_TRUE(fs::exists(m_dir / "figs" / name / "figure.png")) << name;
  }
  // Each figure's table has one contacts row and one bytes row, not the metrics' copies as well.
  const auto count = [&index](const std::string& text) {
    std::size_t n = 0;
    for (std::size_t k = index.find(text); k != std::string::npos; k = index.find(text, k + 1)) ++n;
    return n;
  };
  const std::size_t figures = count("<tr><th>scenario</th>");
  EXPECT_EQ(figures, 8u);
  EXPECT_EQ(count("<tr><th>contacts</th>"), figures);
  EXPECT_EQ(count("<tr><th>bytes per robot per round</th>"), figures);
  EXPECT_EQ(count("contacts_robot_"), 0u);
  EXPECT_EQ(count("<th>bytes_per_robot_round</th>"), 0u);
}
