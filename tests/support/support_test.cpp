// SPDX-License-Identifier: MIT
// The test support itself: words split as a shell splits them, a child's output and exit code
// captured without a shell, output merged as 2>&1 merges it, temporary folders made and removed.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/files.h"
#include "support/process.h"

namespace bristle::test {
namespace {

namespace fs = std::filesystem;

using Strings = std::vector<std::string>;

TEST(TestSupport, WordsSplitLikeAShellWithoutExpanding) {
  EXPECT_EQ(Words("run  three.toml\t--seed 4 "), (Strings{"run", "three.toml", "--seed", "4"}));
  EXPECT_EQ(Words("--background '#12345g' --set 'render.palette.x=\"#00c8ff\"'"),
            (Strings{"--background", "#12345g", "--set", "render.palette.x=\"#00c8ff\""}));
  EXPECT_EQ(Words(R"(a"b c"d 'e f' g\ h "\"q\" \n" $HOME)"), (Strings{"ab cd", "e f", "g h", "\"q\" \\n", "$HOME"}));
  EXPECT_EQ(Words("''"), (Strings{""}));
  EXPECT_TRUE(Words("   ").empty());
  EXPECT_THROW(Words("'open"), std::invalid_argument);
  EXPECT_THROW(Words("\"open"), std::invalid_argument);
}

class TestSupportChild : public TempDirTest {
 protected:
  TestSupportChild() : TempDirTest("bristle-test-support") {}
};

TEST_F(TestSupportChild, CapturesStdoutStderrAndTheExitCodeInTheFolder) {
  Write("in.txt", "from the folder\n");
  const Output output = RunCaptured("/bin/cat", {"in.txt", "missing.txt"}, m_dir);
  EXPECT_EQ(output.code, 1);
  EXPECT_EQ(output.out, "from the folder\n");
  EXPECT_NE(output.err.find("missing.txt"), std::string::npos) << output.err;
  EXPECT_EQ(ReadFile(m_dir / "stdout.txt"), output.out);
  // Arguments reach the program as they are: no shell sees the quote or the $.
  EXPECT_EQ(RunCaptured("/bin/echo", {"'$HOME' x"}, m_dir).out, "'$HOME' x\n");
}

TEST_F(TestSupportChild, TheSameFileForOutAndErrInterleavesBoth) {
  ChildOptions options{m_dir, "both.log", "both.log", {"BRISTLE_SUPPORT_WORD=hello"}};
  Child child("/bin/sh", {"-c", "echo one; echo two >&2; echo \"$BRISTLE_SUPPORT_WORD\"; exit 3"}, options);
  const ChildEnd end = child.Wait();
  EXPECT_TRUE(end.exited);
  EXPECT_EQ(end.code, 3);
  EXPECT_EQ(ReadFile(m_dir / "both.log"), "one\ntwo\nhello\n");
}

TEST_F(TestSupportChild, ASignalEndIsReported) {
  Child child("/bin/sleep", {"30"}, m_dir);
  EXPECT_TRUE(child.Running());
  child.Signal(SIGTERM);
  const ChildEnd end = child.Wait();
  EXPECT_FALSE(end.exited);
  EXPECT_EQ(end.code, -1);
  EXPECT_EQ(end.signal, SIGTERM);
  EXPECT_FALSE(child.Running());
  EXPECT_THROW(Child("/no/such/program", {}, m_dir), std::runtime_error);
}

TEST(TestSupport, OnPathFindsExecutablesOnly) {
  EXPECT_TRUE(OnPath("sh"));
  EXPECT_FALSE(OnPath("bristle-no-such-program"));
}

TEST(TestSupport, TempDirIsFreshAndRemoved) {
  fs::path path;
  {
    const TempDir dir("bristle-test-support", "a/b");
    path = dir.Path();
    EXPECT_EQ(path.filename().string().rfind("bristle-test-support-a-b-", 0), 0U) << path;
    EXPECT_TRUE(fs::is_directory(path));
    EXPECT_TRUE(fs::is_empty(path));
    const std::string bytes("a\0b\r\n", 5);  // read back as written: no text-mode translation, no stop at 0
    WriteFile(path / "x", bytes);
    EXPECT_EQ(ReadFile(path / "x"), bytes);
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(ReadFile(path / "x"), "");
}

}  // namespace
}  // namespace bristle::test
