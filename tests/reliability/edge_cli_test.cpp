// SPDX-License-Identifier: MIT
// The edge values of edge_input_test.cpp through the bristle binary, as a user meets them: each is
// exit 2 with one clear message naming the key (and nothing written), or a run that finishes with
// exit 0 and a summary of finite numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process_support.h"

namespace bristle::reliability {
namespace {

namespace fs = std::filesystem;

const std::string kBinary = BRISTLE_BINARY;
const std::string kBase = "behavior.name = \"com_rendezvous\"\nrobots = 10\nrounds = 50\n";

class EdgeCliTest : public test::TempDirTest {
 protected:
  EdgeCliTest() : TempDirTest("bristle-rel-edge") {}
  fs::path Write(const std::string& text) const { return TempDirTest::Write("edge.toml", text); }
  // `bristle run FILE --set SETS...`; the exit code.
  int Run(const fs::path& file, const std::vector<std::string>& sets = {}) {
    fs::remove_all(m_dir / "out");
    std::vector<std::string> args{"run", file.string(), "--quiet", "--out", "out"};
    for (const std::string& set : sets) args.insert(args.end(), {"--set", set});
    const ChildEnd end = RunToEnd(kBinary, args, m_dir);
    EXPECT_TRUE(end.exited) << "ended by signal " << end.signal;
    return end.code;
  }
  std::string Stderr() const { return ReadFile(m_dir / "stderr.txt"); }
  // Exit 2, a message that names `key` and starts with "bristle: ", and no output folder.
  void ExpectRefused(const fs::path& file, const std::vector<std::string>& sets, const std::string& key) {
    EXPECT_EQ(Run(file, sets), 2) << Stderr();
    EXPECT_EQ(Stderr().rfind("bristle: ", 0), 0U) << Stderr();
    EXPECT_NE(Stderr().find(key), std::string::npos) << Stderr();
    EXPECT_LT(Stderr().size(), 2000U) << "one message, not a dump";
    EXPECT_FALSE(fs::exists(m_dir / "out"));
  }
  // Exit 0 and a summary whose metrics are finite or null.
  void ExpectRuns(const fs::path& file, const std::vector<std::string>& sets) {
    ASSERT_EQ(Run(file, sets), 0) << Stderr();
    const nlohmann::json summary = nlohmann::json::parse(ReadFile(m_dir / "out" / "summary.json"));
    EXPECT_GE(summary["rounds"].get<int>(), 1);
    for (const auto& [name, value] : summary["metrics"].items()) {
      EXPECT_TRUE(value.is_null() || std::isfinite(value.get<double>())) << name;
    }
  }
};

TEST_F(EdgeCliTest, HugeSwarm) {
  const fs::path file = Write(kBase);
  ExpectRefused(file, {"robots=1000000"}, "cannot fit");
  ExpectRefused(file, {"robots=99999999999999999999"}, "robots");
}

TEST_F(EdgeCliTest, TinyAndHugeRooms) {
  const fs::path file = Write(kBase);
  ExpectRefused(file, {"room.size=0"}, "room.size");
  ExpectRefused(file, {"room.size=1e-9"}, "robot.diameter");
  ExpectRefused(file, {"room.size=1e300"}, "room.size");
  ExpectRuns(file, {"room.size=10000"});
}

TEST_F(EdgeCliTest, HugeNoiseRuns) { ExpectRuns(Write(kBase), {"sensing.sigma=1e6"}); }

TEST_F(EdgeCliTest, ZeroRoundsAndZeroRanges) {
  const fs::path file = Write(kBase);
  ExpectRefused(file, {"rounds=0"}, "rounds");
  ExpectRuns(file, {"sensing.range=0", "radio.range=0"});
}

TEST_F(EdgeCliTest, NanAndInfinityAsText) {
  for (const char* value : {"nan", "-nan", "inf", "-inf"}) {
    SCOPED_TRACE(value);
    ExpectRefused(Write(kBase + "room.size = " + value + "\n"), {}, "edge.toml:4");
    ExpectRefused(Write(kBase), {std::string("sensing.sigma=") + value}, "sensing.sigma");
  }
}

TEST_F(EdgeCliTest, DuplicateKeys) {
  ExpectRefused(Write(kBase + "robots = 11\n"), {}, "edge.toml:4");
  ExpectRefused(Write(kBase + "[room]\nsize = 5\n[room]\nsize = 6\n"), {}, "malformed TOML");
}

TEST_F(EdgeCliTest, DeeplyNestedTables) {
  std::string dotted = "a";
  for (int i = 0; i < 10'000; ++i) dotted += ".a";
  ExpectRefused(Write(kBase + dotted + " = 1\n"), {}, "nested more than 64 levels");
  ExpectRefused(Write(kBase + "x = " + std::string(100'000, '[') + std::string(100'000, ']') + "\n"), {},
                "malformed TOML");
}

TEST_F(EdgeCliTest, HundredMegabyteFile) {
  const fs::path file = Write(kBase);
  fs::resize_file(file, 100'000'000);  // sparse: 100 MB of zero bytes after the keys
  ExpectRefused(file, {}, "at most 1048576 bytes");
}

}  // namespace
}  // namespace bristle::reliability
