// SPDX-License-Identifier: MIT
// Behavior parameters: defaults filled, unknown keys, types, ranges and choices refused by name.
#include <gtest/gtest.h>

#include <cmath>

#include "bristle/api/controller.h"
#include "bristle/api/params.h"
#include "bristle/api/static_perception.h"

namespace bristle {
namespace {

std::vector<ParamSpec> Specs() {
  return {{"depth", ParamType::Real, -0.05, -1.0, 0.0, {}, "derivative depth"},
          {"restarts", ParamType::Int, std::int64_t{3}, 0, 10, {}, "restart limit"},
          {"variant", ParamType::Text, std::string("robust"), 0, 0, {"literal", "robust"}, "which rules"},
          {"guard", ParamType::Bool, true, 0, 0, {}, "stop guard"},
          {"course", ParamType::Table, ParamTable{}, 0, 0, {}, "rows"}};
}

TEST(Params, DefaultsFillWhatIsNotGiven) {
  const Params p = ResolveParams(Specs(), {{"restarts", std::int64_t{5}}});
  EXPECT_EQ(p.Real("depth"), -0.05);
  EXPECT_EQ(p.Int("restarts"), 5);
  EXPECT_EQ(p.Text("variant"), "robust");
  EXPECT_TRUE(p.Bool("guard"));
  EXPECT_TRUE(p.Table("course").empty());
}

TEST(Params, AnIntegerIsAcceptedForAReal) {
  const Params p = ResolveParams(Specs(), {{"depth", std::int64_t{0}}});
  EXPECT_EQ(p.Real("depth"), 0.0);
}

TEST(Params, UnknownKeyIsNamedWithTheKnownOnes) {
  try {
    ResolveParams(Specs(), {{"dept", 1.0}});
    FAIL();
  } catch (const ParamError& error) {
    EXPECT_EQ(error.Key(), "dept");
    EXPECT_NE(std::string(error.what()).find("depth"), std::string::npos);
  }
}

TEST(Params, WrongTypeOutOfRangeAndBadChoiceAreRefused) {
  EXPECT_THROW(ResolveParams(Specs(), {{"guard", 1.0}}), ParamError);
  EXPECT_THROW(ResolveParams(Specs(), {{"depth", 0.5}}), ParamError);
  EXPECT_THROW(ResolveParams(Specs(), {{"restarts", std::int64_t{11}}}), ParamError);
  EXPECT_THROW(ResolveParams(Specs(), {{"variant", std::string("clever")}}), ParamError);
  EXPECT_THROW(ResolveParams(Specs(), {{"depth", std::nan("")}}), ParamError);
  EXPECT_THROW(ResolveParams(Specs(), {{"course", ParamTable{{1.0, std::nan("")}}}}), ParamError);
  try {
    ResolveParams(Specs(), {{"variant", std::string("clever")}});
  } catch (const ParamError& error) {
    EXPECT_NE(std::string(error.what()).find("'literal'"), std::string::npos);
  }
}

TEST(Params, TypedGettersRefuseOtherTypes) {
  const Params p = ResolveParams(Specs(), {});
  EXPECT_THROW((void)p.Int("depth"), ParamError);
  EXPECT_THROW((void)p.Real("missing"), ParamError);
}

TEST(Status, NamesRoundTrip) {
  for (int i = 0; i < kStatusCount; ++i) {
    const auto status = static_cast<Status>(i);
    EXPECT_EQ(StatusFromName(StatusName(status)), status);
  }
  EXPECT_EQ(StatusName(Status::OnCircle), "on_circle");
  EXPECT_FALSE(StatusFromName("bogus").has_value());
}

TEST(StaticPerception, ServesHandMadeReadings) {
  StaticPerception p;
  p.self = 2;
  p.distances = {{1, 0.5}, {3, 1.5}};
  p.beacons["P"] = 2.0;
  EXPECT_EQ(p.NeighborCount(), 2U);
  EXPECT_EQ(p.NeighborAt(1), 3U);
  EXPECT_EQ(p.Distance(3), 1.5);
  EXPECT_FALSE(p.Distance(4).has_value());
  EXPECT_EQ(p.BeaconDistance("P"), 2.0);
  EXPECT_THROW((void)p.NeighborAt(2), std::out_of_range);
}

}  // namespace
}  // namespace bristle
