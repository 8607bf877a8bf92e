// SPDX-License-Identifier: MIT
// The built bristle as a cluster user runs it: shards merged, and (with BRISTLE_MPI) mpirun -n 3, each
// compared with a local sweep of the same grid, and a sweep that loses a rank, resumed.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/files.h"
#include "support/process.h"

namespace {

namespace fs = std::filesystem;

// A small, quick grid: 2 noise levels x 4 seeds of a 4-robot rendezvous.
constexpr const char* kScenario = R"(behavior.name = "com_rendezvous"
robots = 4
rounds = 120
)";
constexpr const char* kGrid = "--noise 0,0.2 --seeds 1..4";

using bristle::test::ReadFile;

// Exit code of `words` (a program and its arguments, run without a shell in `dir`); its stdout and
// stderr both go to `log`.
int RunLogged(const std::vector<std::string>& words, const fs::path& dir, const fs::path& log) {
  const std::vector<std::string> args(words.begin() + 1, words.end());
  return bristle::test::Child(words.front(), args, bristle::test::ChildOptions{dir, log, log, {}}).Wait().code;
}

// runs.jsonl as key -> record, without the one field that differs between equal runs (wall time).
std::map<std::string, nlohmann::json> Records(const fs::path& runs) {
  std::map<std::string, nlohmann::json> records;
  std::istringstream lines(ReadFile(runs));
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    nlohmann::json record = nlohmann::json::parse(line);
    record.erase("wall_seconds");
    const std::string key = record.at("key").get<std::string>();
    EXPECT_EQ(records.count(key), 0U) << "run recorded twice: " << key;
    records[key] = std::move(record);
  }
  return records;
}

std::vector<std::string> Mpirun(int ranks) {
  return {BRISTLE_MPIEXEC, "--oversubscribe", "--allow-run-as-root", "--bind-to", "none", "-n", std::to_string(ranks)};
}

// `words` followed by the words of each of `more` (shell words, split without a shell).
std::vector<std::string> Command(std::vector<std::string> words, std::initializer_list<std::string> more) {
  for (const std::string& line : more) {
    for (std::string& word : bristle::test::Words(line)) words.push_back(std::move(word));
  }
  return words;
}

class DistributedSweep : public bristle::test::TempDirTest {
 protected:
  DistributedSweep() : TempDirTest("bristle_mpi") {}
  void SetUp() override {
    TempDirTest::SetUp();
    Write("small.toml", kScenario);
  }

  // bristle sweep over the grid (plus `extra`) into `out`, started by `launcher` (empty: directly); returns the exit
  // code.
  int Sweep(const std::vector<std::string>& launcher, const std::string& out, const std::string& extra,
            const std::string& grid = kGrid) {
    std::vector<std::string> words = launcher;
    words.insert(words.end(), {BRISTLE_BINARY, "sweep", (m_dir / "small.toml").string()});
    words = Command(words, {grid, extra});
    words.insert(words.end(), {"--no-plots", "--out", (m_dir / out).string()});
    return RunLogged(words, m_dir, m_dir / (out + ".log"));
  }
  // bristle merge with `args` (shell words); its output in merge.log.
  int Merge(const std::string& args) {
    return RunLogged(Command({BRISTLE_BINARY, "merge"}, {args}), m_dir, m_dir / "merge.log");
  }
  std::string Log(const std::string& out) { return ReadFile(m_dir / (out + ".log")); }

  // The reference: a local sweep on two threads, with `runs` runs.
  void LocalSweep(std::size_t runs, const std::string& grid = kGrid) {
    ASSERT_EQ(Sweep({}, "local", "-j 2", grid), 0) << Log("local");
    ASSERT_EQ(Records(m_dir / "local" / "runs.jsonl").size(), runs);
  }

  void ExpectSameAsLocal(const std::string& out) {
    EXPECT_EQ(ReadFile(m_dir / out / "table.csv"), ReadFile(m_dir / "local" / "table.csv")) << out;
    EXPECT_EQ(ReadFile(m_dir / out / "sigma50.csv"), ReadFile(m_dir / "local" / "sigma50.csv")) << out;
    EXPECT_EQ(Records(m_dir / out / "runs.jsonl"), Records(m_dir / "local" / "runs.jsonl")) << out;
  }
};

