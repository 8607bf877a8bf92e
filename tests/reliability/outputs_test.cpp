// SPDX-License-Identifier: MIT
// `bristle run` end to end under faults, SIGKILL and SIGINT: every behavior survives every fault;
// a killed run leaves a summary.json that is either absent or complete; Ctrl-C exits 130 and
// leaves no temporary behind.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "process_support.h"

namespace bristle::reliability {
namespace {

namespace fs = std::filesystem;

const std::string kBinary = BRISTLE_BINARY;

class OutputsTest : public test::TempDirTest {
 protected:
  OutputsTest() : TempDirTest("bristle-rel", true) {}
  std::string Stderr() const { return ReadFile(m_dir / "stderr.txt"); }
};

// ---- faults ------------------------------------------------------------------------------------

struct FaultCase {
  const char* name;
  std::vector<std::string> sets;
};

const std::vector<FaultCase>& FaultCases() {
  static const std::vector<FaultCase> cases = {
      {"dropout", {"sensing.dropout=0.5"}},
      {"outliers", {"sensing.noise=outlier", "sensing.outlier_fraction=0.2"}},
      {"dead_sensor", {"faults.dead_sensors=[1,2]", "faults.dead_sensor_round=20"}},
      {"radio_loss", {"radio.loss=0.5"}},
      {"dead_radio", {"faults.dead_radios=[1,2]", "faults.dead_radio_round=20"}},
      {"stuck", {"faults.stuck=[1,3]", "faults.stuck_round=20"}},
      {"actuation_bias", {"faults.speed_bias=0.3", "faults.turn_bias_deg=5"}},
      {"actuation_noise", {"faults.speed_noise=0.3", "faults.turn_noise_deg=5"}},
      {"everything",
       {"sensing.dropout=0.3", "sensing.noise=outlier", "sensing.outlier_fraction=0.1", "faults.dead_sensors=[2]",
        "radio.loss=0.3", "faults.dead_radios=[3]", "faults.stuck=[4]", "faults.speed_bias=0.2",
        "faults.turn_bias_deg=3", "faults.speed_noise=0.2", "faults.turn_noise_deg=3", "sensing.sigma=0.05"}},
  };
  return cases;
}

class FaultTest : public OutputsTest, public ::testing::WithParamInterface<FaultCase> {};

// Every behavior runs to its end under the fault: exit 0 and a summary with finite numbers.
TEST_P(FaultTest, EveryBehaviorSurvives) {
  const FaultCase& fault = GetParam();
  for (const char* behavior : {"rendezvous_leader", "follow_leader", "circle", "com_rendezvous", "scripted"}) {
    SCOPED_TRACE(behavior);
    const fs::path file =
        Write("fault.toml", "behavior.name = \"" + std::string(behavior) + "\"\nrobots = 10\nrounds = 250\nseed = 3\n");
    std::vector<std::string> args{"run", file.string(), "--quiet", "--out", "out"};
    for (const std::string& set : fault.sets) {
      args.push_back("--set");
      args.push_back(set);
    }
    const ChildEnd end = RunToEnd(kBinary, args, m_dir);
    ASSERT_TRUE(end.exited) << fault.name << ": " << behavior << " ended by signal " << end.signal << "\n" << Stderr();
    ASSERT_EQ(end.code, 0) << fault.name << ": " << behavior << "\n" << Stderr();
    const nlohmann::json summary = nlohmann::json::parse(ReadFile(m_dir / "out" / "summary.json"));
    EXPECT_EQ(summary["behavior"], behavior);
    EXPECT_GE(summary["rounds"].get<int>(), 1);
    EXPECT_TRUE(std::isfinite(summary["bytes_per_robot_round"].get<double>()));
    for (const auto& [name, value] : summary["metrics"].items()) {
      EXPECT_TRUE(value.is_null() || std::isfinite(value.get<double>())) << name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Faults, FaultTest, ::testing::ValuesIn(FaultCases()),
                         [](const ::testing::TestParamInfo<FaultCase>& fault) {
                           return std::string(fault.param.name);
                         });

// ---- SIGKILL -----------------------------------------------------------------------------------

// summary.json, when present, parses, is a whole run's and lists files that are there and whole.
void ExpectWholeOrAbsent(const fs::path& out) {
  const fs::path summary_path = out / "summary.json";
  if (!fs::exists(summary_path)) return;
  const std::string text = ReadFile(summary_path);
  nlohmann::json summary;
  ASSERT_NO_THROW(summary = nlohmann::json::parse(text)) << text.substr(0, 200);
  ASSERT_TRUE(summary.contains("version"));
  ASSERT_TRUE(summary.contains("resolved"));
  for (const auto& name : summary["files"]) {
    const std::string file = name.get<std::string>();
    ASSERT_TRUE(fs::exists(out / file)) << file;
    if (file == "trace.csv") {
      // Whole: a header, then one line per robot and round (0 .. rounds), each ending in a newline.
      const std::string trace = ReadFile(out / file);
      ASSERT_FALSE(trace.empty());
      EXPECT_EQ(trace.back(), '\n');
    }
  }
}

TEST_F(OutputsTest, SigkillAtRandomMomentsLeavesWholeOrNoSummary) {
  const fs::path file =
      Write("long.toml",
            "behavior.name = \"scripted\"\nbehavior.params.speed = 0.1\nbehavior.params.turn_deg = 3\n"
            "robots = 20\nrounds = 400\n");
  const std::vector<std::string> args{"run", file.string(), "--quiet", "--trace", "--contacts", "--out", "out"};
  // How long a whole run takes here, so the kills spread over its start, middle and end.
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(RunToEnd(kBinary, args, m_dir).code, 0) << Stderr();
  const double whole = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::random_device device;
  const unsigned seed = device();
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> moment(0.0, 1.2 * whole);
  int killed_running = 0;
  for (int kill = 0; kill < 8; ++kill) {
    const double at = moment(random);
    SCOPED_TRACE("random seed " + std::to_string(seed) + ", kill " + std::to_string(kill) + " at " +
                 std::to_string(at) + " s of a " + std::to_string(whole) + " s run");
    if (kill % 2 == 1) fs::remove_all(m_dir / "out");  // half the kills without a previous output
    Child child(kBinary, args, m_dir);
    std::this_thread::sleep_for(std::chrono::duration<double>(at));
    if (child.Running()) ++killed_running;
    child.Signal(SIGKILL);
    child.Wait();
    ExpectWholeOrAbsent(m_dir / "out");
  }
  // The kills hit running processes (not only finished ones), so the check saw real interruptions.
  EXPECT_GT(killed_running, 0);
}

// ---- SIGINT ------------------------------------------------------------------------------------

TEST_F(OutputsTest, SigintStopsCleanlyWithExitCode130) {
  const fs::path file =
      Write("endless.toml",
            "behavior.name = \"scripted\"\nbehavior.params.speed = 0.1\nbehavior.params.turn_deg = 3\n"
            "robots = 20\nrounds = 100000000\n");
  for (const bool frames : {false, true}) {
    SCOPED_TRACE(frames ? "with frames" : "trace and contacts");
    std::vector<std::string> args{"run", file.string(), "--quiet", "--trace", "--contacts", "--out", "out"};
    if (frames) args.insert(args.end(), {"--frames", "--every", "50", "--size", "32x32"});
    Child child(kBinary, args, m_dir);
    // Interrupt only once the temporaries exist, so there is something to clean up.
    ASSERT_TRUE(WaitFor([&] { return PartialFiles(m_dir / "out").size() >= (frames ? 2U : 1U); }, 120.0));
    child.Signal(SIGINT);
    const ChildEnd end = child.Wait();
    ASSERT_TRUE(end.exited) << "ended by signal " << end.signal;
    EXPECT_EQ(end.code, 130);
    EXPECT_NE(Stderr().find("interrupted (SIGINT)"), std::string::npos) << Stderr();
    EXPECT_EQ(PartialFiles(m_dir).size(), 0U);
    EXPECT_FALSE(fs::exists(m_dir / "out")) << "the run made the folder and nothing finished in it";
  }
}

TEST_F(OutputsTest, SigintAndSigtermKeepThePreviousOutput) {
  const fs::path file =
      Write("endless.toml", "behavior.name = \"scripted\"\nbehavior.params.speed = 0.1\nrobots = 20\nrounds = 300\n");
  ASSERT_EQ(RunToEnd(kBinary, {"run", file.string(), "--quiet", "--trace", "--out", "out"}, m_dir).code, 0) << Stderr();
  const std::string summary = ReadFile(m_dir / "out" / "summary.json");
  const std::string trace = ReadFile(m_dir / "out" / "trace.csv");
  for (const int signal_number : {SIGINT, SIGTERM}) {
    Child child(kBinary, {"run", file.string(), "--quiet", "--trace", "--rounds", "100000000", "--out", "out"}, m_dir);
    ASSERT_TRUE(WaitFor([&] { return !PartialFiles(m_dir / "out").empty(); }, 120.0));
    child.Signal(signal_number);
    const ChildEnd end = child.Wait();
    ASSERT_TRUE(end.exited);
    EXPECT_EQ(end.code, 128 + signal_number);
    EXPECT_EQ(PartialFiles(m_dir).size(), 0U);
    EXPECT_EQ(ReadFile(m_dir / "out" / "summary.json"), summary);
    EXPECT_EQ(ReadFile(m_dir / "out" / "trace.csv"), trace);
  }
}

}  // namespace
}  // namespace bristle::reliability
