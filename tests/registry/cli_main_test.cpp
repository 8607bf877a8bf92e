// SPDX-License-Identifier: MIT
// bristle::cli::Main with extra behaviors, called in-process as a downstream main calls it.
#include "bristle/cli/main.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/files.h"

namespace bristle {
namespace {

namespace fs = std::filesystem;

class Idle final : public Controller {
 public:
  Decision Decide(const Perception& p) override {
    (void)p;
    return {{0.0, 0.0}, Status::Stopped};
  }
};

BehaviorInfo IdleInfo(const std::string& name) {
  return {name, "stands still (cli test)", {}, [](const ControllerContext& context, const Params& params) {
            (void)context;
            (void)params;
            return std::unique_ptr<Controller>(std::make_unique<Idle>());
          }};
}

// Success in round 1, so a run with it ends there.
class FirstRound final : public Evaluator {
 public:
  void OnRound(const World& world) override { m_done = world.Round() >= 1; }
  bool WantsStop() const override { return m_done; }
  Outcome Result() const override {
    Outcome outcome;
    outcome.success = m_done;
    if (m_done) outcome.success_round = 1;
    return outcome;
  }

 private:
  bool m_done = false;
};

int CallMain(std::vector<std::string> words, const std::vector<BehaviorEntry>& extra) {
  words.insert(words.begin(), "my-bristle");
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  return cli::Main(static_cast<int>(words.size()), argv.data(), extra);
}

nlohmann::json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

TEST(CliMain, ExtraBehaviorsAreListedAndRunWithAndWithoutEvaluator) {
  const test::TempDir temp("bristle-cli-main", "run");
  const fs::path& dir = temp.Path();
  BehaviorEntry judged{
      IdleInfo("cli_judged"),
      [](const Params&, const WorldDef&) { return std::unique_ptr<Evaluator>(std::make_unique<FirstRound>()); },
      "",
      {},
      {}};
  testing::internal::CaptureStdout();
  ASSERT_EQ(CallMain({"list"}, {BehaviorEntry{IdleInfo("cli_plain"), {}, {}, {}, {}}, judged}), 0);
  const std::string listed = testing::internal::GetCapturedStdout();
  EXPECT_NE(listed.find("cli_plain: stands still (cli test)"), std::string::npos) << listed;
  EXPECT_NE(listed.find("cli_judged: stands still (cli test)"), std::string::npos) << listed;

  std::ofstream(dir / "plain.toml") << "behavior.name = \"cli_plain\"\nrobots = 3\nrounds = 12\n";
  std::ofstream(dir / "judged.toml") << "behavior.name = \"cli_judged\"\nrobots = 3\nrounds = 12\n";
  testing::internal::CaptureStdout();
  ASSERT_EQ(CallMain({"run", (dir / "plain.toml").string(), "--quiet", "--out", (dir / "plain").string()}, {}), 0);
  ASSERT_EQ(CallMain({"run", (dir / "judged.toml").string(), "--quiet", "--out", (dir / "judged").string()}, {}), 0);
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_NE(printed.find("no criterion after 12 rounds"), std::string::npos) << printed;
  EXPECT_NE(printed.find("success at round 1 after 1 rounds"), std::string::npos) << printed;
  const nlohmann::json plain = ReadJson(dir / "plain" / "summary.json");
  EXPECT_TRUE(plain["success"].is_null());
  EXPECT_EQ(plain["behavior"], "cli_plain");
  EXPECT_TRUE(plain["metrics"].contains("path_length_mean"));
  const nlohmann::json judgedSummary = ReadJson(dir / "judged" / "summary.json");
  EXPECT_EQ(judgedSummary["success"], true);
}

TEST(CliMain, NameClashWithAShippedBehaviorExitsTwoWithTheName) {
  testing::internal::CaptureStderr();
  EXPECT_EQ(CallMain({"list"}, {BehaviorEntry{IdleInfo("com_rendezvous"), {}, {}, {}, {}}}), 2);
  const std::string message = testing::internal::GetCapturedStderr();
  EXPECT_NE(message.find("behavior 'com_rendezvous' is already registered (a behavior shipped with Bristle"),
            std::string::npos)
      << message;
}

// Every way a downstream main may call it compiles and registers: no extras, empty braces, a braced list
// of BehaviorInfo, a vector of BehaviorInfo (generic metrics, "no criterion").
TEST(CliMain, EveryOverloadCompilesAndRegistersPlainBehaviors) {
  std::string list = "list";
  std::string program = "my-bristle";
  std::array<char*, 3> argv{program.data(), list.data(), nullptr};
  testing::internal::CaptureStdout();
  EXPECT_EQ(cli::Main(2, argv.data()), 0);
  EXPECT_EQ(cli::Main(2, argv.data(), {}), 0);
  EXPECT_EQ(cli::Main(2, argv.data(), {IdleInfo("cli_braced_info")}), 0);
  EXPECT_EQ(cli::Main(2, argv.data(), std::vector<BehaviorInfo>{IdleInfo("cli_vector_info")}), 0);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("cli_braced_info"), std::string::npos) << out;
  EXPECT_NE(out.find("cli_vector_info"), std::string::npos) << out;
}

}  // namespace
}  // namespace bristle
