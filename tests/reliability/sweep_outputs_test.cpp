// SPDX-License-Identifier: MIT
// `bristle sweep` killed or interrupted as a user would: SIGKILL at random moments leaves only whole
// records and whole tables, and a resumed sweep's tables equal an uninterrupted one's; Ctrl-C keeps
// the finished runs, drops the ones in flight and exits 130.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "process_support.h"

namespace bristle::reliability {
namespace {

namespace fs = std::filesystem;

const std::string kBinary = BRISTLE_BINARY;

// Six runs of a behavior that never finishes early, so every run lasts its whole round count and
// a signal sent at some moment finds runs in flight. Release: about 0.3 s a run.
constexpr const char* kScenario =
    "behavior.name = \"scripted\"\nbehavior.params.speed = 0.1\nbehavior.params.turn_deg = 3\n"
    "robots = 20\nrounds = 600\n";
constexpr int kRuns = 6;

class SweepOutputsTest : public test::TempDirTest {
 protected:
  SweepOutputsTest() : TempDirTest("bristle-rel-sweep") {}
  void SetUp() override {
    TempDirTest::SetUp();
    Write("long.toml", kScenario);
  }
  std::vector<std::string> Args(const std::string& out) const {
    return {"sweep",      (m_dir / "long.toml").string(),
            "--seeds",    "1..3",
            "--robots",   "20,21",
            "-j",         "2",
            "--no-plots", "--quiet",
            "--out",      out};
  }
  std::string Stderr() const { return ReadFile(m_dir / "stderr.txt"); }
  // The uninterrupted sweep into `ref`; returns its wall time in seconds.
  double Reference() {
    const auto start = std::chrono::steady_clock::now();
    const ChildEnd end = RunToEnd(kBinary, Args("ref"), m_dir);
    EXPECT_TRUE(end.exited && end.code == 0) << Stderr();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
};

// The records of a runs.jsonl: every line ending in a newline is one whole JSON object with a key.
// A last line without its newline is allowed (RunsFile cuts it off on the next start) and skipped.
std::vector<nlohmann::json> WholeRecords(const fs::path& path) {
  std::vector<nlohmann::json> records;
  const std::string text = ReadFile(path);
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;
    const std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    nlohmann::json record;
    EXPECT_NO_THROW(record = nlohmann::json::parse(line)) << line.substr(0, 200);
    EXPECT_TRUE(record.is_object() && record.contains("key")) << line.substr(0, 200);
    records.push_back(record);
  }
  return records;
}

// A table, when present, is whole: the reference's header and complete rows of as many fields.
void ExpectWholeTableOrAbsent(const fs::path& table, const fs::path& reference) {
  if (!fs::exists(table)) return;
  const std::string text = ReadFile(table);
  ASSERT_FALSE(text.empty()) << table;
  EXPECT_EQ(text.back(), '\n') << table;
  const std::string ref = ReadFile(reference);
  const std::string header = ref.substr(0, ref.find('\n') + 1);
  ASSERT_EQ(text.rfind(header, 0), 0U) << table << ": " << text.substr(0, 200);
  const auto commas = static_cast<std::ptrdiff_t>(std::count(header.begin(), header.end(), ','));
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line))
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), commas) << table << ": " << line;
}

// Hidden temporaries of the sweep's atomic writes (".table.csv.partial-PID", TempPathFor) in `dir`.
std::vector<std::string> SweepTemporaries(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with(".") && name.find(".partial-") != std::string::npos) found.push_back(name);
  }
  return found;
}

// The outcome of a record, without its wall time (the only field that differs between equal runs).
std::map<std::string, nlohmann::json> ByKey(const std::vector<nlohmann::json>& records) {
  std::map<std::string, nlohmann::json> by_key;
  for (nlohmann::json record : records) {
    record.erase("wall_seconds");
    const std::string key = record["key"].get<std::string>();
    EXPECT_TRUE(by_key.emplace(key, record).second) << "run " << key << " recorded twice";
  }
  return by_key;
}

// The resumed sweep in `out` ran every run once and its tables are the reference's, byte for byte.
void ExpectEqualsReference(const fs::path& out, const fs::path& ref) {
  EXPECT_EQ(ReadFile(out / "table.csv"), ReadFile(ref / "table.csv"));
  EXPECT_EQ(ReadFile(out / "sigma50.csv"), ReadFile(ref / "sigma50.csv"));
  const auto resumed = ByKey(WholeRecords(out / "runs.jsonl"));
  const auto whole = ByKey(WholeRecords(ref / "runs.jsonl"));
  EXPECT_EQ(resumed.size(), static_cast<std::size_t>(kRuns));
  EXPECT_EQ(resumed, whole);
}

