// SPDX-License-Identifier: MIT
// The explicit table of behaviors. A new behavior adds one entry here.
#include "bristle/behaviors/registry.h"

#include <array>

#include "bristle/behaviors/scripted.h"

namespace bristle {
namespace {

std::vector<BehaviorInfo> MakeTable() {
  std::vector<BehaviorInfo> table;
  table.push_back({"scripted", "fixed commands from the scenario (tests, contact studies)", ScriptedParams(),
                   [](const ControllerContext& context, const Params& params) -> std::unique_ptr<Controller> {
                     return std::make_unique<ScriptedController>(ScriptFor(context.uid, params));
                   }});
  return table;
}

}  // namespace

std::span<const BehaviorInfo> Behaviors() {
  static const std::vector<BehaviorInfo> table = MakeTable();
  return table;
}

const BehaviorInfo* FindBehavior(std::string_view name) {
  for (const auto& info : Behaviors()) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

}  // namespace bristle
