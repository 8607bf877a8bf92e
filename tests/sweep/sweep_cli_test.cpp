// SPDX-License-Identifier: MIT
// `bristle sweep` and `bristle reproduce --quick` run as a user would: records equal `bristle run`
// summaries, bad input exits 2 and writes nothing, a changed scenario is refused, plots are drawn.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "support/files.h"
#include "support/process.h"

namespace {

namespace fs = std::filesystem;

using bristle::test::ReadFile;

class SweepCli : public bristle::test::TempDirTest {
 protected:
  SweepCli() : TempDirTest("bristle-sweep") {}
  // Exit code of bristle `args` (shell words, split without a shell) run in the test folder; standard error kept in
  // m_err.
  int Bristle(const std::string& args) {
    const bristle::test::Output result = bristle::test::RunCaptured(BRISTLE_BINARY, bristle::test::Words(args), m_dir);
    m_err = result.err;
    return result.code;
  }
  std::string m_err;
};

TEST_F(SweepCli, RecordEqualsBristleRun) {
  ASSERT_EQ(Bristle("sweep fig1_rendezvous_leader --noise 0.05 --robots 6 --seeds 2..3 --set rounds=400 -j 2 "
                    "--no-plots --out sw"),
            0)
      << m_err;
  ASSERT_EQ(Bristle("run fig1_rendezvous_leader --seed 3 --noise 0.05 --robots 6 --set rounds=400 --quiet --out r"), 0)
      << m_err;
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(m_dir / "r" / "summary.json"));
  std::ifstream runs(m_dir / "sw" / "runs.jsonl");
  std::string line;
  int matched = 0;
  while (std::getline(runs, line)) {
    const nlohmann::json record = nlohmann::json::parse(line);
    if (record["seed"] != 3) continue;
    ++matched;
    EXPECT_EQ(record["key"], "noise=0.05 robots=6 seed=3");
    for (const char* field :
         {"success", "success_round", "rounds", "round_limit", "metrics", "bytes_per_robot_round"}) {
      EXPECT_EQ(record[field], summary[field]) << field;
    }
    EXPECT_EQ(record["contacts"]["robot_robot"], summary["contacts"]["robot_robot"]);
    EXPECT_EQ(record["contacts"]["robot_wall"], summary["contacts"]["robot_wall"]);
  }
  EXPECT_EQ(matched, 1);
}

TEST_F(SweepCli, BadInputExitsTwoAndWritesNothing) {
  EXPECT_EQ(Bristle("sweep fig1_rendezvous_leader --seeds 5..1 --out bad"), 2);
  EXPECT_NE(m_err.find("--seeds 5..1"), std::string::npos) << m_err;
  EXPECT_EQ(Bristle("sweep fig1_rendezvous_leader --seeds 1..2 --set behavior.params.nope=1,2 --out bad"), 2);
  EXPECT_NE(m_err.find("behavior.params.nope"), std::string::npos) << m_err;
  EXPECT_EQ(Bristle("sweep fig1_rendezvous_leader --noise 0,-1 --seeds 1..2 --out bad"), 2);
  EXPECT_NE(m_err.find("sensing.sigma"), std::string::npos) << m_err;
  EXPECT_FALSE(fs::exists(m_dir / "bad"));
}

TEST_F(SweepCli, ChangedScenarioIsRefused) {
  ASSERT_EQ(Bristle("sweep fig1_rendezvous_leader --robots 4 --seeds 1..2 --set rounds=100 --no-plots --out sw"), 0)
      << m_err;
  EXPECT_EQ(Bristle("sweep fig1_rendezvous_leader --robots 4 --seeds 1..2 --set rounds=120 --no-plots --out sw"), 2);
  EXPECT_NE(m_err.find("fingerprint"), std::string::npos) << m_err;
  // More seeds of the same scenario are welcome: the two done are reused.
  ASSERT_EQ(Bristle("sweep fig1_rendezvous_leader --robots 4 --seeds 1..3 --set rounds=100 --no-plots --out sw"), 0)
      << m_err;
  EXPECT_NE(ReadFile(m_dir / "stdout.txt").find("(2 already in"), std::string::npos);
}

TEST_F(SweepCli, PlotsAreDrawn) {
  if (!bristle::test::OnPath("gnuplot")) GTEST_SKIP() << "gnuplot-nox is not installed";
  ASSERT_EQ(Bristle("sweep fig2_follow_leader --noise 0,0.05 --robots 3,5 --seeds 1..2 --set rounds=150 --out sw"), 0)
      << m_err;
  for (const char* image : {"rate.png", "metric.png", "contacts.png"}) {
    const fs::path path = m_dir / "sw" / "plots" / image;
    ASSERT_TRUE(fs::exists(path)) << image;
    EXPECT_EQ(ReadFile(path).substr(1, 3), "PNG");
  }
}

