// SPDX-License-Identifier: MIT
// `bristle budget SCENARIO`: what one run asks of each robot's sensor, radio and memory (docs/budgets.md).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace bristle::app {

/// Options of `bristle budget`, as given on the command line.
struct BudgetArgs {
  std::string scenario;            ///< scenario file or shipped name
  std::string seed, noise, robots, rounds, out;  ///< optional overrides and the output folder
  std::vector<std::string> sets;   ///< --set key.path=value
  bool json = false;               ///< print budget.json to standard output instead of the table
  std::string instructions = "auto";  ///< count instructions under callgrind: auto (when valgrind is installed), on, off
};

/// Adds the `budget` subcommand to `app`, filling `args`; returns it (test `*subcommand` after parsing).
CLI::App* AddBudgetCommand(CLI::App& app, BudgetArgs& args);

/// Runs `bristle budget`: prints the table (or JSON) and, with --out, writes DIR/budget.json; returns the exit code.
/// Throws ScenarioError or UsageError for bad input (exit 2) and RunFailure when the run or a write fails.
int CommandBudget(const BudgetArgs& args);

}  // namespace bristle::app
