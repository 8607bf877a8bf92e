// SPDX-License-Identifier: MIT
// Frames while the simulation runs. The simulation thread only copies a Scene (a few bytes per
// robot) into a bounded queue; worker threads, each with its own GL context, render, encode
// and write. Video frames may finish out of order, so they pass through a reorder buffer.
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "bristle/render/render.h"

namespace bristle::render {

struct FrameWriter::Impl {
  struct Job {
    std::int64_t index = 0;
    Scene scene;
  };

  FrameWriterOptions options;
  TrailBuffer trails;
  std::mutex mutex;
  std::condition_variable hasJob;
  std::condition_variable hasRoom;
  std::deque<Job> queue;
  bool stopping = false;
  std::exception_ptr error;
  std::vector<std::thread> workers;
  std::vector<std::pair<std::int64_t, std::int64_t>> index;  // (frame, round)
  std::int64_t lastRound = -1;
  bool finished = false;

  std::unique_ptr<VideoSink> video;
  std::mutex videoMutex;
  std::map<std::int64_t, Image> pending;  // rendered frames waiting for their turn in the video
  std::int64_t nextVideoFrame = 0;

  explicit Impl(FrameWriterOptions o) : options(std::move(o)), trails(options.style.trail_length) {}

  void Message(const std::string& text) const {
    if (options.on_message) options.on_message(text);
    else std::cerr << "bristle: " << text << "\n";
  }

  void Work() {
    Renderer renderer;
    Image image;
    for (;;) {
      Job job;
      {
        std::unique_lock lock(mutex);
        hasJob.wait(lock, [&] { return stopping || !queue.empty(); });
        if (queue.empty()) return;
        job = std::move(queue.front());
        queue.pop_front();
        hasRoom.notify_one();
      }
      try {
        renderer.RenderInto(job.scene, options.style, image);
        if (!options.folder.empty()) {
          char name[32];
          std::snprintf(name, sizeof(name), "frame_%06lld.png", static_cast<long long>(job.index));
          WritePng(options.folder / name, image, options.style.png_compression);
        }
        if (video) Feed(job.index, image);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
      }
    }
  }

  void Feed(std::int64_t frame, const Image& image) {
    std::lock_guard lock(videoMutex);
    pending.emplace(frame, image);
    for (auto it = pending.find(nextVideoFrame); it != pending.end(); it = pending.find(nextVideoFrame)) {
      video->Push(it->second);
      pending.erase(it);
      ++nextVideoFrame;
    }
  }

  void Enqueue(Scene scene) {
    std::unique_lock lock(mutex);
    if (finished) throw RenderError("frame writer: a frame was submitted after Finish");
    if (error) std::rethrow_exception(error);
    hasRoom.wait(lock, [&] { return queue.size() < static_cast<std::size_t>(options.queue_limit); });
    const auto frame = static_cast<std::int64_t>(index.size());
    index.emplace_back(frame, scene.round);
    lastRound = scene.round;
    queue.push_back({frame, std::move(scene)});
    hasJob.notify_one();
  }

  void Stop() {
    {
      std::lock_guard lock(mutex);
      stopping = true;
    }
    hasJob.notify_all();
    for (std::thread& worker : workers)
      if (worker.joinable()) worker.join();
  }

  void WriteIndex() const {
    const std::filesystem::path path = options.folder / "frames.csv";
    std::filesystem::path temp = path;
    temp += ".tmp";
    {
      std::ofstream out(temp);
      out << "frame,round,file\n";
      for (const auto& [frame, round] : index) {
        char name[32];
        std::snprintf(name, sizeof(name), "frame_%06lld.png", static_cast<long long>(frame));
        out << frame << ',' << round << ',' << name << '\n';
      }
      if (!out) throw RenderError("cannot write " + path.string());
    }
    std::error_code ec;
    std::filesystem::rename(temp, path, ec);
    if (ec) throw RenderError("cannot write " + path.string() + ": " + ec.message());
  }
};

FrameWriter::FrameWriter(FrameWriterOptions options) : m_impl(std::make_unique<Impl>(std::move(options))) {
  FrameWriterOptions& o = m_impl->options;
  Validate(o.style);
  if (o.every < 1) throw RenderError("frames: every must be >= 1 round, got " + std::to_string(o.every));
  if (o.threads < 1 || o.threads > 64) throw RenderError("frames: threads must be 1 .. 64, got " + std::to_string(o.threads));
  if (o.queue_limit < 1) throw RenderError("frames: queue_limit must be >= 1, got " + std::to_string(o.queue_limit));
  if (o.folder.empty() && !o.video) throw RenderError("frames: neither an output folder nor a video was given");
  if (!o.folder.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.folder, ec);
    if (ec) throw RenderError("cannot create frame folder " + o.folder.string() + ": " + ec.message());
  }
  if (o.video) {
    if (!VideoFormatFor(o.video->output))
      throw RenderError("video file " + o.video->output.string() + ": the extension must be .mp4 or .gif");
    if (!FindFfmpeg(o.video->ffmpeg)) {
      m_impl->Message("ffmpeg not found on PATH: no video written to " + o.video->output.string() +
                      (o.folder.empty() ? std::string("; install it with: apt-get install ffmpeg")
                                        : "; PNG frames are still written to " + o.folder.string() +
                                              " (install ffmpeg with: apt-get install ffmpeg)"));
    } else {
      m_impl->video = std::make_unique<VideoSink>(*o.video, o.style.width, o.style.height);
    }
    if (!m_impl->video && o.folder.empty()) throw RenderError("ffmpeg not found and no frame folder given: nothing to write");
  }
  for (int i = 0; i < o.threads; ++i) m_impl->workers.emplace_back([impl = m_impl.get()] { impl->Work(); });
}

FrameWriter::~FrameWriter() {
  m_impl->Stop();
  if (m_impl->video) m_impl->video->Abort();
}

void FrameWriter::OnStart(const World& world) {
  m_impl->trails.Record(world.Robots());
  m_impl->Enqueue(SceneFromWorld(world, &m_impl->trails, m_impl->options.style.contact_rings));
}

void FrameWriter::OnRound(const World& world) {
  m_impl->trails.Record(world.Robots());
  if (world.Round() % m_impl->options.every == 0)
    m_impl->Enqueue(SceneFromWorld(world, &m_impl->trails, m_impl->options.style.contact_rings));
}

void FrameWriter::OnFinish(const World& world) {
  if (m_impl->options.final_frame && m_impl->lastRound != world.Round())
    m_impl->Enqueue(SceneFromWorld(world, &m_impl->trails, m_impl->options.style.contact_rings));
  Finish();
}

void FrameWriter::Submit(Scene scene) { m_impl->Enqueue(std::move(scene)); }

void FrameWriter::Finish() {
  if (m_impl->finished) return;
  m_impl->Stop();
  m_impl->finished = true;
  if (m_impl->error) std::rethrow_exception(m_impl->error);
  if (m_impl->video) {
    // Finish renames the video only after ffmpeg exits cleanly.
    std::unique_ptr<VideoSink> video = std::move(m_impl->video);
    video->Finish();
  }
  if (!m_impl->options.folder.empty()) m_impl->WriteIndex();
}

std::int64_t FrameWriter::FramesQueued() const {
  std::lock_guard lock(m_impl->mutex);
  return static_cast<std::int64_t>(m_impl->index.size());
}

bool FrameWriter::VideoActive() const { return m_impl->video != nullptr; }

}  // namespace bristle::render
