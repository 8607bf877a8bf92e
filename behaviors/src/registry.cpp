// SPDX-License-Identifier: MIT
// The explicit table of behaviors. A new behavior adds one entry here.
#include "bristle/behaviors/registry.h"

#include <array>

#include "bristle/behaviors/circle.h"
#include "bristle/behaviors/com_rendezvous.h"
#include "bristle/behaviors/follow_leader.h"
#include "bristle/behaviors/rendezvous_leader.h"
#include "bristle/behaviors/scripted.h"

namespace bristle {
namespace {

std::vector<BehaviorInfo> MakeTable() {
  std::vector<BehaviorInfo> table;
  table.push_back({"scripted", "fixed commands from the scenario (tests, contact studies)", ScriptedParams(),
                   [](const ControllerContext& context, const Params& params) -> std::unique_ptr<Controller> {
                     return std::make_unique<ScriptedController>(ScriptFor(context.uid, params));
                   }});
  table.push_back({"rendezvous_leader", "paper III.A: rendezvous around a stationary leader by distance alone",
                   RendezvousLeaderParams(),
                   [](const ControllerContext& context, const Params& params) -> std::unique_ptr<Controller> {
                     return std::make_unique<RendezvousLeaderController>(context.uid,
                                                                         MakeRendezvousLeaderConfig(context, params));
                   }});
  table.push_back({"follow_leader", "paper III.B: follow a leader on a pre-ordained course (transitive close set)",
                   FollowLeaderParams(),
                   [](const ControllerContext& context, const Params& params) -> std::unique_ptr<Controller> {
                     return std::make_unique<FollowLeaderController>(context.uid, MakeFollowLeaderConfig(context, params));
                   }});
  table.push_back({"circle", "paper III.C: equidistant counterclockwise travel around the potential field P",
                   CircleParams(),
                   [](const ControllerContext& context, const Params& params) -> std::unique_ptr<Controller> {
                     return std::make_unique<CircleController>(context.uid, context.robot_count,
                                                               MakeCircleConfig(context, params));
                   }});
  table.push_back({"com_rendezvous", "paper III.D: center-of-mass rendezvous with an elected leader",
                   ComRendezvousParams(),
                   [](const ControllerContext& context, const Params& params) -> std::unique_ptr<Controller> {
                     return std::make_unique<ComRendezvousController>(context.uid, context.robot_count,
                                                                      MakeComRendezvousConfig(context, params));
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
