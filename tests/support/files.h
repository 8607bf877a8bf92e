// SPDX-License-Identifier: MIT
// Reading and writing whole files, and a fresh temporary folder per test.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace bristle::test {

/// The whole file as bytes (empty when it cannot be read).
std::string ReadFile(const std::filesystem::path& path);

/// Writes `text` to `path` as bytes, replacing what was there; returns `path`.
std::filesystem::path WriteFile(const std::filesystem::path& path, const std::string& text);

/// A new empty folder in the system's temporary folder, named by `prefix`, `name` and this process
/// id; removed on destruction unless the test running has failed (to look at afterwards).
class TempDir {
 public:
  /// Creates (emptying first) the folder PREFIX-NAME-PID; '/' in `name` (parameterised tests) becomes '-'.
  TempDir(const std::string& prefix, const std::string& name);
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir();
  /// The folder.
  const std::filesystem::path& Path() const { return m_path; }

 private:
  std::filesystem::path m_path;
};

/// A test with its own empty folder `m_dir` (PREFIX-TESTNAME-PID), kept when the test fails.
class TempDirTest : public ::testing::Test {
 protected:
  /// `prefix` names the folder; with `with_suite` the suite name goes in too (for tests sharing names).
  explicit TempDirTest(std::string prefix, bool with_suite = false);
  void SetUp() override;
  void TearDown() override;
  /// Writes `text` to the file `name` in the folder; returns its path.
  std::filesystem::path Write(const std::string& name, const std::string& text) const;

  std::filesystem::path m_dir;  ///< this test's folder

 private:
  std::string m_prefix;
  bool m_with_suite;
};

}  // namespace bristle::test
