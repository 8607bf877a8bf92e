// SPDX-License-Identifier: MIT
// The bristle command line as a library: a downstream project writes its own main around it and
// gets every subcommand (run with trace, contacts, frames, video and viewer; list, validate, sweep,
// merge, budget, figures, reproduce) for its own behaviors next to the shipped ones:
//
//   #include <bristle/cli/main.h>
//   int main(int argc, char** argv) { return bristle::cli::Main(argc, argv, {MyBehavior()}); }
//
// This header alone brings BehaviorInfo, ParamSpec, the controller API and the registry's
// BehaviorEntry (a behavior with its evaluator). docs/extending.md walks through it.
#pragma once

#include <initializer_list>
#include <utility>
#include <vector>

#include "bristle/api/controller.h"
#include "bristle/api/params.h"
#include "bristle/api/static_perception.h"
#include "bristle/behaviors/registry.h"
#include "bristle/metrics/evaluators.h"
#include "bristle/registry/registry.h"

// The installed package's data folder (scenarios), which its CMake config passes to programs linking
// bristle::cli; an installed program finds its own (<prefix>/share/bristle) first.
#ifdef BRISTLE_PACKAGE_DATA_DIR
#define BRISTLE_CLI_PACKAGE_DATA_DIR BRISTLE_PACKAGE_DATA_DIR
#else
#define BRISTLE_CLI_PACKAGE_DATA_DIR nullptr
#endif

namespace bristle::cli {

/// Main's work: registers `extra`, then parses and runs the command. `package_data_dir` may be null.
int RunMain(int argc, char** argv, std::vector<bristle::BehaviorEntry> extra, const char* package_data_dir);

/// Runs the command line on `argc`/`argv` with `extra` behaviors registered next to the shipped
/// ones (generic metrics, success "no criterion"). Returns the exit code: 0 success, 2 bad usage or
/// bad input (also a name in `extra` that is taken), 1 any other failure.
inline int Main(int argc, char** argv, std::vector<bristle::BehaviorInfo> extra) {
  std::vector<bristle::BehaviorEntry> entries;
  for (bristle::BehaviorInfo& info : extra) entries.push_back(bristle::BehaviorEntry{std::move(info), {}, {}, {}, {}});
  return RunMain(argc, argv, std::move(entries), BRISTLE_CLI_PACKAGE_DATA_DIR);
}

/// The same for a braced list, `Main(argc, argv, {MyBehavior()})`, and for none: `Main(argc, argv)` and
/// `Main(argc, argv, {})` (an initializer list is the best match for braces, so neither is ambiguous).
inline int Main(int argc, char** argv, std::initializer_list<bristle::BehaviorInfo> extra = {}) {
  return Main(argc, argv, std::vector<bristle::BehaviorInfo>(extra));
}

/// The same, for behaviors that bring their evaluator, main metric or field rules (BehaviorEntry).
inline int Main(int argc, char** argv, std::vector<bristle::BehaviorEntry> extra) {
  return RunMain(argc, argv, std::move(extra), BRISTLE_CLI_PACKAGE_DATA_DIR);
}

}  // namespace bristle::cli
