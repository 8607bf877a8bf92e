// SPDX-License-Identifier: MIT
#include "support/files.h"

#include <unistd.h>

#include <fstream>
#include <sstream>

namespace bristle::test {

namespace fs = std::filesystem;

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

fs::path WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

TempDir::TempDir(const std::string& prefix, const std::string& name) {
  std::string safe = name;
  for (char& c : safe) c = c == '/' ? '-' : c;
  m_path = fs::temp_directory_path() / (prefix + "-" + safe + "-" + std::to_string(::getpid()));
  fs::remove_all(m_path);
  fs::create_directories(m_path);
}

TempDir::~TempDir() {
  std::error_code ignored;
  if (!::testing::Test::HasFailure()) fs::remove_all(m_path, ignored);
}

TempDirTest::TempDirTest(std::string prefix, bool with_suite) : m_prefix(std::move(prefix)), m_with_suite(with_suite) {}

void TempDirTest::SetUp() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = m_with_suite ? std::string(info->test_suite_name()) + "-" + info->name() : info->name();
  for (char& c : name) c = c == '/' ? '-' : c;
  m_dir = fs::temp_directory_path() / (m_prefix + "-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(m_dir);
  fs::create_directories(m_dir);
}

void TempDirTest::TearDown() {
  std::error_code ignored;
  if (!HasFailure()) fs::remove_all(m_dir, ignored);
}

fs::path TempDirTest::Write(const std::string& name, const std::string& text) const {
  return WriteFile(m_dir / name, text);
}

}  // namespace bristle::test