// A behavior without a success criterion (scripted, as a downstream one without evaluator): the sweep's
// success columns are empty rather than 0, sigma50 says "no criterion", budget.json has success null.
TEST_F(SweepCli, NoCriterionLeavesSuccessEmptyInTablesAndBudget) {
  ASSERT_EQ(Bristle("sweep contact_demo --noise 0,0.05 --seeds 1..2 --no-plots --quiet --out sw"), 0) << m_err;
  std::istringstream table(ReadFile(m_dir / "sw" / "table.csv"));
  std::string header;
  std::string row;
  std::getline(table, header);
  ASSERT_EQ(header.rfind("behavior,robots,noise,runs,successes,rate,ci_low,ci_high,median_rounds,", 0), 0U) << header;
  int rows = 0;
  while (std::getline(table, row)) {
    ++rows;
    EXPECT_NE(row.find(",2,,,,,,"), std::string::npos) << "runs 2, then five empty success columns: " << row;
  }
  EXPECT_EQ(rows, 2);
  const std::string sigma50 = ReadFile(m_dir / "sw" / "sigma50.csv");
  EXPECT_NE(sigma50.find("\nscripted,6,2,4,,,,no criterion"), std::string::npos) << sigma50;
  ASSERT_EQ(Bristle("budget contact_demo --rounds 20 --instructions off --out bud"), 0) << m_err;
  const nlohmann::json budget = nlohmann::json::parse(ReadFile(m_dir / "bud" / "budget.json"));
  EXPECT_TRUE(budget["success"].is_null()) << budget.dump();
  EXPECT_TRUE(budget["success_round"].is_null());
}

// The seeds of every sweep of `out`: seeds[sweep id] = the seeds in its runs.jsonl.
std::map<std::string, std::set<int>> SweepSeedsOf(const fs::path& out) {
  std::map<std::string, std::set<int>> seeds;
  for (const fs::directory_entry& sweep : fs::directory_iterator(out / "sweeps")) {
    std::ifstream runs(sweep.path() / "runs.jsonl");
    std::string line;
    while (std::getline(runs, line)) {
      seeds[sweep.path().filename().string()].insert(nlohmann::json::parse(line)["seed"].get<int>());
    }
  }
  return seeds;
}

// --quick with --seeds 2001..2010 runs the range's first 4 seeds (the crowd sweep's first 2), and the report names
// them: the whole report is built as usual.
TEST_F(SweepCli, ReproduceQuick) {
  ASSERT_EQ(Bristle("reproduce --quick --quiet --seeds 2001..2010 --out rep"), 0) << m_err;
  const std::string report = ReadFile(m_dir / "rep" / "reproduction.md");
  const std::map<std::string, std::set<int>> seeds = SweepSeedsOf(m_dir / "rep");
  EXPECT_GT(seeds.size(), 30U);
  for (const auto& [id, used] : seeds) {
    EXPECT_EQ(used, id == "B-crowd" ? (std::set<int>{2001, 2002}) : (std::set<int>{2001, 2002, 2003, 2004})) << id;
  }
  for (const char* part :
       {"Generated by `bristle reproduce --quick --seeds 2001..2010 --out ", "every sweep runs seeds 2001..2004",
        "the crowd sweep seeds 2001..2002", "Quick mode runs the first 4 seeds of the range given (--seeds 2001..2010)",
        "tuned on seeds 1..20 only; these seeds are fresh",
        "Every claim but the crowd claim is measured on seeds 2001..2004", "same seeds, 2001..2004,",
        "## Crowding: follow the leader against n (sigma 0, seeds 2001..2004)",
        "Each cell: success over seeds 2001..2004", "the same seeds 2001..2002 for both",
        "## Hardware budgets (one probed run each: the paper's n, sigma 0, seed 2001)", "--seeds 2001..2004 --",
        "--seeds 2001..2002 --"}) {
    EXPECT_NE(report.find(part), std::string::npos) << part;
  }
  EXPECT_EQ(report.find("seeds 1.."), report.find("seeds 1..20 only")) << "only the tuned range may start at 1";
  EXPECT_EQ(report.find("--seeds 1.."), std::string::npos);
  for (const char* part : {"## Claims", "## Literal against robust", "## Ablation", "## Crowding",
                           "## C: neighbour determination against n and sigma",
                           "## Crowd: collisions in follow the leader, transitive against direct", "## Sweeps"}) {
    EXPECT_NE(report.find(part), std::string::npos) << part;
  }
  // Twelve claims, each with a verdict; claim 5 is the collision claim, measured on the crowd sweep.
  const auto claim_row = [&report](int number) {
    const std::size_t at = report.find("\n| " + std::to_string(number) + " | ");
    return at == std::string::npos ? std::string() : report.substr(at + 1, report.find('\n', at + 1) - at - 1);
  };
  for (int number = 1; number <= 12; ++number) {
    const std::string row = claim_row(number);
    ASSERT_FALSE(row.empty()) << "claim " << number;
    EXPECT_TRUE(row.find("**holds**") != std::string::npos || row.find("**partly holds**") != std::string::npos ||
                row.find("**does not hold**") != std::string::npos || row.find("**") != std::string::npos)
        << row;
  }
  EXPECT_NE(claim_row(5).find("collisions"), std::string::npos) << claim_row(5);
  EXPECT_NE(claim_row(5).find("transitive / direct contacts, paired per n"), std::string::npos) << claim_row(5);
  EXPECT_NE(claim_row(8).find("n = 30"), std::string::npos) << claim_row(8);
  EXPECT_TRUE(fs::exists(m_dir / "rep" / "plots" / "B-crowd-contacts.png"));
  EXPECT_TRUE(fs::exists(m_dir / "rep" / "sigma50.csv"));
  EXPECT_EQ(ReadFile(m_dir / "rep" / "sigma50.csv").rfind("sweep,behavior,robots,", 0), 0U);
}

