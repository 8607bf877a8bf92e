// SPDX-License-Identifier: MIT
#include "bristle/studies/files.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <fstream>
#include <sstream>
#include <string>

namespace bristle {
namespace {

// TempPathFor's names are "." + NAME + kTempMark + PID; RemoveStaleTemporaries reads them back.
constexpr std::string_view kTempMark = ".partial-";

}  // namespace

std::filesystem::path TempPathFor(const std::filesystem::path& target) {
  // Built by appending: GCC 12 raises a false -Wrestrict on "." + std::string at -O3.
  std::string name(1, '.');
  name.append(target.filename().string());
  name.append(kTempMark);
  name.append(std::to_string(::getpid()));
  return target.parent_path() / name;
}

void WriteFileAtomic(const std::filesystem::path& target, std::string_view text) {
  const std::filesystem::path temp = TempPathFor(target);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temp, ignored);
      throw FileWriteError("cannot write '" + target.string() + "'");
    }
  }
  std::error_code error;
  std::filesystem::rename(temp, target, error);
  if (error) {
    const std::string why = error.message();
    std::filesystem::remove(temp, error);
    throw FileWriteError("cannot write '" + target.string() + "': " + why);
  }
}

std::string ReadWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void RemoveStaleTemporaries(const std::filesystem::path& dir) {
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    const std::size_t mark = name.rfind(kTempMark);
    if (name[0] != '.' || mark == std::string::npos || mark + kTempMark.size() == name.size()) continue;
    const std::string_view digits = std::string_view(name).substr(mark + kTempMark.size());
    if (!std::all_of(digits.begin(), digits.end(),
                     [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; })) {
      continue;
    }
    long pid = 0;
    if (std::from_chars(digits.data(), digits.data() + digits.size(), pid).ec != std::errc() || pid <= 0) continue;
    if (pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH) {
      std::error_code ignored;
      std::filesystem::remove_all(entry.path(), ignored);
    }
  }
}

}  // namespace bristle
