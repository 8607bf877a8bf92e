// SPDX-License-Identifier: MIT
#include "files.h"

#include <fstream>

namespace bristle::app {

void PrepareOutputDir(const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw UsageError("cannot create output folder '" + dir.string() + "': " + error.message());
  if (!std::filesystem::is_directory(dir, error)) {
    throw UsageError("output path '" + dir.string() + "' exists and is not a folder");
  }
  const std::filesystem::path probe = TempPathFor(dir / "write-check");
  {
    std::ofstream out(probe);
    if (!out) throw UsageError("output folder '" + dir.string() + "' is not writable");
  }
  std::filesystem::remove(probe, error);
}

PendingOutputs::~PendingOutputs() {
  for (const Entry& entry : m_entries) {
    if (entry.done) continue;
    std::error_code ignored;
    std::filesystem::remove_all(entry.temp, ignored);
  }
}

std::filesystem::path PendingOutputs::Add(const std::filesystem::path& temp, const std::filesystem::path& target) {
  m_entries.push_back({temp, target, false});
  return temp;
}

void PendingOutputs::Commit() {
  for (Entry& entry : m_entries) {
    std::error_code error;
    if (!std::filesystem::exists(entry.temp, error)) {
      entry.done = true;  // nothing was produced (for example a video when ffmpeg is missing)
      continue;
    }
    // A folder (frames/) cannot be renamed over a non-empty one: drop the older run's first.
    if (std::filesystem::is_directory(entry.temp, error)) std::filesystem::remove_all(entry.target, error);
    std::filesystem::rename(entry.temp, entry.target, error);
    if (error) throw RunFailure("cannot rename finished output to '" + entry.target.string() + "': " + error.message());
    entry.done = true;
  }
}

std::vector<Override> OptionOverrides(const std::vector<std::string>& sets, const std::string& seed,
                                      const std::string& noise, const std::string& robots, const std::string& rounds) {
  std::vector<Override> overrides;
  for (const std::string& set : sets) overrides.push_back(ParseSetOption(set));
  auto add = [&](const std::string& value, const char* key, const char* option) {
    if (!value.empty()) overrides.push_back({key, value, std::string(option) + " " + value});
  };
  add(seed, "seed", "--seed");
  add(noise, "sensing.sigma", "--noise");
  add(robots, "robots", "--robots");
  add(rounds, "rounds", "--rounds");
  return overrides;
}

}  // namespace bristle::app
