// SPDX-License-Identifier: MIT
// The command line's error kinds, its output folders and the temporaries of one run (whole or absent:
// written under TempPathFor names, <bristle/studies/files.h>, then renamed).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "bristle/scenarios/scenario.h"
#include "bristle/studies/files.h"

namespace bristle::app {

/// Bad usage or input (exit code 2): the message says what and where.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A failure writing or running (exit code 1).
class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Creates `dir` (and parents) and checks a file can be written there; throws UsageError saying why not.
void PrepareOutputDir(const std::filesystem::path& dir);

/// Temporary outputs of one run: removed on destruction unless committed (renamed to their targets).
class PendingOutputs {
 public:
  PendingOutputs() = default;
  PendingOutputs(const PendingOutputs&) = delete;
  PendingOutputs& operator=(const PendingOutputs&) = delete;
  /// Removes every temporary not yet committed.
  ~PendingOutputs();
  /// Registers `temp` (file or folder) to become `target` on Commit; returns `temp`.
  std::filesystem::path Add(const std::filesystem::path& temp, const std::filesystem::path& target);
  /// Renames every temporary to its target (replacing an older one); throws RunFailure.
  void Commit();

 private:
  struct Entry {
    std::filesystem::path temp;
    std::filesystem::path target;
    bool done = false;
  };
  std::vector<Entry> m_entries;
};

/// The overrides of `--set key=value` options, then of --seed, --noise, --robots and --rounds (an empty
/// value is not given), in that order, each reported under the option that gave it.
std::vector<Override> OptionOverrides(const std::vector<std::string>& sets, const std::string& seed,
                                      const std::string& noise, const std::string& robots, const std::string& rounds);

}  // namespace bristle::app