TEST_F(DistributedSweep, ShardsMergedEqualTheLocalSweep) {
  LocalSweep(8);
  std::size_t sum = 0;
  for (int k = 1; k <= 3; ++k) {
    const std::string shard = "shard" + std::to_string(k);
    ASSERT_EQ(Sweep({}, shard, "-j 1 --shard " + std::to_string(k) + "/3"), 0) << Log(shard);
    EXPECT_TRUE(fs::exists(m_dir / shard / "shard.json"));
    EXPECT_FALSE(fs::exists(m_dir / shard / "table.csv")) << "a shard's table would describe part of the grid";
    sum += Records(m_dir / shard / "runs.jsonl").size();
  }
  EXPECT_EQ(sum, 8U);
  const std::string s1 = (m_dir / "shard1").string(), s2 = (m_dir / "shard2").string(),
                    s3 = (m_dir / "shard3").string();
  const std::pair<const char*, std::string> merges[] = {{"merged", s1 + " " + s2 + " " + s3},
                                                        {"merged_again", s3 + " " + s1 + " " + s2}};
  for (const auto& [out, shards] : merges) {
    ASSERT_EQ(Merge(shards + " --no-plots --out " + (m_dir / out).string()), 0) << ReadFile(m_dir / "merge.log");
  }
  ExpectSameAsLocal("merged");
  // The merged runs.jsonl is in plan order, whatever the order of the shards: every merge writes the same file.
  EXPECT_EQ(ReadFile(m_dir / "merged" / "runs.jsonl"), ReadFile(m_dir / "merged_again" / "runs.jsonl"));
  // A merged folder is a complete local sweep: resuming it runs nothing.
  ASSERT_EQ(Sweep({}, "merged", "-j 1"), 0) << Log("merged");
  EXPECT_NE(Log("merged").find("8 runs in 2 cells (8 already in"), std::string::npos) << Log("merged");
}

TEST_F(DistributedSweep, MergeReportsMissingDuplicatedAndIncompleteShards) {
  for (int k = 1; k <= 3; ++k) {
    ASSERT_EQ(Sweep({}, "shard" + std::to_string(k), "-j 1 --shard " + std::to_string(k) + "/3"), 0);
  }
  const std::string s1 = (m_dir / "shard1").string(), s2 = (m_dir / "shard2").string(),
                    s3 = (m_dir / "shard3").string();
  const std::string out = " --out " + (m_dir / "merged").string();
  auto merge = [&](const std::string& dirs) { return Merge("--no-plots " + dirs + out); };

  EXPECT_EQ(merge(s1 + " " + s3), 2);
  EXPECT_NE(ReadFile(m_dir / "merge.log").find("shard 2/3 missing"), std::string::npos)
      << ReadFile(m_dir / "merge.log");

  fs::copy(m_dir / "shard3", m_dir / "shard3copy");
  EXPECT_EQ(merge(s1 + " " + s2 + " " + s3 + " " + (m_dir / "shard3copy").string()), 2);
  EXPECT_NE(ReadFile(m_dir / "merge.log").find("shard 3/3 given twice"), std::string::npos)
      << ReadFile(m_dir / "merge.log");

  // A shard cut from another N.
  ASSERT_EQ(Sweep({}, "half", "-j 1 --shard 1/2"), 0);
  EXPECT_EQ(merge(s1 + " " + s2 + " " + (m_dir / "half").string()), 2);
  EXPECT_NE(ReadFile(m_dir / "merge.log").find("the same N"), std::string::npos) << ReadFile(m_dir / "merge.log");

  // A shard that lost its last run (as if killed before finishing).
  std::string lines = ReadFile(m_dir / "shard2" / "runs.jsonl");
  lines.erase(lines.rfind('\n', lines.size() - 2) + 1);
  std::ofstream(m_dir / "shard2" / "runs.jsonl", std::ios::trunc) << lines;
  EXPECT_EQ(merge(s1 + " " + s2 + " " + s3), 2);
  EXPECT_NE(ReadFile(m_dir / "merge.log").find("shard 2/3 in '" + s2 + "' is incomplete: 1 of its 3 runs missing"),
            std::string::npos)
      << ReadFile(m_dir / "merge.log");

  EXPECT_FALSE(fs::exists(m_dir / "merged" / "runs.jsonl")) << "a refused merge wrote output";
  EXPECT_FALSE(fs::exists(m_dir / "merged" / "table.csv")) << "a refused merge wrote output";

  // Rerunning the shard's command finishes it, and the merge goes through.
  ASSERT_EQ(Sweep({}, "shard2", "-j 1 --shard 2/3"), 0);
  EXPECT_NE(Log("shard2").find("small 2/3: 3 runs (2 already in"), std::string::npos) << Log("shard2");
  EXPECT_NE(Log("shard2").find(", 1 run now"), std::string::npos) << Log("shard2");
  EXPECT_EQ(merge(s1 + " " + s2 + " " + s3), 0) << ReadFile(m_dir / "merge.log");

  // A shard folder refuses another shard's command.
  EXPECT_EQ(Sweep({}, "shard1", "-j 1 --shard 2/3"), 2);
  EXPECT_NE(Log("shard1").find("holds shard 1/3"), std::string::npos) << Log("shard1");
}

#if BRISTLE_TEST_MPI

