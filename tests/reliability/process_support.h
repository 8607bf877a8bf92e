// SPDX-License-Identifier: MIT
// What the kill and interrupt tests add to the shared test support (tests/support/): finding the
// hidden temporaries a run leaves while it writes, and waiting for a condition.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "support/files.h"
#include "support/process.h"

namespace bristle::reliability {

using test::Child;
using test::ChildEnd;
using test::ReadFile;
using test::RunToEnd;

/// Hidden temporaries (".NAME.partial-PID") anywhere under `dir`.
inline std::vector<std::string> PartialFiles(const std::filesystem::path& dir) {
  std::vector<std::string> found;
  std::error_code error;
  if (!std::filesystem::exists(dir, error)) return found;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, error); !error && it != std::filesystem::end(it);
       it.increment(error)) {
    if (it->path().filename().string().find(".partial-") != std::string::npos) found.push_back(it->path().string());
  }
  return found;
}

/// Waits until `predicate` holds or `seconds` pass; returns whether it held.
template <class Predicate>
bool WaitFor(Predicate predicate, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (predicate()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return predicate();
}

}  // namespace bristle::reliability
