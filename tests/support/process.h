// SPDX-License-Identifier: MIT
// Starting a program (the built bristle, mpiexec) as a child process without a shell: its output
// sent to files, its end collected, and a signal sent while it runs.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bristle::test {

/// How a child process ended.
struct ChildEnd {
  bool exited = false;  ///< it called exit (else a signal ended it)
  int code = -1;        ///< exit code when exited, else -1
  int signal = 0;       ///< the signal that ended it otherwise
};

/// Where a child runs and where its output goes.
struct ChildOptions {
  std::filesystem::path dir;                 ///< working folder of the child
  std::filesystem::path out = "stdout.txt";  ///< its standard output (relative paths are in `dir`)
  std::filesystem::path err = "stderr.txt";  ///< its standard error; the same path as `out` merges the two
  std::vector<std::string> environment;      ///< "NAME=value" entries added to this process's environment
};

/// A running program; destroying it kills the process if it still runs, so no test leaves one behind.
class Child {
 public:
  /// Starts `program` (a path) with `args`; stdout.txt and stderr.txt in `dir`.
  Child(const std::string& program, const std::vector<std::string>& args, const std::filesystem::path& dir);
  /// Starts `program` (a path) with `args` as `options` say.
  Child(const std::string& program, const std::vector<std::string>& args, const ChildOptions& options);
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child();
  /// Sends `signal_number`.
  void Signal(int signal_number) const;
  /// True while the process runs (it is reaped when it has ended).
  bool Running();
  /// Waits for the end.
  ChildEnd Wait();

 private:
  void Reap(int status);

  pid_t m_pid = -1;
  bool m_reaped = false;
  ChildEnd m_end;
};

/// Runs `program` with `args` in `dir` to the end; stdout.txt and stderr.txt are left in `dir`.
ChildEnd RunToEnd(const std::string& program, const std::vector<std::string>& args, const std::filesystem::path& dir);

/// What a finished program printed, and how it ended.
struct Output {
  int code = -1;    ///< exit code, -1 when a signal ended it
  std::string out;  ///< its standard output
  std::string err;  ///< its standard error
};

/// Runs `program` with `args` in `dir` to the end and returns what it printed (also left in `dir`
/// as stdout.txt and stderr.txt).
Output RunCaptured(const std::string& program, const std::vector<std::string>& args, const std::filesystem::path& dir);

/// `line` split into words as a POSIX shell splits them: at blanks, with '...' taken literally,
/// "..." keeping blanks, and a backslash escaping the next character. No expansion of any kind.
std::vector<std::string> Words(std::string_view line);

/// Whether an executable named `program` is in a folder of PATH.
bool OnPath(const std::string& program);

/// The first executable named `program` in a folder of PATH, or nullopt.
std::optional<std::filesystem::path> FindOnPath(const std::string& program);

/// Video frames ffprobe counts in `video` (ffprobe's output files go in `dir`); -1 when ffprobe is missing or fails.
int CountVideoFrames(const std::filesystem::path& video, const std::filesystem::path& dir);

}  // namespace bristle::test
