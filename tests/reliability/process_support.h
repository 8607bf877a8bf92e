// SPDX-License-Identifier: MIT
// Starting the bristle binary as a child process, signalling it and collecting its exit, for
// the fault, kill and interrupt tests.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace bristle::reliability {

/// How a child process ended.
struct ChildEnd {
  bool exited = false;  ///< it called exit (else a signal ended it)
  int code = -1;        ///< exit code when exited
  int signal = 0;       ///< the signal that ended it otherwise
};

/// A running bristle process with stdout and stderr sent to files in `dir`.
class Child {
 public:
  /// Starts `binary` with `args` in folder `dir`.
  Child(const std::string& binary, const std::vector<std::string>& args, const std::filesystem::path& dir) {
    std::vector<std::string> words{binary};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& word : words) argv.push_back(word.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
    posix_spawn_file_actions_addopen(&actions, 1, "stdout.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, "stderr.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int failed = posix_spawn(&m_pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (failed != 0) throw std::runtime_error("cannot start " + binary);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  /// Kills the process if it is still running, so no test leaves one behind.
  ~Child() {
    if (!m_reaped) {
      ::kill(m_pid, SIGKILL);
      Wait();
    }
  }
  /// Sends `signal_number`.
  void Signal(int signal_number) const { ::kill(m_pid, signal_number); }
  /// True while the process runs (it is reaped when it has ended).
  bool Running() {
    if (m_reaped) return false;
    int status = 0;
    if (::waitpid(m_pid, &status, WNOHANG) == m_pid) Reap(status);
    return !m_reaped;
  }
  /// Waits for the end.
  ChildEnd Wait() {
    if (!m_reaped) {
      int status = 0;
      while (::waitpid(m_pid, &status, 0) == -1 && errno == EINTR) {
      }
      Reap(status);
    }
    return m_end;
  }

 private:
  void Reap(int status) {
    m_reaped = true;
    m_end.exited = WIFEXITED(status);
    m_end.code = m_end.exited ? WEXITSTATUS(status) : -1;
    m_end.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  }

  pid_t m_pid = -1;
  bool m_reaped = false;
  ChildEnd m_end;
};

/// Runs `binary` with `args` in `dir` to the end.
inline ChildEnd RunToEnd(const std::string& binary, const std::vector<std::string>& args, const std::filesystem::path& dir) {
  Child child(binary, args, dir);
  return child.Wait();
}

/// The whole file (empty when it cannot be read).
inline std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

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
