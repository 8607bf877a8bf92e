// SPDX-License-Identifier: MIT
// A fork-join pool for the per-robot phases of a round (sense lists, communicate, decide).
// Work is split into contiguous chunks of robot indices, one per thread, and every chunk
// writes only its own slots; the caller merges chunks in order, so the result is the same
// bits for any thread count.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace bristle::detail {

/// Runs job(part, begin, end) over [0, count) in `Parts()` contiguous chunks, part 0 on the caller.
class PhasePool {
 public:
  /// `threads` >= 1; threads - 1 workers are started.
  explicit PhasePool(int threads) : m_parts(threads < 1 ? 1 : static_cast<std::size_t>(threads)) {
    for (std::size_t part = 1; part < m_parts; ++part) m_workers.emplace_back([this, part] { Work(part); });
  }
  ~PhasePool() {
    {
      std::lock_guard lock(m_mutex);
      m_quit = true;
      ++m_generation;
    }
    m_wake.notify_all();
    for (std::thread& worker : m_workers) worker.join();
  }
  PhasePool(const PhasePool&) = delete;
  PhasePool& operator=(const PhasePool&) = delete;

  /// Number of chunks a job is split into.
  std::size_t Parts() const { return m_parts; }

  /// Runs the job and waits; rethrows the exception of the lowest failing part (the one a
  /// sequential loop would have met first).
  /// The job is called as job(part, begin, end); it is borrowed, not copied (no allocation).
  template <class Job>
  void Run(std::size_t count, Job& job) {
    if (m_parts == 1) {
      job(std::size_t{0}, std::size_t{0}, count);
      return;
    }
    m_errors.assign(m_parts, nullptr);
    {
      std::lock_guard lock(m_mutex);
      m_jobObject = &job;
      m_jobCall = [](void* object, std::size_t part, std::size_t begin, std::size_t end) {
        (*static_cast<Job*>(object))(part, begin, end);
      };
      m_count = count;
      m_pending = m_parts - 1;
      ++m_generation;
    }
    m_wake.notify_all();
    RunPart(0);
    std::unique_lock lock(m_mutex);
    m_done.wait(lock, [this] { return m_pending == 0; });
    m_jobObject = nullptr;
    m_jobCall = nullptr;
    for (const std::exception_ptr& error : m_errors) {
      if (error) std::rethrow_exception(error);
    }
  }

 private:
  void RunPart(std::size_t part) {
    const std::size_t begin = m_count * part / m_parts;
    const std::size_t end = m_count * (part + 1) / m_parts;
    try {
      m_jobCall(m_jobObject, part, begin, end);
    } catch (...) {
      m_errors[part] = std::current_exception();
    }
  }

  void Work(std::size_t part) {
    std::size_t seen = 0;
    for (;;) {
      {
        std::unique_lock lock(m_mutex);
        m_wake.wait(lock, [&] { return m_generation != seen; });
        seen = m_generation;
        if (m_quit) return;
      }
      RunPart(part);
      {
        std::lock_guard lock(m_mutex);
        --m_pending;
      }
      m_done.notify_one();
    }
  }

  std::size_t m_parts;
  std::vector<std::thread> m_workers;
  std::mutex m_mutex;
  std::condition_variable m_wake, m_done;
  std::size_t m_generation = 0;
  std::size_t m_pending = 0;
  bool m_quit = false;
  void* m_jobObject = nullptr;
  void (*m_jobCall)(void*, std::size_t, std::size_t, std::size_t) = nullptr;
  std::size_t m_count = 0;
  std::vector<std::exception_ptr> m_errors;
};

}  // namespace bristle::detail