// reproduce --set reaches every sweep: the report's header and each sweep's listed command carry it. Its seeds,
// 11..14, are tuned seeds, and the report says so.
TEST_F(SweepCli, ReproduceSetReachesEverySweep) {
  ASSERT_EQ(Bristle("reproduce --quick --quiet --seeds 11..30 --set physics.lazy_joints=true --out rep"), 0) << m_err;
  const std::string report = ReadFile(m_dir / "rep" / "reproduction.md");
  EXPECT_NE(report.find("Generated by `bristle reproduce --quick --seeds 11..30 --set physics.lazy_joints=true --out "),
            std::string::npos)
      << report.substr(0, 300);
  EXPECT_NE(report.find("These are tuned seeds: all of 11..14 lie inside 1..20"), std::string::npos)
      << report.substr(0, 3000);
  std::size_t sweeps = 0;
  std::size_t with_set = 0;
  for (std::size_t at = report.find("bristle sweep "); at != std::string::npos;
       at = report.find("bristle sweep ", at + 1)) {
    ++sweeps;
    const std::string line = report.substr(at, report.find('\n', at) - at);
    with_set += line.find("--set physics.lazy_joints=true") != std::string::npos ? 1 : 0;
  }
  EXPECT_GT(sweeps, 30U);
  EXPECT_EQ(with_set, sweeps);
}

// --seeds is parsed as `bristle sweep --seeds` is: a bad range exits 2 naming --seeds, before anything is written;
// the help gives the default, a fresh range.
TEST_F(SweepCli, ReproduceSeedsAreCheckedFirst) {
  for (const char* bad : {"5..1", "abc", "1..", "..3"}) {
    EXPECT_EQ(Bristle(std::string("reproduce --quick --quiet --seeds ") + bad + " --out bad"), 2) << bad;
    EXPECT_NE(m_err.find(std::string("--seeds ") + bad), std::string::npos) << m_err;
  }
  EXPECT_FALSE(fs::exists(m_dir / "bad"));
  ASSERT_EQ(Bristle("reproduce --help"), 0) << m_err;
  const std::string help = ReadFile(m_dir / "stdout.txt");
  EXPECT_NE(help.find("1001..1040"), std::string::npos) << help;
  EXPECT_NE(help.find("first 4 seeds"), std::string::npos) << help;
}

// A misspelt key fails at the first sweep with the scenario's own message; a list is refused (the
// reproduction's axes are its own).
TEST_F(SweepCli, ReproduceSetRejectsUnknownKeysAndLists) {
  EXPECT_NE(Bristle("reproduce --quick --quiet --set physics.lazy_joint=true --out bad1"), 0);
  EXPECT_NE(m_err.find("physics.lazy_joint"), std::string::npos) << m_err;
  EXPECT_NE(Bristle("reproduce --quick --quiet --set physics.lazy_joints=true,false --out bad2"), 0);
  EXPECT_NE(m_err.find("give one value"), std::string::npos) << m_err;
  EXPECT_FALSE(fs::exists(m_dir / "bad2" / "reproduction.md"));
}

}  // namespace