TEST_F(SweepOutputsTest, SigkillAtRandomMomentsThenResumeEqualsUninterrupted) {
  const double whole = Reference();
  ASSERT_EQ(WholeRecords(m_dir / "ref" / "runs.jsonl").size(), static_cast<std::size_t>(kRuns));
  std::random_device device;
  const unsigned seed = device();
  std::mt19937 random(seed);
  // Kills spread over the start (claiming the folder), the runs and the end (writing the tables).
  std::uniform_real_distribution<double> moment(0.0, 0.6 * whole);
  int killed_running = 0;
  std::size_t kept = 0;
  for (int kill = 0; kill < 8; ++kill) {
    const double at = moment(random);
    SCOPED_TRACE("random seed " + std::to_string(seed) + ", kill " + std::to_string(kill) + " at " +
                 std::to_string(at) + " s of a " + std::to_string(whole) + " s sweep");
    // The folder is kept from kill to kill, so each start resumes what the previous kills left.
    Child child(kBinary, Args("killed"), m_dir);
    std::this_thread::sleep_for(std::chrono::duration<double>(at));
    if (child.Running()) ++killed_running;
    child.Signal(SIGKILL);
    child.Wait();
    const std::vector<nlohmann::json> records = WholeRecords(m_dir / "killed" / "runs.jsonl");
    EXPECT_GE(records.size(), kept) << "a kill lost finished runs";
    kept = records.size();
    ExpectWholeTableOrAbsent(m_dir / "killed" / "table.csv", m_dir / "ref" / "table.csv");
    ExpectWholeTableOrAbsent(m_dir / "killed" / "sigma50.csv", m_dir / "ref" / "sigma50.csv");
    if (fs::exists(m_dir / "killed" / "sweep.json")) {
      EXPECT_TRUE(nlohmann::json::accept(ReadFile(m_dir / "killed" / "sweep.json")));
    }
  }
  EXPECT_GT(killed_running, 0) << "every kill came after the sweep had ended";
  const ChildEnd end = RunToEnd(kBinary, Args("killed"), m_dir);
  ASSERT_TRUE(end.exited && end.code == 0) << Stderr();
  ExpectEqualsReference(m_dir / "killed", m_dir / "ref");
}

TEST_F(SweepOutputsTest, SigintKeepsFinishedRunsDropsThePartialOnesAndExits130) {
  Reference();
  // Once after the first run is recorded, once before any run finished.
  for (const bool after_first : {true, false}) {
    SCOPED_TRACE(after_first ? "after the first record" : "before any record");
    fs::remove_all(m_dir / "int");
    Child child(kBinary, Args("int"), m_dir);
    if (after_first) {
      ASSERT_TRUE(WaitFor([&] { return !WholeRecords(m_dir / "int" / "runs.jsonl").empty(); }, 300.0));
    } else {
      ASSERT_TRUE(WaitFor([&] { return fs::exists(m_dir / "int" / "sweep.json"); }, 300.0));
    }
    child.Signal(SIGINT);
    const auto sent = std::chrono::steady_clock::now();
    const ChildEnd end = child.Wait();
    const double stop_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    ASSERT_TRUE(end.exited) << "ended by signal " << end.signal;
    EXPECT_EQ(end.code, 130) << Stderr();
    EXPECT_NE(Stderr().find("interrupted"), std::string::npos) << Stderr();
    // The runs in flight stop at their next round, not at their end: well under a whole sweep's time.
    EXPECT_LT(stop_seconds, 10.0);

    // Finished runs are kept whole; the ones in flight left nothing.
    const std::vector<nlohmann::json> records = WholeRecords(m_dir / "int" / "runs.jsonl");
    EXPECT_LT(records.size(), static_cast<std::size_t>(kRuns)) << "the sweep ran to its end";
    if (after_first) {
      EXPECT_GE(records.size(), 1U);
    }
    const std::string text = ReadFile(m_dir / "int" / "runs.jsonl");
    EXPECT_TRUE(text.empty() || text.back() == '\n');
    EXPECT_EQ(PartialFiles(m_dir).size(), 0U);
    EXPECT_EQ(SweepTemporaries(m_dir / "int").size(), 0U);
    ExpectWholeTableOrAbsent(m_dir / "int" / "table.csv", m_dir / "ref" / "table.csv");

    // Rerunning the command resumes: the kept runs are reused and the tables equal the whole sweep's.
    const ChildEnd resumed = RunToEnd(kBinary, Args("int"), m_dir);
    ASSERT_TRUE(resumed.exited && resumed.code == 0) << Stderr();
    EXPECT_NE(ReadFile(m_dir / "stdout.txt").find("(" + std::to_string(records.size()) + " already in"),
              std::string::npos)
        << ReadFile(m_dir / "stdout.txt");
    ExpectEqualsReference(m_dir / "int", m_dir / "ref");
  }
}

}  // namespace
}  // namespace bristle::reliability
