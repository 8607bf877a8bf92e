// SPDX-License-Identifier: MIT
// The sweep library: Wilson intervals, censored medians, the logistic fit and sigma50, list parsing,
// plan expansion, runs.jsonl, resume after an interrupted sweep or with other seeds, and -j 1 against -j 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "bristle/studies/sweep.h"
#include "support/files.h"

namespace bristle {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("bristle_sweep_test_" + name + "_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::remove_all(dir);
  return dir;
}

using test::ReadFile;

// A small, fast grid: rendezvous with a leader, 5 robots, 300 rounds, two noise levels, two variants.
SweepSpec SmallSpec() {
  SweepSpec spec;
  spec.scenario_file = std::filesystem::path(BRISTLE_SOURCE_DIR) / "scenarios" / "fig1_rendezvous_leader.toml";
  spec.noise = {"0", "0.1"};
  spec.robots = {"5"};
  spec.seed_first = 1;
  spec.seed_last = 3;
  AddSetOption(spec, "rounds=300");
  AddSetOption(spec, "behavior.params.variant=robust,literal");
  return spec;
}

TEST(Wilson, KnownValues) {
  EXPECT_NEAR(WilsonInterval(20, 20).low, 0.839, 0.0005);
  EXPECT_DOUBLE_EQ(WilsonInterval(20, 20).high, 1.0);
  EXPECT_NEAR(WilsonInterval(0, 20).high, 0.161, 0.0005);
  EXPECT_DOUBLE_EQ(WilsonInterval(0, 20).low, 0.0);
  const Interval half = WilsonInterval(10, 20);
  EXPECT_NEAR(half.low + half.high, 1.0, 1e-12);  // symmetric about 0.5
  EXPECT_NEAR(half.low, 0.299, 0.0005);
  EXPECT_DOUBLE_EQ(WilsonInterval(0, 0).low, 0.0);
  EXPECT_DOUBLE_EQ(WilsonInterval(0, 0).high, 1.0);
}

// The paired test behind the crowd claim (reproduce_crowd.cpp): two-sided, exact binomial with p = 1/2.
TEST(ExactSignTest, KnownValues) {
  EXPECT_NEAR(ExactSignTest(20, 0), 2.0 * std::pow(0.5, 20), 1e-15);  // 1.9e-06, every pair one way
  EXPECT_NEAR(ExactSignTest(14, 6), 0.1153, 0.00005);                 // 2 * P(X <= 6), X ~ Bin(20, 1/2)
  EXPECT_NEAR(ExactSignTest(17, 3), 0.002577, 0.000001);
  EXPECT_DOUBLE_EQ(ExactSignTest(6, 14), ExactSignTest(14, 6));  // two-sided: direction does not matter
  EXPECT_DOUBLE_EQ(ExactSignTest(5, 5), 1.0);                    // capped at 1
  EXPECT_DOUBLE_EQ(ExactSignTest(0, 0), 1.0);                    // no discordant pair, no evidence
  EXPECT_NEAR(ExactSignTest(1, 0), 1.0, 1e-15);                  // one pair cannot reach any level
}

TEST(CensoredMedian, FailuresCountAtTheLimit) {
  using R = std::optional<std::int64_t>;
  const std::vector<R> three{R(100), R(300), std::nullopt};
  EXPECT_EQ(CensoredMedian(three, 1000), 300.0);
  const std::vector<R> mostly_failed{R(100), std::nullopt, std::nullopt};
  EXPECT_FALSE(CensoredMedian(mostly_failed, 1000).has_value());
  const std::vector<R> half{R(100), R(200), std::nullopt, std::nullopt};
  EXPECT_EQ(CensoredMedian(half, 1000), 600.0);  // (200 + 1000) / 2: the censored runs sit at the limit
  EXPECT_FALSE(CensoredMedian(std::vector<R>{}, 1000).has_value());
}

TEST(Logistic, RecoversSyntheticCurve) {
  // Expected counts of p(x) = 1 / (1 + exp(-(3 - 20 x))), 1000 runs a level: x50 = 0.15.
  const std::vector<double> x{0.0, 0.05, 0.1, 0.15, 0.2, 0.3};
  std::vector<std::int64_t> successes;
  std::vector<std::int64_t> trials;
  for (const double level : x) {
    successes.push_back(std::llround(1000.0 / (1.0 + std::exp(-(3.0 - 20.0 * level)))));
    trials.push_back(1000);
  }
  const LogisticFit fit = FitLogistic(x, successes, trials);
  EXPECT_TRUE(fit.converged);
  EXPECT_NEAR(fit.X50(), 0.15, 0.002);
  EXPECT_NEAR(fit.b, -20.0, 0.5);
  EXPECT_NEAR(fit.a, 3.0, 0.1);

  const Sigma50 sigma = EstimateSigma50(x, successes, trials, 200, 3);
  ASSERT_TRUE(sigma.value.has_value());
  ASSERT_TRUE(sigma.ci.has_value());
  EXPECT_EQ(sigma.note, "fit");
  EXPECT_LE(sigma.ci->low, 0.15);
  EXPECT_GE(sigma.ci->high, 0.15);
  EXPECT_LT(sigma.ci->high - sigma.ci->low, 0.02);
}

TEST(Logistic, SeparatedDataStayInsideTheGap) {
  const std::vector<double> x{0.0, 0.1, 0.2, 0.3};
  const std::vector<std::int64_t> successes{20, 20, 0, 0};
  const std::vector<std::int64_t> trials{20, 20, 20, 20};
  const LogisticFit fit = FitLogistic(x, successes, trials);
  EXPECT_LT(fit.b, 0.0);
  EXPECT_GT(fit.X50(), 0.1);
  EXPECT_LT(fit.X50(), 0.2);
}

TEST(Sigma50, OutsideTheTestedRange) {
  const std::vector<double> x{0.0, 0.1};
  EXPECT_EQ(EstimateSigma50(x, std::vector<std::int64_t>{10, 9}, std::vector<std::int64_t>{10, 10}).note,
            "above range");
  EXPECT_EQ(EstimateSigma50(x, std::vector<std::int64_t>{2, 0}, std::vector<std::int64_t>{10, 10}).note, "below range");
  EXPECT_EQ(EstimateSigma50(x, std::vector<std::int64_t>{2, 9}, std::vector<std::int64_t>{10, 10}).note, "no fall");
}

TEST(Lists, ParseAndReject) {
  EXPECT_EQ(ParseSweepList("0, 0.05,0.1", "--noise"), (std::vector<std::string>{"0", "0.05", "0.1"}));
  EXPECT_EQ(ParseSweepList("[1, 2]", "--robots"), (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(ParseSweepList("[[1, 2], [3, 4]]", "--set x").size(), 1U);  // one TOML array value
  EXPECT_THROW(ParseSweepList("0,,0.1", "--noise"), SweepError);
  EXPECT_EQ(ParseSeedRange("3..7"), (std::pair<std::uint64_t, std::uint64_t>{3, 7}));
  EXPECT_EQ(ParseSeedRange("4"), (std::pair<std::uint64_t, std::uint64_t>{4, 4}));
  EXPECT_THROW(ParseSeedRange("7..3"), SweepError);
  EXPECT_THROW(ParseSeedRange("a..b"), SweepError);
  SweepSpec spec;
  EXPECT_THROW(AddSetOption(spec, "seed=1,2"), SweepError);
}

TEST(Plan, OrderKeysAndPairedSeeds) {
  const SweepPlan plan = SweepPlan::Expand(SmallSpec());
  ASSERT_EQ(plan.Cells().size(), 4U);
  ASSERT_EQ(plan.Runs().size(), 12U);
  EXPECT_EQ(plan.Axes(), (std::vector<std::string>{"behavior.params.variant"}));
  EXPECT_EQ(plan.Runs()[0].key, "noise=0 robots=5 behavior.params.variant=robust seed=1");
  EXPECT_EQ(plan.Runs()[5].key, "noise=0 robots=5 behavior.params.variant=literal seed=3");
  EXPECT_EQ(plan.Runs()[11].key, "noise=0.1 robots=5 behavior.params.variant=literal seed=3");
  for (std::size_t i = 0; i < plan.Runs().size(); ++i) {
    EXPECT_EQ(plan.IndexOf(plan.Runs()[i].key), i);
    EXPECT_EQ(plan.Runs()[i].seed, 1 + i % 3);  // every cell uses the same seeds
  }
  EXPECT_FALSE(plan.IndexOf("noise=0 robots=5 behavior.params.variant=robust seed=9").has_value());
  const Scenario scenario = plan.ScenarioFor(7);
  EXPECT_EQ(scenario.world.seed, 2U);
  EXPECT_DOUBLE_EQ(scenario.world.sensing.sigma, 0.1);
  EXPECT_EQ(scenario.robots, 5);
  EXPECT_EQ(scenario.rounds, 300);
}

TEST(Plan, FingerprintFollowsTheScenario) {
  const SweepPlan plan = SweepPlan::Expand(SmallSpec());
  SweepSpec more_seeds = SmallSpec();
  more_seeds.seed_last = 10;
  EXPECT_EQ(SweepPlan::Expand(more_seeds).Fingerprint(), plan.Fingerprint());
  SweepSpec changed = SmallSpec();
  changed.fixed[0].value = "301";
  const SweepPlan other = SweepPlan::Expand(changed);
  EXPECT_NE(other.Fingerprint(), plan.Fingerprint());
  const std::filesystem::path dir = TempDir("claim");
  ClaimSweepDir(plan, dir);
  EXPECT_NO_THROW(ClaimSweepDir(plan, dir));
  EXPECT_THROW(ClaimSweepDir(other, dir), SweepError);
  std::filesystem::remove_all(dir);
}

TEST(RunsFile, TruncatedLastLineIsDroppedAndRepaired) {
  const std::filesystem::path dir = TempDir("runs");
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / "runs.jsonl";
  {
    std::ofstream out(path, std::ios::binary);
    out << R"({"key":"a","x":1})"
        << "\n"
        << R"({"key":"b","x":2})"
        << "\n"
        << R"({"key":"c","x)";
  }
  EXPECT_EQ(LoadRecords(path).size(), 2U);
  {
    RunsFile runs(path);
    runs.Append({{"key", "d"}});
  }
  const std::vector<nlohmann::json> records = LoadRecords(path);
  ASSERT_EQ(records.size(), 3U);
  EXPECT_EQ(records[2]["key"], "d");
  {
    std::ofstream out(path, std::ios::binary | std::ios::app);
    out << "not json\n"
        << R"({"key":"e"})"
        << "\n";
  }
  EXPECT_THROW(LoadRecords(path), SweepError);
  std::filesystem::remove_all(dir);
}

TEST(Sweep, ResumeAndThreadsGiveTheSameTables) {
  const SweepPlan plan = SweepPlan::Expand(SmallSpec());
  const std::filesystem::path whole = TempDir("whole");
  const std::filesystem::path resumed = TempDir("resumed");
  const std::filesystem::path threaded = TempDir("threaded");

  SweepOptions one;
  one.jobs = 1;
  const SweepResult full = RunSweep(plan, whole, one);
  EXPECT_TRUE(full.complete);
  EXPECT_EQ(full.ran, 12U);

  // Interrupted after 5 runs by the run limit, then the same sweep again.
  SweepOptions limited;
  limited.jobs = 2;
  limited.run_limit = 5;
  const SweepResult first = RunSweep(plan, resumed, limited);
  EXPECT_FALSE(first.complete);
  EXPECT_EQ(first.ran, 5U);
  EXPECT_EQ(LoadRecords(resumed / "runs.jsonl").size(), 5U);
  SweepOptions rest;
  rest.jobs = 2;
  const SweepResult second = RunSweep(plan, resumed, rest);
  EXPECT_TRUE(second.complete);
  EXPECT_EQ(second.skipped, 5U);
  EXPECT_EQ(second.ran, 7U);
  EXPECT_EQ(LoadRecords(resumed / "runs.jsonl").size(), 12U);  // nothing counted twice
  EXPECT_EQ(ReadFile(resumed / "table.csv"), ReadFile(whole / "table.csv"));
  EXPECT_EQ(ReadFile(resumed / "sigma50.csv"), ReadFile(whole / "sigma50.csv"));

  SweepOptions two;
  two.jobs = 2;
  RunSweep(plan, threaded, two);
  EXPECT_EQ(ReadFile(threaded / "table.csv"), ReadFile(whole / "table.csv"));
  EXPECT_EQ(ReadFile(threaded / "sigma50.csv"), ReadFile(whole / "sigma50.csv"));

  // A rerun of a finished sweep runs nothing.
  const SweepResult again = RunSweep(plan, whole, two);
  EXPECT_EQ(again.ran, 0U);
  EXPECT_EQ(again.skipped, 12U);

  const std::string table = ReadFile(whole / "table.csv");
  EXPECT_EQ(table.substr(0, table.find('\n'))
                .rfind("behavior,robots,noise,behavior.params.variant,runs,successes,rate,ci_low,"
                       "ci_high,median_rounds,",
                       0),
            0U);
  EXPECT_NE(table.find("rr_contacts_per_robot_round,rw_contacts_per_robot_round,mean_contact_rounds"),
            std::string::npos);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 5);  // header + 4 cells
  for (const auto& dir : {whole, resumed, threaded}) std::filesystem::remove_all(dir);
}

// Rerunning with other seeds into the same folder (as `bristle reproduce --seeds` does into the same --out) adds
// runs and never mixes them: the tables and records cover the current seeds only; the runs of both ranges are kept
// in runs.jsonl and reused by a range that overlaps them.
TEST(Sweep, OtherSeedsInTheSameFolderAreNotMixed) {
  const std::filesystem::path shared = TempDir("seeds_shared");
  const std::filesystem::path alone = TempDir("seeds_alone");
  SweepOptions options;
  options.jobs = 2;
  EXPECT_EQ(RunSweep(SweepPlan::Expand(SmallSpec()), shared, options).ran, 12U);  // seeds 1..3
  SweepSpec later = SmallSpec();
  later.seed_first = 4;
  later.seed_last = 5;
  const SweepPlan plan = SweepPlan::Expand(later);
  const SweepResult result = RunSweep(plan, shared, options);
  EXPECT_EQ(result.skipped, 0U);
  EXPECT_EQ(result.ran, 8U);
  ASSERT_EQ(result.records.size(), 8U);
  for (const auto& record : result.records) {
    ASSERT_TRUE(record.has_value());
    EXPECT_GE((*record)["seed"].get<int>(), 4);
  }
  EXPECT_EQ(LoadRecords(shared / "runs.jsonl").size(), 20U);
  RunSweep(plan, alone, options);
  EXPECT_EQ(ReadFile(shared / "table.csv"), ReadFile(alone / "table.csv"));
  EXPECT_EQ(ReadFile(shared / "sigma50.csv"), ReadFile(alone / "sigma50.csv"));
  // Seeds 2..4 are all there already, from both ranges.
  SweepSpec overlap = SmallSpec();
  overlap.seed_first = 2;
  overlap.seed_last = 4;
  const SweepResult reused = RunSweep(SweepPlan::Expand(overlap), shared, options);
  EXPECT_EQ(reused.ran, 0U);
  EXPECT_EQ(reused.skipped, 12U);
  for (const auto& dir : {shared, alone}) std::filesystem::remove_all(dir);
}

// A SIGKILL between writing a table's temporary and renaming it leaves ".table.csv.partial-PID"; the
// next sweep in the folder removes those of dead processes and keeps a live process's.
TEST(Sweep, StaleTemporariesOfDeadProcessesAreRemoved) {
  const SweepPlan plan = SweepPlan::Expand(SmallSpec());
  const std::filesystem::path dir = TempDir("stale");
  SweepOptions options;
  options.jobs = 2;
  options.run_limit = 2;
  RunSweep(plan, dir, options);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  ASSERT_EQ(::waitpid(child, nullptr, 0), child);  // now a PID of no process
  const auto dead = dir / (".table.csv.partial-" + std::to_string(child));
  const auto live = dir / (".sigma50.csv.partial-" + std::to_string(::getppid()));
  const auto other = dir / ".notes.partial-x";
  for (const auto& file : {dead, live, other}) std::ofstream(file) << "partial";
  options.run_limit.reset();
  EXPECT_TRUE(RunSweep(plan, dir, options).complete);
  EXPECT_FALSE(std::filesystem::exists(dead));
  EXPECT_TRUE(std::filesystem::exists(live));
  EXPECT_TRUE(std::filesystem::exists(other));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace bristle
