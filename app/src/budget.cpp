// SPDX-License-Identifier: MIT
// `bristle budget SCENARIO`: one measured run; the numbers come from bristle/scenarios/budget.h.
#include "budget.h"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "bristle/engine/world.h"
#include "bristle/scenarios/budget.h"
#include "bristle/scenarios/scenario.h"
#include "files.h"

namespace bristle::app {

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
  return budget;
}

int CommandBudget(const BudgetArgs& args) {
  const auto file = FindScenarioFile(args.scenario);
  if (!file) {
    throw UsageError(fmt::format("scenario '{}' not found: not a file, and not a shipped scenario in {} (see `bristle list`)",
                                 args.scenario, ShippedScenarioDir().string()));
  }
  std::vector<Override> overrides;
  for (const std::string& set : args.sets) overrides.push_back(ParseSetOption(set));
  auto add = [&](const std::string& value, const char* key, const char* option) {
    if (!value.empty()) overrides.push_back({key, value, std::string(option) + " " + value});
  };
  add(args.seed, "seed", "--seed");
  add(args.noise, "sensing.sigma", "--noise");
  add(args.robots, "robots", "--robots");
  add(args.rounds, "rounds", "--rounds");
  const Scenario scenario = LoadScenarioFile(*file, overrides);
  // The folder is checked before the run, so a bad --out costs no simulation.
  if (!args.out.empty()) PrepareOutputDir(args.out);

  BudgetReport report;
  try {
    report = MeasureBudget(scenario);
  } catch (const ControllerError& error) {
    throw RunFailure(fmt::format("robot {} broke the controller contract in round {}: {}", error.Robot(), error.Round(),
                                 error.what()));
  }
  const std::string json = BudgetJson(report).dump(2) + "\n";
  if (!args.out.empty()) WriteFileAtomic(std::filesystem::path(args.out) / "budget.json", json);
  std::cout << (args.json ? json : BudgetText(report));
  return 0;
}

}  // namespace bristle::app
