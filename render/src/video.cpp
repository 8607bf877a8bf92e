// SPDX-License-Identifier: MIT
// Video through ffmpeg: raw RGBA frames go down a pipe to its standard input.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "bristle/render/render.h"

extern char** environ;

namespace bristle::render {

std::optional<VideoFormat> VideoFormatFor(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".mp4") return VideoFormat::Mp4;
  if (ext == ".gif") return VideoFormat::Gif;
  return std::nullopt;
}

std::optional<std::filesystem::path> FindFfmpeg(const std::string& program) {
  if (program.empty()) return std::nullopt;
  if (program.find('/') != std::string::npos) {
    if (::access(program.c_str(), X_OK) == 0) return std::filesystem::path(program);
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  const std::string dirs = path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    const std::filesystem::path candidate = std::filesystem::path(dir) / program;
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return std::nullopt;
}

VideoSink::VideoSink(const VideoOptions& options, int width, int height)
    : m_options(options), m_width(width), m_height(height) {
  const auto format = VideoFormatFor(options.output);
  if (!format)
    throw RenderError("video file " + options.output.string() + ": the extension must be .mp4 or .gif");
  if (!(options.fps > 0.0 && options.fps <= 1000.0))
    throw RenderError("video fps must be in (0, 1000], got " + std::to_string(options.fps));
  if (options.crf < 0 || options.crf > 51) throw RenderError("video crf must be 0 .. 51, got " + std::to_string(options.crf));
  const auto ffmpeg = FindFfmpeg(options.ffmpeg);
  if (!ffmpeg)
    throw RenderError("ffmpeg not found (looked for '" + options.ffmpeg +
                      "' on PATH): cannot write " + options.output.string() + "; install it with: apt-get install ffmpeg");

  std::error_code ec;
  if (options.output.has_parent_path()) std::filesystem::create_directories(options.output.parent_path(), ec);
  // ffmpeg writes beside the output and the file is renamed only after a clean exit.
  std::string tempName = ".";
  tempName += options.output.filename().string();
  tempName += ".part";
  m_temp = options.output.parent_path() / tempName;

  std::vector<std::string> args = {ffmpeg->string(), "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgba",
                                   "-s", std::to_string(width) + "x" + std::to_string(height),
                                   "-framerate", std::to_string(options.fps), "-i", "pipe:0", "-an"};
  if (*format == VideoFormat::Mp4) {
    // yuv420p needs even sides; padding keeps odd frame sizes legal.
    for (const char* a : {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset", "veryfast",
                          "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4"})
      args.emplace_back(a);
    args.insert(args.end() - 2, {"-crf", std::to_string(options.crf)});
  } else {
    for (const char* a : {"-vf", "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=none",
                          "-loop", "0", "-f", "gif"})
      args.emplace_back(a);
  }
  args.push_back(m_temp.string());

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw RenderError(std::string("cannot create a pipe to ffmpeg: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    throw RenderError("cannot start " + ffmpeg->string() + ": " + std::strerror(rc));
  }
  m_pipe = fds[1];
  m_pid = pid;
}

VideoSink::~VideoSink() { Abort(); }

void VideoSink::Abort() {
  if (m_pid < 0) return;
  if (m_pipe >= 0) ::close(m_pipe);
  m_pipe = -1;
  // ffmpeg would otherwise finish a valid-looking file from a run that did not end.
  ::kill(m_pid, SIGTERM);
  int status = 0;
  while (::waitpid(m_pid, &status, 0) < 0 && errno == EINTR) {
  }
  m_pid = -1;
  std::error_code ec;
  std::filesystem::remove(m_temp, ec);
}

void VideoSink::Push(const Image& frame) {
  if (m_pipe < 0) throw RenderError("video " + m_options.output.string() + ": already finished");
  if (frame.width != m_width || frame.height != m_height)
    throw RenderError("video frame is " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                      ", expected " + std::to_string(m_width) + "x" + std::to_string(m_height));
  // A dead ffmpeg must be an error, not SIGPIPE killing the simulation: block it on this thread
  // while writing, and swallow the pending signal afterwards.
  sigset_t pipeSet;
  sigset_t previous;
  sigemptyset(&pipeSet);
  sigaddset(&pipeSet, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipeSet, &previous);
  const std::uint8_t* data = frame.pixels.data();
  std::size_t left = frame.pixels.size();
  int error = 0;
  while (left > 0) {
    const ssize_t n = ::write(m_pipe, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = errno;
      break;
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (error == EPIPE) {
    const timespec zero{0, 0};
    sigtimedwait(&pipeSet, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  if (error != 0)
    throw RenderError("ffmpeg stopped taking frames for " + m_options.output.string() + ": " + std::strerror(error));
  ++m_frames;
}

void VideoSink::Finish() {
  if (m_pid < 0) return;
  if (m_pipe >= 0) ::close(m_pipe);
  m_pipe = -1;
  int status = 0;
  while (::waitpid(m_pid, &status, 0) < 0 && errno == EINTR) {
  }
  m_pid = -1;
  std::error_code ec;
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok || m_frames == 0) {
    std::filesystem::remove(m_temp, ec);
    if (m_frames == 0) throw RenderError("video " + m_options.output.string() + ": no frames were sent; nothing written");
    std::string message = "ffmpeg failed (";
    if (WIFEXITED(status)) message += "exit status " + std::to_string(WEXITSTATUS(status));
    else message += "killed by a signal";
    message += ") writing " + m_options.output.string() + "; nothing written";
    throw RenderError(message);
  }
  std::filesystem::rename(m_temp, m_options.output, ec);
  if (ec) throw RenderError("cannot rename the video to " + m_options.output.string() + ": " + ec.message());
}

}  // namespace bristle::render
