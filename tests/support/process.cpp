// SPDX-License-Identifier: MIT
#include "support/process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "support/files.h"

extern char** environ;

namespace bristle::test {
namespace {

std::filesystem::path InDir(const std::filesystem::path& dir, const std::filesystem::path& path) {
  return path.is_absolute() ? path : dir / path;
}

// This process's environment with `extra` ("NAME=value") added, each replacing an entry of its name.
std::vector<std::string> Environment(const std::vector<std::string>& extra) {
  std::vector<std::string> entries;
  for (char** entry = environ; *entry != nullptr; ++entry) {
    const std::string_view text(*entry);
    bool replaced = false;
    for (const std::string& added : extra) {
      const std::size_t name = added.find('=');
      replaced = replaced || text.substr(0, text.find('=')) == std::string_view(added).substr(0, name);
    }
    if (!replaced) entries.emplace_back(text);
  }
  entries.insert(entries.end(), extra.begin(), extra.end());
  return entries;
}

std::vector<char*> Pointers(std::vector<std::string>& words) {
  std::vector<char*> pointers;
  pointers.reserve(words.size() + 1);
  for (std::string& word : words) pointers.push_back(word.data());
  pointers.push_back(nullptr);
  return pointers;
}

}  // namespace

Child::Child(const std::string& program, const std::vector<std::string>& args, const std::filesystem::path& dir)
    : Child(program, args, ChildOptions{dir, "stdout.txt", "stderr.txt", {}}) {}

Child::Child(const std::string& program, const std::vector<std::string>& args, const ChildOptions& options) {
  std::vector<std::string> words{program};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv = Pointers(words);
  std::vector<std::string> environment = Environment(options.environment);
  std::vector<char*> envp = Pointers(environment);
  // Opened here, not in the child, so that a folder that does not exist is this test's error.
  const std::string out = InDir(options.dir, options.out).string();
  const std::string err = InDir(options.dir, options.err).string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, options.dir.c_str());
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (err == out) {
    // One open file for both, as a shell's 2>&1 does: the two streams share an offset and interleave.
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  } else {
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  const int failed = posix_spawn(&m_pid, program.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (failed != 0) throw std::runtime_error("cannot start " + program + ": " + std::strerror(failed));
}

Child::~Child() {
  if (!m_reaped) {
    ::kill(m_pid, SIGKILL);
    Wait();
  }
}

void Child::Signal(int signal_number) const { ::kill(m_pid, signal_number); }

bool Child::Running() {
  if (m_reaped) return false;
  int status = 0;
  if (::waitpid(m_pid, &status, WNOHANG) == m_pid) Reap(status);
  return !m_reaped;
}

ChildEnd Child::Wait() {
  if (!m_reaped) {
    int status = 0;
    while (::waitpid(m_pid, &status, 0) == -1 && errno == EINTR) {
    }
    Reap(status);
  }
  return m_end;
}

void Child::Reap(int status) {
  m_reaped = true;
  m_end.exited = WIFEXITED(status);
  m_end.code = m_end.exited ? WEXITSTATUS(status) : -1;
  m_end.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
}

ChildEnd RunToEnd(const std::string& program, const std::vector<std::string>& args, const std::filesystem::path& dir) {
  Child child(program, args, dir);
  return child.Wait();
}

Output RunCaptured(const std::string& program, const std::vector<std::string>& args, const std::filesystem::path& dir) {
  const ChildEnd end = RunToEnd(program, args, dir);
  Output output;
  output.code = end.code;
  output.out = ReadFile(dir / "stdout.txt");
  output.err = ReadFile(dir / "stderr.txt");
  return output;
}

std::vector<std::string> Words(std::string_view line) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == ' ' || c == '\t' || c == '\n') {
      if (in_word) words.push_back(std::move(word));
      word.clear();
      in_word = false;
      continue;
    }
    in_word = true;
    if (c == '\'') {
      const std::size_t end = line.find('\'', i + 1);
      if (end == std::string_view::npos) throw std::invalid_argument("unclosed ' in: " + std::string(line));
      word.append(line.substr(i + 1, end - i - 1));
      i = end;
    } else if (c == '"') {
      for (++i; i < line.size() && line[i] != '"'; ++i) {
        // Inside double quotes a backslash escapes only these, as in a shell.
        if (line[i] == '\\' && i + 1 < line.size() && std::strchr("\"\\$`", line[i + 1]) != nullptr) ++i;
        word += line[i];
      }
      if (i >= line.size()) throw std::invalid_argument("unclosed \" in: " + std::string(line));
    } else if (c == '\\' && i + 1 < line.size()) {
      word += line[++i];
    } else {
      word += c;
    }
  }
  if (in_word) words.push_back(std::move(word));
  return words;
}

std::optional<std::filesystem::path> FindOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  const std::string folders(path);
  std::size_t begin = 0;
  while (begin <= folders.size()) {
    const std::size_t end = std::min(folders.find(':', begin), folders.size());
    const std::string folder = end == begin ? "." : folders.substr(begin, end - begin);
    const std::string candidate = folder + "/" + program;
    struct stat info {};
    if (::stat(candidate.c_str(), &info) == 0 && S_ISREG(info.st_mode) && ::access(candidate.c_str(), X_OK) == 0) {
      return std::filesystem::path(candidate);
    }
    begin = end + 1;
  }
  return std::nullopt;
}

bool OnPath(const std::string& program) { return FindOnPath(program).has_value(); }

int CountVideoFrames(const std::filesystem::path& video, const std::filesystem::path& dir) {
  const std::optional<std::filesystem::path> ffprobe = FindOnPath("ffprobe");
  if (!ffprobe) return -1;
  const Output probe = RunCaptured(ffprobe->string(),
                                   {"-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                                    "stream=nb_read_frames", "-of", "csv=p=0", video.string()},
                                   dir);
  if (probe.code != 0) return -1;
  try {
    std::size_t used = 0;
    const int frames = std::stoi(probe.out, &used);
    return probe.out.find_first_not_of(" \r\n", used) == std::string::npos ? frames : -1;
  } catch (const std::exception&) {
    return -1;
  }
}

}  // namespace bristle::test
