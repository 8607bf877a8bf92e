// SPDX-License-Identifier: MIT
// Fuzz target: the scenario loader. The input is a scenario file, optionally followed by NUL
// separated --set arguments ("key.path=value"). Any input must end in a loaded scenario or a
// ScenarioError; anything else (a crash, another exception, a sanitizer report, a hang) is a bug.
// A loaded scenario must also survive the round trip through ResolvedToml and, when small, be
// placed by BuildWorld.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "bristle/scenarios/scenario.h"
#include "bristle/scenarios/setup.h"

namespace {

// Small enough to place in a fuzzer iteration (placement is up to 2000 tries a robot).
constexpr int kMaxPlacedRobots = 200;
constexpr std::size_t kMaxSets = 16;

void CheckOne(std::string_view data) {
  const std::size_t nul = data.find('\0');
  const std::string_view text = data.substr(0, nul);
  std::vector<bristle::Override> overrides;
  try {
    if (nul != std::string_view::npos) {
      std::string_view rest = data.substr(nul + 1);
      while (!rest.empty() && overrides.size() < kMaxSets) {
        const std::size_t end = rest.find('\0');
        overrides.push_back(bristle::ParseSetOption(rest.substr(0, end)));
        rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
      }
    }
    const bristle::Scenario scenario = bristle::ParseScenario(text, "fuzz.toml", overrides);
    // The resolved scenario is documented to load back to the same scenario.
    const std::string resolved = bristle::ResolvedToml(scenario);
    const bristle::Scenario again = bristle::ParseScenario(resolved, "resolved.toml");
    if (bristle::ResolvedToml(again) != resolved) std::abort();
    if (scenario.robots <= kMaxPlacedRobots) bristle::BuildWorld(scenario);
  } catch (const bristle::ScenarioError&) {
    // A clear error is the expected answer to bad input.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  CheckOne(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
