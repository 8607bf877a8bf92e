// SPDX-License-Identifier: MIT
// The paper's four algorithms on the real engine at the paper's sizes, judged by their
// evaluators over 20 seeds (sigma = 0), and A's robust-versus-literal comparison at sigma = 0.1.
#include <gtest/gtest.h>

#include <cstdio>

#include "run_support.h"

namespace bristle::testing {
namespace {

constexpr int kSeeds = 20;
// The circle's noise guard: seeds the noise-aware rules solved at sigma 0.05 (measured 4/4, and 0/4 before
// them), and how many must still succeed.
constexpr std::uint64_t kCircleGuardSeeds[] = {1, 3, 4, 5};
constexpr int kCircleGuardNeed = 3;

struct Tally {
  int success = 0;
  std::vector<bool> each;
};

using ParamMap = std::map<std::string, ParamValue, std::less<>>;

Tally RunSeeds(const std::string& behavior, int n, double sigma, const std::string& variant, std::int64_t maxRounds,
               bool beacon, bool leaderAtCentre, ParamMap extra = {}, int seeds = kSeeds) {
  Tally tally;
  extra["variant"] = variant;
  for (int seed = 1; seed <= seeds; ++seed) {
    RunSpec spec{behavior, n, static_cast<std::uint64_t>(seed), sigma, extra, maxRounds, beacon, leaderAtCentre, {}};
    const Outcome outcome = RunBehavior(spec);
    tally.each.push_back(outcome.success);
    tally.success += outcome.success ? 1 : 0;
    if (outcome.success) {
      EXPECT_TRUE(outcome.success_round.has_value());
    } else {
      EXPECT_FALSE(outcome.success_round.has_value()) << behavior << " seed " << seed;
    }
  }
  std::printf("%s n=%d sigma=%.2f %s: %d/%d\n", behavior.c_str(), n, sigma, variant.c_str(), tally.success, seeds);
  return tally;
}

// Seeds won by `a` alone minus seeds won by `b` alone (paired seeds).
int PairedLead(const Tally& a, const Tally& b) {
  int lead = 0;
  for (std::size_t i = 0; i < a.each.size() && i < b.each.size(); ++i) {
    lead += (a.each[i] && !b.each[i] ? 1 : 0) - (b.each[i] && !a.each[i] ? 1 : 0);
  }
  return lead;
}

TEST(Integration, RendezvousLeaderRobustSucceedsAtSigmaZero) {
  // The leader stands at the room centre, clear of the walls, as in Fig. 1.
  EXPECT_GE(RunSeeds("rendezvous_leader", 15, 0.0, "robust", 3000, false, true).success, 19);
}

TEST(Integration, RendezvousLeaderRobustSucceedsAtSigmaZeroWithTheLeaderAnywhere) {
  // The fig1 scenario: the leader is scattered like everyone else and often stands near a
  // wall, where the crowd is one-sided and its edge lies past the touch bound. The blocked
  // stop (blocked_touch_factor) lets the last robots stop there (measured: 20/20 against
  // 14/20 without it, docs/behaviors.md); the paired check runs seeds 1-10 (2, 7, 9, 10 fail without).
  const Tally with = RunSeeds("rendezvous_leader", 15, 0.0, "robust", 3000, false, false);
  EXPECT_GE(with.success, 19);
  const Tally without =
      RunSeeds("rendezvous_leader", 15, 0.0, "robust", 3000, false, false, {{"blocked_touch_factor", 0.0}}, 10);
  EXPECT_GE(PairedLead(with, without), 3);  // over the first 10 seeds, paired
}

TEST(Integration, RendezvousLeaderMedianFilterSucceedsAtSigmaZeroWithTheLeaderAnywhere) {
  // With the median on, a blocked straight run against a stopped robot ends on the raw
  // reading, not after the filter's lag (measured: 18/20 against 15/20 before, docs/behaviors.md).
  const Tally median =
      RunSeeds("rendezvous_leader", 15, 0.0, "robust", 3000, false, false, {{"filter", std::string("median")}});
  EXPECT_GE(median.success, 18);
}

TEST(Integration, RendezvousLeaderRobustBeatsLiteralAtSigmaPointOne) {
  const Tally robust = RunSeeds("rendezvous_leader", 15, 0.1, "robust", 3000, false, true);
  const Tally literal = RunSeeds("rendezvous_leader", 15, 0.1, "literal", 3000, false, true);
  // Paired seeds: robust must win more seeds than it loses, and clearly more in total.
  int robustOnly = 0;
  int literalOnly = 0;
  for (int i = 0; i < kSeeds; ++i) {
    robustOnly += robust.each[i] && !literal.each[i] ? 1 : 0;
    literalOnly += literal.each[i] && !robust.each[i] ? 1 : 0;
  }
  EXPECT_GT(robust.success, literal.success);
  EXPECT_GT(robustOnly, literalOnly);
  EXPECT_GE(robust.success, 19);
}

TEST(Integration, LiteralVariantsRunAndReport) {
  // Whatever they reach, the literal runs finish and report a complete metric list.
  for (const char* behavior : {"rendezvous_leader", "follow_leader", "circle", "com_rendezvous"}) {
    const bool beacon = std::string(behavior) == "circle";
    const bool centre = std::string(behavior) == "rendezvous_leader" || std::string(behavior) == "follow_leader";
    RunSpec spec{behavior, 10, 3, 0.0, {{"variant", std::string("literal")}}, 400, beacon, centre, {}};
    const Outcome outcome = RunBehavior(spec);
    EXPECT_FALSE(outcome.metrics.empty()) << behavior;
    EXPECT_EQ(outcome.metrics.back().first, "bytes_per_robot_round") << behavior;
  }
}

TEST(Integration, FollowLeaderRobustMeetsItsCriterionOnBothCourses) {
  // The leader starts at the room centre heading +x, so both courses stay clear of the walls.
  EXPECT_EQ(RunSeeds("follow_leader", 8, 0.0, "robust", 1500, false, true).success, kSeeds);
  int waypoint = 0;
  for (int seed = 1; seed <= 5; ++seed) {
    RunSpec spec{"follow_leader",
                 8,
                 static_cast<std::uint64_t>(seed),
                 0.0,
                 {{"course", std::string("waypoints")}},
                 1500,
                 false,
                 true,
                 {}};
    waypoint += RunBehavior(spec).success ? 1 : 0;
  }
  std::printf("follow_leader waypoints: %d/5\n", waypoint);
  EXPECT_GE(waypoint, 4);
}

TEST(Integration, FollowLeaderJoinTestHoldsACrowdOf24) {
  // fig2's scene with 24 robots (leader scattered like everyone else), seeds where the paper's
  // chain joins failed: followers that joined through a chain at any heading drifted off and
  // the mean follower distance stayed above 1.2 (docs/behaviors.md, "B in a crowd").
  int with = 0;
  int without = 0;
  for (const std::uint64_t seed : {2U, 3U, 4U}) {
    // Without the tracker, which steers joined robots to the leader's heading and so hides the join test.
    RunSpec on{"follow_leader", 24, seed, 0.0, {{"track", false}}, 1500, false, false, {}};
    RunSpec off{"follow_leader", 24, seed, 0.0, {{"track", false}, {"join_angle_deg", 0.0}}, 1500, false, false, {}};
    with += RunBehavior(on).success ? 1 : 0;
    without += RunBehavior(off).success ? 1 : 0;
  }
  std::printf("follow_leader n = 24, seeds 2-4: join test %d/3, without %d/3\n", with, without);
  EXPECT_GE(with, 2);
  EXPECT_LE(without, 1);
}

TEST(Integration, FollowLeaderTrackingHoldsACrowdOf48) {
  // n = 48, sigma 0: without the leader tracker no seed of 1..20 succeeded (copied headings drift and
  // pull the group into a tail); with it 20/20 (docs/behaviors.md, "B with a leader tracker").
  int with = 0;
  int without = 0;
  for (const std::uint64_t seed : {2U, 3U}) {
    RunSpec on{"follow_leader", 48, seed, 0.0, {}, 1500, false, false, {}};
    RunSpec off{"follow_leader", 48, seed, 0.0, {{"track", false}}, 1500, false, false, {}};
    with += RunBehavior(on).success ? 1 : 0;
    without += RunBehavior(off).success ? 1 : 0;
  }
  std::printf("follow_leader n = 48, seeds 2-3: tracker %d/2, without %d/2\n", with, without);
  EXPECT_EQ(with, 2);
  EXPECT_EQ(without, 0);
}

TEST(Integration, CircleRobustSucceedsAtSigmaZero) {
  // The target: 19/20. Measured 20/20 with the geometry check on the links, 13/20 with it
  // switched off alone (17/20 before the noise-aware part-1 rules; docs/behaviors.md).
  EXPECT_GE(RunSeeds("circle", 15, 0.0, "robust", 3000, true, false).success, 19);
}

TEST(Integration, CircleGeometryCheckIsWhatEndsTheThrashing) {
  // Ablation of the robust geometry check alone, on seeds where part 2 thrashes without it: links stay
  // stale without it, and are redone with it. With the noise-aware part-1 rules (issue 16) the noise-free
  // trajectories changed: seeds 1-20 measured 20/20 with the check and 13/20 without (fail 1, 3, 6, 7, 9,
  // 13, 17; before those rules 17/20, fail 1, 10, 19).
  int with = 0;
  int without = 0;
  for (const std::uint64_t seed : {1U, 3U, 6U}) {
    RunSpec on{"circle", 15, seed, 0.0, {}, 3000, true, false, {}};
    RunSpec off{"circle", 15, seed, 0.0, {{"geometry_check_rounds", std::int64_t{0}}}, 3000, true, false, {}};
    with += RunBehavior(on).success ? 1 : 0;
    without += RunBehavior(off).success ? 1 : 0;
  }
  std::printf("circle seeds 1, 3, 6: geometry check %d/3, without %d/3\n", with, without);
  EXPECT_GE(with - without, 2);
}

TEST(Integration, CircleNoiseAwareRulesHoldTheCircleAtSigmaPointZeroFive) {
  // Statistical guard at the noise the paper says C tolerates: robust C on seeds it solves at sigma 0.05,
  // paired with the robust variant before the noise-aware rules (no noise estimate, entry turns lost
  // in stands), which measured 0/20 on seeds 1-20 (docs/behaviors.md).
  const ParamMap before{{"noise_estimate_rounds", std::int64_t{0}}, {"hold_entry_turn", false}};
  int with = 0;
  int without = 0;
  for (const std::uint64_t seed : kCircleGuardSeeds) {
    RunSpec on{"circle", 15, seed, 0.05, {}, 3000, true, false, {}};
    RunSpec off{"circle", 15, seed, 0.05, before, 3000, true, false, {}};
    const bool a = RunBehavior(on).success;
    const bool b = RunBehavior(off).success;
    std::printf("circle sigma 0.05 seed %llu: noise-aware %d, before %d\n", static_cast<unsigned long long>(seed), a,
                b);
    with += a ? 1 : 0;
    without += b ? 1 : 0;
  }
  EXPECT_GE(with, kCircleGuardNeed);
  EXPECT_LE(without, 1);
}

TEST(Integration, CircleGrazeRuleEndsTheOuterEdgeCycle) {
  // Seed 60 at sigma 0.01 (docs/behaviors.md): without graze_rounds one robot grazes the outer edge in a
  // ~55-round cycle for 2,000+ rounds, each noisy graze answered by memory rule 1's 10-degree kick outwards.
  RunSpec on{"circle", 15, 60, 0.01, {}, 3000, true, false, {}};
  RunSpec off{"circle", 15, 60, 0.01, {{"graze_rounds", std::int64_t{0}}}, 3000, true, false, {}};
  EXPECT_TRUE(RunBehavior(on).success);
  EXPECT_FALSE(RunBehavior(off).success);
}

TEST(Integration, ComRendezvousRobustSucceedsAtSigmaZero) {
  EXPECT_GE(RunSeeds("com_rendezvous", 20, 0.0, "robust", 3000, false, false).success, 19);
}

TEST(Integration, ComRendezvousRobustHoldsAtSigmaPointOneWhereLiteralFails) {
  // The most noise-resistant algorithm: measured 20/20 robust against 0/20 literal
  // (docs/behaviors.md). Successes come by round 300, so 1,500 rounds keep this fast.
  const Tally robust = RunSeeds("com_rendezvous", 20, 0.1, "robust", 1500, false, false);
  const Tally literal = RunSeeds("com_rendezvous", 20, 0.1, "literal", 1500, false, false);
  EXPECT_GE(robust.success, 19);
  EXPECT_GE(PairedLead(robust, literal), 10);
}

TEST(Integration, ComRendezvousTouchWindowIsWhatHoldsTheStopChain) {
  // Ablation of the robust touch window alone: one reading per touch test stops robots
  // apart under noise (measured 3/20), the window of 12 gathers them (20/20).
  const Tally without =
      RunSeeds("com_rendezvous", 20, 0.1, "robust", 1500, false, false, {{"touch_window", std::int64_t{1}}}, 10);
  const Tally with = RunSeeds("com_rendezvous", 20, 0.1, "robust", 1500, false, false, {}, 10);
  EXPECT_GE(PairedLead(with, without), 5);
}

TEST(Integration, RendezvousLeaderMedianFilterKeepsSigmaZeroAndHoldsAtSigmaPointThree) {
  // The paper's future work: the median filter leaves the noise-free run as it was and
  // keeps A working at three times the noise where the raw difference fails (measured
  // over 20 seeds: 17/20 against 0/20, docs/behaviors.md).
  const ParamMap median{{"filter", std::string("median")}};
  EXPECT_GE(RunSeeds("rendezvous_leader", 15, 0.0, "robust", 3000, false, true, median).success, 19);
  const Tally filtered = RunSeeds("rendezvous_leader", 15, 0.3, "robust", 3000, false, true, median, 10);
  const Tally raw = RunSeeds("rendezvous_leader", 15, 0.3, "robust", 3000, false, true, {}, 10);
  EXPECT_GE(filtered.success, 7);
  EXPECT_GE(PairedLead(filtered, raw), 5);
}

// The figure events a behavior offers are its evaluator's (one list, asked through FigureEventsOf),
// unique, described, and unknown until the run reaches them.
TEST(Integration, FigureEventsAreTheEvaluatorsOwn) {
  const std::map<std::string, std::vector<std::string>> expected = {
      {"rendezvous_leader", {"all_stopped"}},
      {"follow_leader", {"first_close", "second_close"}},
      {"circle", {"half_on_circle", "part2", "first_aware", "all_aware"}},
      {"com_rendezvous", {"heading_in", "leader_stop", "all_stopped"}},
      {"scripted", {}},
  };
  for (const auto& [behavior, names] : expected) {
    SCOPED_TRACE(behavior);
    const BehaviorInfo* info = FindBehavior(behavior);
    ASSERT_NE(info, nullptr);
    const Params params = ResolveParams(info->params, {});
    const auto evaluator = MakeEvaluator(behavior, params, WorldDef{});
    const std::vector<FigureEvent> offered = FigureEventsOf(behavior);
    std::vector<std::string> got;
    for (const FigureEvent& event : offered) {
      got.push_back(event.name);
      EXPECT_FALSE(event.doc.empty()) << event.name;
      EXPECT_FALSE(evaluator->EventRound(event.name).has_value()) << event.name;
    }
    EXPECT_EQ(got, names);
    ASSERT_EQ(evaluator->Events().size(), offered.size());
    for (std::size_t i = 0; i < offered.size(); ++i) EXPECT_EQ(evaluator->Events()[i].name, offered[i].name);
    EXPECT_FALSE(evaluator->EventRound("no_such_event").has_value());
  }
}

// A run reports its events at rounds in order: com_rendezvous at sigma = 0 reaches all three, the leader
// stops before everyone has, and the run's success needs every robot stopped.
TEST(Integration, ComRendezvousReachesItsEventsInOrder) {
  const BehaviorInfo* info = FindBehavior("com_rendezvous");
  ASSERT_NE(info, nullptr);
  const Params params = ResolveParams(info->params, {});
  WorldDef def;
  def.seed = 1;
  World world(def, RandomPlacement(def, 20, 1),
              [&](const ControllerContext& context) { return info->make(context, params); });
  const auto evaluator = MakeEvaluator("com_rendezvous", params, def);
  Observer* observers[] = {evaluator.get()};
  RunRounds(world, 1500, observers);
  const auto heading = evaluator->EventRound("heading_in");
  const auto leader = evaluator->EventRound("leader_stop");
  const auto all = evaluator->EventRound("all_stopped");
  ASSERT_TRUE(heading && leader && all);
  EXPECT_GT(*heading, 0);
  EXPECT_LE(*leader, *all);
  EXPECT_TRUE(evaluator->Result().success);
}

}  // namespace
}  // namespace bristle::testing
