// SPDX-License-Identifier: MIT
// The one behavior an image holds, chosen at build time (BRISTLE_MCU_BEHAVIOR_ID): the same
// construction as the registry's entry, without linking the other behaviors or their ParamSpecs.
#include <memory>

#include "bristle/api/controller.h"
#include "bristle/api/params.h"
#include "bristle/behaviors/circle.h"
#include "bristle/behaviors/com_rendezvous.h"
#include "bristle/behaviors/follow_leader.h"
#include "bristle/behaviors/rendezvous_leader.h"
#include "bristle/behaviors/scripted.h"

namespace bristle::mcu {

namespace {
// The harness alone: a controller that stands still (the baseline image, for the harness's share).
class IdleController final : public Controller {
 public:
  Decision Decide(const Perception& perception) override {
    (void)perception;
    return {};
  }
};
}  // namespace

std::unique_ptr<Controller> MakeController(const ControllerContext& context, const Params& params) {
#if BRISTLE_MCU_BEHAVIOR_ID == 1
  return std::make_unique<ScriptedController>(ScriptFor(context.uid, params));
#elif BRISTLE_MCU_BEHAVIOR_ID == 2
  return std::make_unique<RendezvousLeaderController>(context.uid, MakeRendezvousLeaderConfig(context, params));
#elif BRISTLE_MCU_BEHAVIOR_ID == 3
  return std::make_unique<FollowLeaderController>(context.uid, MakeFollowLeaderConfig(context, params));
#elif BRISTLE_MCU_BEHAVIOR_ID == 4
  return std::make_unique<CircleController>(context.uid, context.robot_count, MakeCircleConfig(context, params));
#elif BRISTLE_MCU_BEHAVIOR_ID == 5
  return std::make_unique<ComRendezvousController>(context.uid, context.robot_count,
                                                   MakeComRendezvousConfig(context, params));
#else
  (void)context;
  (void)params;
  return std::make_unique<IdleController>();
#endif
}

}  // namespace bristle::mcu
