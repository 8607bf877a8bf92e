// SPDX-License-Identifier: MIT
// The registry lists the paper's behaviors with documented parameters.
#include <gtest/gtest.h>

#include "bristle/api/filters.h"
#include "bristle/api/static_perception.h"
#include "bristle/behaviors/registry.h"

namespace bristle {
namespace {

TEST(Registry, EveryPaperBehaviorIsRegisteredWithVariantsAndDocs) {
  for (const char* name : {"scripted", "rendezvous_leader", "follow_leader", "circle", "com_rendezvous"}) {
    const BehaviorInfo* info = FindBehavior(name);
    ASSERT_NE(info, nullptr) << name;
    for (const ParamSpec& spec : info->params) EXPECT_FALSE(spec.doc.empty()) << name << "." << spec.name;
    if (std::string(name) == "scripted") continue;
    bool hasVariant = false;
    for (const ParamSpec& spec : info->params) hasVariant = hasVariant || spec.name == "variant";
    EXPECT_TRUE(hasVariant) << name;
    EXPECT_THROW(ResolveParams(info->params, {{"variant", std::string("loose")}}), ParamError) << name;
  }
}

TEST(Registry, EveryBehaviorBuildsAndRunsARoundWithinTheRadioCap) {
  for (const BehaviorInfo& info : Behaviors()) {
    for (const char* variant : {"literal", "robust"}) {
      std::map<std::string, ParamValue, std::less<>> given;
      if (info.name != "scripted") given["variant"] = std::string(variant);
      ControllerContext context;
      context.uid = 2;
      context.robot_count = 3;
      context.max_message_bytes = 32;
      auto controller = info.make(context, ResolveParams(info.params, given));
      StaticPerception p;
      p.self = 2;
      p.robot_count = 3;
      p.distances = {{1, 1.0}, {3, 2.0}};
      p.beacons = {{"P", 3.0}};
      const auto message = controller->Communicate(p);
      if (message) {
        EXPECT_LE(message->size, 32) << info.name;
      }
      const Decision decision = controller->Decide(p);
      EXPECT_GE(decision.command.speed, 0.0) << info.name;
    }
  }
}

TEST(Registry, ScriptedStillWorks) {
  const BehaviorInfo* info = FindBehavior("scripted");
  ControllerContext context;
  auto controller = info->make(context, ResolveParams(info->params, {{"speed", 0.05}}));
  StaticPerception p;
  const Decision decision = controller->Decide(p);
  EXPECT_DOUBLE_EQ(decision.command.speed, 0.05);
  EXPECT_EQ(decision.status, Status::Scripted);
}

TEST(Registry, PaperBehaviorsOfferEveryFilterDefaultingToNone) {
  for (const char* name : {"rendezvous_leader", "follow_leader", "circle", "com_rendezvous"}) {
    const BehaviorInfo* info = FindBehavior(name);
    ASSERT_NE(info, nullptr) << name;
    EXPECT_EQ(ResolveParams(info->params, {}).Text("filter"), "none") << name;
    for (const std::string& kind : FilterKindNames()) {
      EXPECT_NO_THROW(ResolveParams(info->params, {{"filter", kind}})) << name << " " << kind;
    }
    EXPECT_THROW(ResolveParams(info->params, {{"filter", std::string("kalman")}}), ParamError) << name;
  }
}

}  // namespace
}  // namespace bristle
