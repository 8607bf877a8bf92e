// SPDX-License-Identifier: MIT
// Output files that are either whole or absent: written under one temporary-name scheme
// (".NAME.partial-PID" beside the target), then renamed; and the cleaner of the temporaries a
// killed writer leaves behind. Every writer of the command line and the studies uses these.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace bristle {

/// A file that could not be written whole (the message names it and says why).
class FileWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The temporary name beside `target` for writing it before the rename: ".NAME.partial-PID".
std::filesystem::path TempPathFor(const std::filesystem::path& target);

/// Writes `text` to `target` through TempPathFor(target) and a rename; throws FileWriteError.
void WriteFileAtomic(const std::filesystem::path& target, std::string_view text);

/// The bytes of `path` (empty when it cannot be read).
std::string ReadWholeFile(const std::filesystem::path& path);

/// Removes the TempPathFor temporaries directly in `dir` whose process no longer exists (a writer killed
/// between writing and renaming); those of a live process, such as another sweep in the folder, stay.
void RemoveStaleTemporaries(const std::filesystem::path& dir);

}  // namespace bristle
