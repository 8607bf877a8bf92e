// SPDX-License-Identifier: MIT
// `bristle budget SCENARIO`: one measured run; the numbers come from bristle/studies/budget.h.
#include "budget.h"

#include <fmt/format.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define BRISTLE_HAVE_CALLGRIND 1
#else
#define BRISTLE_HAVE_CALLGRIND 0
#endif

// Valgrind cannot run a program built with AddressSanitizer (both want the same shadow memory), so a
// sanitized bristle never counts instructions: auto skips the count, on says why it cannot.
#if defined(__SANITIZE_ADDRESS__)
#define BRISTLE_SANITIZED_BUILD 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BRISTLE_SANITIZED_BUILD 1
#endif
#endif
#ifndef BRISTLE_SANITIZED_BUILD
#define BRISTLE_SANITIZED_BUILD 0
#endif

#include "bristle/engine/world.h"
#include "bristle/studies/budget.h"
#include "bristle/scenarios/scenario.h"
#include "files.h"

extern char** environ;

namespace bristle::app {
namespace {
// --instructions value of the counted run this command starts under callgrind (not for users).
constexpr const char* kCallgrindChild = "callgrind-child";
}  // namespace

CLI::App* AddBudgetCommand(CLI::App& app, BudgetArgs& args) {
  CLI::App* budget = app.add_subcommand(
      "budget", "measure the sensing, radio and memory one run needs per robot per round (docs/budgets.md)");
  budget->add_option("scenario", args.scenario, "scenario file, or the name of a shipped scenario")->required();
  budget->add_option("--seed", args.seed, "seed of noise and placement (sets seed)");
  budget->add_option("--noise", args.noise, "distance noise standard deviation, room units (sets sensing.sigma)");
  budget->add_option("--robots", args.robots, "number of robots (sets robots)");
  budget->add_option("--rounds", args.rounds, "round limit (sets rounds)");
  budget->add_option("--set", args.sets, "set any scenario key: --set key.path=value (repeatable)");
  budget->add_option("--out", args.out, "write DIR/budget.json");
  budget->add_flag("--json", args.json, "print budget.json to standard output instead of the table");
  budget->add_option("--instructions", args.instructions,
                     "count instructions per robot-round in a second run under valgrind's callgrind: auto (when "
                     "valgrind is installed), on, off")
      ->check(CLI::IsMember({"auto", "on", "off", kCallgrindChild}))
      ->capture_default_str();
  return budget;
}

namespace {

// Toggles callgrind's collection around the controllers' own work (the measuring run under valgrind).
class CallgrindMeter final : public WorkMeter {
 public:
  void Resume() override { Toggle(); }
  void Pause() override { Toggle(); }

 private:
  static void Toggle() {
#if BRISTLE_HAVE_CALLGRIND
    CALLGRIND_TOGGLE_COLLECT;
#endif
  }
};

// Runs `argv` (argv[0] looked up on PATH) with standard output to `out` and standard error to `err`;
// returns its exit status, or -1 when it could not start (not installed).
int Spawn(const std::vector<std::string>& words, const std::filesystem::path& out, const std::filesystem::path& err) {
  std::vector<char*> argv;
  std::vector<std::string> copy = words;
  for (std::string& word : copy) argv.push_back(word.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int started = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string ReadText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs this program's budget again under callgrind, counting only the controllers' work (as
// scripts/budget/compute.sh does), and returns the instructions per robot-round; nullopt when valgrind
// is missing. Throws RunFailure when the counted run fails.
std::optional<double> CountInstructions(const std::filesystem::path& file, const BudgetArgs& args) {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return std::nullopt;
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / fmt::format("bristle-budget-{}", static_cast<long>(getpid()));
  std::filesystem::create_directories(tmp, error);
  struct Cleanup {
    std::filesystem::path dir;
    ~Cleanup() {
      std::error_code ignored;
      std::filesystem::remove_all(dir, ignored);
    }
  } cleanup{tmp};
  std::vector<std::string> words = {"valgrind", "--tool=callgrind", "--collect-atstart=no",
                                    "--callgrind-out-file=" + (tmp / "callgrind.out").string(), self.string(),
                                    "budget", std::filesystem::absolute(file).string(), "--json",
                                    "--instructions", kCallgrindChild};
  auto add = [&words](const char* option, const std::string& value) {
    if (value.empty()) return;
    words.emplace_back(option);
    words.push_back(value);
  };
  add("--seed", args.seed);
  add("--noise", args.noise);
  add("--robots", args.robots);
  add("--rounds", args.rounds);
  for (const std::string& set : args.sets) add("--set", set);
  const int status = Spawn(words, tmp / "report.json", tmp / "valgrind.log");
  if (status == -1 || status == 127) return std::nullopt;
  if (status != 0) {
    throw RunFailure(fmt::format("the instruction count under callgrind failed (exit {}): {}", status,
                                 ReadText(tmp / "valgrind.log")));
  }
  const nlohmann::json child = nlohmann::json::parse(ReadText(tmp / "report.json"));
  std::istringstream counts(ReadText(tmp / "callgrind.out"));
  std::optional<double> total;
  for (std::string line; std::getline(counts, line);) {
    if (line.rfind("totals:", 0) == 0 || (!total && line.rfind("summary:", 0) == 0)) total = std::stod(line.substr(line.find(':') + 1));
  }
  if (!total) throw RunFailure("callgrind wrote no totals line in " + (tmp / "callgrind.out").string());
  const double robot_rounds = child.at("robots").get<double>() * std::max(1.0, child.at("rounds").get<double>());
  return *total / robot_rounds;
}

}  // namespace

int CommandBudget(const BudgetArgs& args) {
  const auto file = FindScenarioFile(args.scenario);
  if (!file) {
    throw UsageError(fmt::format("scenario '{}' not found: not a file, and not a shipped scenario in {} (see `bristle list`)",
                                 args.scenario, ShippedScenarioDir().string()));
  }
  const Scenario scenario =
      LoadScenarioFile(*file, OptionOverrides(args.sets, args.seed, args.noise, args.robots, args.rounds));
  // The folder is checked before the run, so a bad --out costs no simulation.
  if (!args.out.empty()) PrepareOutputDir(args.out);

  const bool counted_run = args.instructions == kCallgrindChild;
  BudgetReport report;
  try {
    CallgrindMeter callgrind;
    report = MeasureBudget(scenario, counted_run ? &callgrind : nullptr);
  } catch (const ControllerError& error) {
    throw RunFailure(fmt::format("robot {} broke the controller contract in round {}: {}", error.Robot(), error.Round(),
                                 error.what()));
  }
  if (BRISTLE_SANITIZED_BUILD && args.instructions == "on") {
    throw UsageError(
        "--instructions on: this bristle is built with AddressSanitizer, which valgrind cannot run; count "
        "instructions with a release build, or use --instructions off");
  }
  if (!BRISTLE_SANITIZED_BUILD && (args.instructions == "auto" || args.instructions == "on")) {
    report.compute.instructions_per_robot_round = CountInstructions(*file, args);
    if (report.compute.instructions_per_robot_round) {
      report.compute.instructions_counter = "callgrind";
    } else if (args.instructions == "on") {
      throw UsageError("--instructions on: valgrind is not installed (apt-get install valgrind), or use --instructions off");
    }
  }
  const std::string json = BudgetJson(report).dump(2) + "\n";
  if (!args.out.empty()) WriteFileAtomic(std::filesystem::path(args.out) / "budget.json", json);
  std::cout << (args.json ? json : BudgetText(report));
  return 0;
}

}  // namespace bristle::app