TEST_F(DistributedSweep, ThreeRanksEqualTheLocalSweep) {
  LocalSweep(8);
  ASSERT_EQ(Sweep(Mpirun(3), "mpi", ""), 0) << Log("mpi");
  EXPECT_NE(Log("mpi").find("small: 8 runs (0 already in"), std::string::npos) << Log("mpi");
  EXPECT_NE(Log("mpi").find(", 8 run now in"), std::string::npos) << Log("mpi");
  EXPECT_NE(Log("mpi").find(" on 3 MPI ranks x 1 thread)"), std::string::npos) << Log("mpi");
  ExpectSameAsLocal("mpi");
  // Resuming under MPI skips the runs already there, as the local sweep does.
  ASSERT_EQ(Sweep(Mpirun(2), "mpi", ""), 0) << Log("mpi");
  EXPECT_NE(Log("mpi").find("small: 8 runs (8 already in"), std::string::npos) << Log("mpi");
  EXPECT_NE(Log("mpi").find(", 0 run now in"), std::string::npos) << Log("mpi");
  ExpectSameAsLocal("mpi");
  // Two compute threads in each of two ranks: four requests open at once, the same results.
  ASSERT_EQ(Sweep(Mpirun(2), "hybrid", "-j 2"), 0) << Log("hybrid");
  EXPECT_NE(Log("hybrid").find(" on 2 MPI ranks x 2 threads)"), std::string::npos) << Log("hybrid");
  ExpectSameAsLocal("hybrid");
}

TEST_F(DistributedSweep, BadInputUnderMpiIsOneMessageAndExitTwo) {
  EXPECT_EQ(Sweep(Mpirun(2), "bad", "", "--noise 0,abc --seeds 1..2"), 2);
  const std::string log = Log("bad");
  EXPECT_NE(log.find("bristle: "), std::string::npos) << log;
  EXPECT_EQ(log.find("bristle: "), log.rfind("bristle: ")) << "every rank printed the message:\n" << log;
  EXPECT_FALSE(fs::exists(m_dir / "bad" / "runs.jsonl"));
}

// Process ids of this test's MPI ranks with the given rank number (found by their environment).
std::vector<pid_t> RanksOf(const std::string& tag, int rank) {
  std::vector<pid_t> pids;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string environment = ReadFile(entry.path() / "environ");
    if (environment.find("BRISTLE_TEST_TAG=" + tag + '\0') == std::string::npos) continue;
    if (environment.find("OMPI_COMM_WORLD_RANK=" + std::to_string(rank) + '\0') == std::string::npos) continue;
    if (ReadFile(entry.path() / "comm").rfind("bristle", 0) != 0) continue;
    pids.push_back(static_cast<pid_t>(std::stoi(name)));
  }
  return pids;
}

std::size_t LineCount(const fs::path& path) {
  const std::string text = ReadFile(path);
  std::size_t lines = 0;
  for (const char c : text) lines += c == '\n' ? 1 : 0;
  return lines;
}

TEST_F(DistributedSweep, KilledRankLosesNoFinishedRun) {
  // More and longer runs, so that the kill lands while runs are still being handed out.
  const std::string grid = "--noise 0,0.1,0.2 --seeds 1..12 --robots 16 --set rounds=1000";
  const std::size_t total = 36;
  LocalSweep(total, grid);

  const std::string tag = m_dir.filename().string();
  std::vector<std::string> words = Mpirun(3);
  words.insert(words.end(), {BRISTLE_BINARY, "sweep", (m_dir / "small.toml").string()});
  words = Command(words, {grid});
  words.insert(words.end(), {"--no-plots", "--out", (m_dir / "mpi").string()});
  const std::vector<std::string> args(words.begin() + 1, words.end());
  bristle::test::Child mpirun(
      words.front(), args, bristle::test::ChildOptions{m_dir, "killed.log", "killed.log", {"BRISTLE_TEST_TAG=" + tag}});

  // Wait (without a deadline on how fast it goes) for some finished runs, then kill rank 1.
  bool exited = false;
  while (LineCount(m_dir / "mpi" / "runs.jsonl") < 3) {
    if (!mpirun.Running()) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_FALSE(exited) << "the sweep ended before a rank could be killed:\n" << ReadFile(m_dir / "killed.log");
  const std::vector<pid_t> victims = RanksOf(tag, 1);
  ASSERT_EQ(victims.size(), 1U);
  ASSERT_EQ(::kill(victims[0], SIGKILL), 0);
  const bristle::test::ChildEnd end = mpirun.Wait();
  EXPECT_FALSE(end.exited && end.code == 0) << "mpirun reported success after losing a rank";

  const std::map<std::string, nlohmann::json> before = Records(m_dir / "mpi" / "runs.jsonl");
  ASSERT_GE(before.size(), 3U);
  EXPECT_LT(before.size(), total) << "the kill came too late to test a resume";

  // The resumed sweep runs only what is missing, and ends with the local sweep's results.
  ASSERT_EQ(Sweep(Mpirun(3), "mpi", "", grid), 0) << Log("mpi");
  const std::size_t done = before.size();
  EXPECT_NE(Log("mpi").find(std::to_string(total) + " runs (" + std::to_string(done) + " already in"),
            std::string::npos)
      << Log("mpi");
  EXPECT_NE(Log("mpi").find(", " + std::to_string(total - done) + " run now"), std::string::npos) << Log("mpi");
  const std::map<std::string, nlohmann::json> after = Records(m_dir / "mpi" / "runs.jsonl");
  for (const auto& [key, record] : before) {
    ASSERT_EQ(after.count(key), 1U) << "lost " << key;
    EXPECT_EQ(after.at(key), record) << key;
  }
  ExpectSameAsLocal("mpi");
}

#endif

}  // namespace
