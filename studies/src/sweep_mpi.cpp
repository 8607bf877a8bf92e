// SPDX-License-Identifier: MIT
#include "bristle/studies/sweep_mpi.h"

#include <fmt/format.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "bristle/studies/sweep.h"

#if BRISTLE_MPI_ENABLED
#include <mpi.h>
#endif

namespace bristle {
namespace {

// Worker -> rank 0: a report, which is also the request for the next run of that compute slot.
constexpr int kTagReport = 1;
// Rank 0 -> worker: the next run index, or kStop.
constexpr int kTagReply = 2;
constexpr std::int64_t kStop = -1;
// How long the main thread of a rank sleeps when neither MPI nor its compute threads have news. Open
// MPI's blocking calls spin on a core; polling leaves the cores to the runs.
constexpr auto kPollInterval = std::chrono::milliseconds(1);

enum class ReportKind : std::uint8_t { kHello = 0, kResult = 1, kFailed = 2 };

struct Report {
  ReportKind kind = ReportKind::kHello;
  std::int64_t index = kStop;
  std::string text;  // the record, or the failure message
};

// Reports of a rank's compute threads waiting for the main thread (the only one calling MPI).
class Outbox {
 public:
  void Push(Report report) {
    {
      const std::lock_guard lock(m_mutex);
      m_reports.push_back(std::move(report));
    }
    m_ready.notify_one();
  }
  std::deque<Report> TakeAll() {
    const std::lock_guard lock(m_mutex);
    return std::exchange(m_reports, {});
  }
  // Waits at most one poll interval for a report.
  void Wait() {
    std::unique_lock lock(m_mutex);
    m_ready.wait_for(lock, kPollInterval, [&] { return !m_reports.empty(); });
  }

 private:
  std::mutex m_mutex;
  std::condition_variable m_ready;
  std::deque<Report> m_reports;
};

Report ComputeReport(const DistributedWork& work, std::size_t index) {
  Report report;
  report.index = static_cast<std::int64_t>(index);
  try {
    report.text = work.compute(index);
    report.kind = ReportKind::kResult;
  } catch (const std::exception& error) {
    report.kind = ReportKind::kFailed;
    report.text = error.what();
  }
  return report;
}

// Rank 0: hands out run indices to its own threads and to the worker ranks, in todo order.
class Scheduler {
 public:
  explicit Scheduler(const std::vector<std::size_t>& todo) : m_todo(todo) {}
  std::optional<std::size_t> Next() {
    const std::lock_guard lock(m_mutex);
    if (m_stopped || m_next == m_todo.size()) return std::nullopt;
    return m_todo[m_next++];
  }
  void Stop() {
    const std::lock_guard lock(m_mutex);
    m_stopped = true;
  }

 private:
  std::mutex m_mutex;
  const std::vector<std::size_t>& m_todo;
  std::size_t m_next = 0;
  bool m_stopped = false;
};

#if BRISTLE_MPI_ENABLED

constexpr std::size_t kHeaderBytes = 1 + sizeof(std::int64_t);

std::string Encode(const Report& report) {
  std::string bytes(kHeaderBytes, '\0');
  bytes[0] = static_cast<char>(report.kind);
  std::memcpy(bytes.data() + 1, &report.index, sizeof(report.index));
  bytes += report.text;
  return bytes;
}

Report Decode(const std::string& bytes) {
  if (bytes.size() < kHeaderBytes) throw std::runtime_error("MPI: a truncated report from a worker rank");
  Report report;
  report.kind = static_cast<ReportKind>(bytes[0]);
  std::memcpy(&report.index, bytes.data() + 1, sizeof(report.index));
  report.text = bytes.substr(kHeaderBytes);
  return report;
}

void Check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(fmt::format("MPI: {} failed (error {})", what, code));
}

int CountOf(std::size_t bytes) {
  if (bytes > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw std::runtime_error("MPI: a message over 2 GB");
  }
  return static_cast<int>(bytes);
}

// Receives a message already seen by MPI_Iprobe.
std::string ReceiveBytes(const MPI_Status& status) {
  int count = 0;
  Check(MPI_Get_count(&status, MPI_CHAR, &count), "MPI_Get_count");
  std::string bytes(static_cast<std::size_t>(count), '\0');
  Check(MPI_Recv(bytes.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
        "MPI_Recv");
  return bytes;
}

void SendBytes(const std::string& bytes, int destination, int tag) {
  Check(MPI_Send(bytes.data(), CountOf(bytes.size()), MPI_CHAR, destination, tag, MPI_COMM_WORLD), "MPI_Send");
}

// A worker rank's runs waiting for its compute threads.
class WorkQueue {
 public:
  void Push(std::size_t index) {
    {
      const std::lock_guard lock(m_mutex);
      m_indices.push_back(index);
    }
    m_ready.notify_one();
  }
  void Close() {
    {
      const std::lock_guard lock(m_mutex);
      m_closed = true;
    }
    m_ready.notify_all();
  }
  std::optional<std::size_t> Pop() {
    std::unique_lock lock(m_mutex);
    m_ready.wait(lock, [&] { return m_closed || !m_indices.empty(); });
    if (m_indices.empty()) return std::nullopt;
    const std::size_t index = m_indices.front();
    m_indices.pop_front();
    return index;
  }

 private:
  std::mutex m_mutex;
  std::condition_variable m_ready;
  std::deque<std::size_t> m_indices;
  bool m_closed = false;
};

// A worker rank: asks rank 0 for runs, one request open per compute thread, and sends back each record.
void Work(const DistributedWork& work) {
  WorkQueue queue;
  Outbox outbox;
  std::vector<std::thread> threads;
  for (int t = 0; t < work.threads; ++t) {
    threads.emplace_back([&] {
      while (const std::optional<std::size_t> index = queue.Pop()) outbox.Push(ComputeReport(work, *index));
    });
  }
  // Each compute slot has exactly one request open at rank 0; a slot ends when rank 0 answers kStop,
  // which it does only after the slot's last result has been received.
  for (int t = 0; t < work.threads; ++t) SendBytes(Encode(Report{}), 0, kTagReport);
  int live = work.threads;
  while (live > 0) {
    for (const Report& report : outbox.TakeAll()) SendBytes(Encode(report), 0, kTagReport);
    int arrived = 0;
    MPI_Status status;
    Check(MPI_Iprobe(0, kTagReply, MPI_COMM_WORLD, &arrived, &status), "MPI_Iprobe");
    if (arrived == 0) {
      outbox.Wait();
      continue;
    }
    std::int64_t reply = kStop;
    Check(MPI_Recv(&reply, 1, MPI_INT64_T, 0, kTagReply, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    if (reply == kStop) {
      --live;
    } else {
      queue.Push(static_cast<std::size_t>(reply));
    }
  }
  queue.Close();
  for (std::thread& thread : threads) thread.join();
}

#endif

// Rank 0 (or a process on its own when `session` is null): runs on its own threads, answers the worker
// ranks' requests, and delivers every record on this (the main) thread.
RankProblem Coordinate(const MpiSession* session, const DistributedWork& work, int remote_slots) {
  Scheduler scheduler(work.pending);
  Outbox outbox;
  RankProblem problem;
  auto fail = [&](int code, std::string message) {
    if (problem.code == 0) problem = {code, std::move(message)};
    scheduler.Stop();
  };
  auto handle = [&](const Report& report, int rank) {
    if (report.kind == ReportKind::kFailed) {
      fail(1, session != nullptr && session->Size() > 1
                  ? fmt::format("rank {}, run {}: {}", rank, report.index, report.text)
                  : report.text);
    } else if (report.kind == ReportKind::kResult) {
      try {
        work.deliver(static_cast<std::size_t>(report.index), report.text);
      } catch (const std::exception& error) {
        fail(1, error.what());
      }
    }
  };

  std::atomic<int> local_running{work.threads};
  std::vector<std::thread> threads;
  for (int t = 0; t < work.threads; ++t) {
    threads.emplace_back([&] {
      while (const std::optional<std::size_t> index = scheduler.Next()) outbox.Push(ComputeReport(work, *index));
      local_running.fetch_sub(1);
      outbox.Push(Report{});  // wakes the main thread to notice
    });
  }

  int remote_live = remote_slots;
  while (remote_live > 0 || local_running.load() > 0) {
    for (const Report& report : outbox.TakeAll()) handle(report, 0);
    if (work.stop) {
      if (RankProblem stop = work.stop(); stop.code != 0) fail(stop.code, std::move(stop.message));
    }
#if BRISTLE_MPI_ENABLED
    int arrived = 0;
    MPI_Status status;
    if (remote_live > 0) Check(MPI_Iprobe(MPI_ANY_SOURCE, kTagReport, MPI_COMM_WORLD, &arrived, &status), "MPI_Iprobe");
    if (arrived != 0) {
      const int source = status.MPI_SOURCE;
      handle(Decode(ReceiveBytes(status)), source);
      const std::optional<std::size_t> next = scheduler.Next();
      const std::int64_t reply = next ? static_cast<std::int64_t>(*next) : kStop;
      Check(MPI_Send(&reply, 1, MPI_INT64_T, source, kTagReply, MPI_COMM_WORLD), "MPI_Send");
      if (reply == kStop) --remote_live;
      continue;
    }
#endif
    outbox.Wait();
  }
  for (std::thread& thread : threads) thread.join();
  for (const Report& report : outbox.TakeAll()) handle(report, 0);
  return problem;
}

}  // namespace

bool StartedByMpiLauncher() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr;
}

#if !BRISTLE_MPI_ENABLED

bool MpiBuilt() { return false; }

MpiSession::MpiSession() {
  throw SweepError(
      "this bristle was built without MPI (configure with -DBRISTLE_MPI=ON and libopenmpi-dev installed); "
      "use --shard K/N and `bristle merge` to split a sweep without MPI");
}

MpiSession::~MpiSession() = default;

RankProblem AgreeOnProblems(const MpiSession& session, const RankProblem& mine) {
  (void)session;
  return mine;
}

std::string BroadcastText(const MpiSession& session, const std::string& text) {
  (void)session;
  return text;
}

RankProblem DistributeRuns(const MpiSession* session, const DistributedWork& work) {
  (void)session;
  if (work.threads < 1) throw SweepError("a sweep needs at least one worker thread");
  return Coordinate(nullptr, work, 0);
}

#else

bool MpiBuilt() { return true; }

MpiSession::MpiSession() {
  int provided = 0;
  Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error("MPI: this MPI library does not allow threads (MPI_THREAD_FUNNELED)");
  }
  Check(MPI_Comm_rank(MPI_COMM_WORLD, &m_rank), "MPI_Comm_rank");
  Check(MPI_Comm_size(MPI_COMM_WORLD, &m_size), "MPI_Comm_size");
}

MpiSession::~MpiSession() { MPI_Finalize(); }

std::string BroadcastText(const MpiSession& session, const std::string& text) {
  int length = session.Rank() == 0 ? CountOf(text.size()) : 0;
  Check(MPI_Bcast(&length, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  std::string result = session.Rank() == 0 ? text : std::string(static_cast<std::size_t>(length), '\0');
  Check(MPI_Bcast(result.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return result;
}

RankProblem AgreeOnProblems(const MpiSession& session, const RankProblem& mine) {
  const int size = session.Size();
  const bool root = session.Rank() == 0;
  const int mine_header[2] = {mine.code, CountOf(mine.message.size())};
  std::vector<int> headers(root ? static_cast<std::size_t>(2 * size) : 0);
  Check(MPI_Gather(mine_header, 2, MPI_INT, headers.data(), 2, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  std::vector<int> lengths, offsets;
  std::string all;
  if (root) {
    int total = 0;
    for (int r = 0; r < size; ++r) {
      lengths.push_back(headers[2 * static_cast<std::size_t>(r) + 1]);
      offsets.push_back(total);
      total += lengths.back();
    }
    all.resize(static_cast<std::size_t>(total));
  }
  std::string sent = mine.message;
  Check(MPI_Gatherv(sent.data(), mine_header[1], MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0,
                    MPI_COMM_WORLD),
        "MPI_Gatherv");
  RankProblem agreed;
  if (root) {
    std::vector<std::string> seen;
    for (int r = 0; r < size; ++r) {
      const int code = headers[2 * static_cast<std::size_t>(r)];
      if (code == 0) continue;
      // A usage error (2) or a signal (128 + n) outranks a plain failure (1): it says more.
      agreed.code = std::max(agreed.code, code);
      const std::string text = all.substr(static_cast<std::size_t>(offsets[static_cast<std::size_t>(r)]),
                                          static_cast<std::size_t>(lengths[static_cast<std::size_t>(r)]));
      if (std::find(seen.begin(), seen.end(), text) != seen.end()) continue;
      seen.push_back(text);
      if (!agreed.message.empty()) agreed.message += "\n";
      agreed.message += r > 0 ? fmt::format("(rank {}) {}", r, text) : text;
    }
  }
  Check(MPI_Bcast(&agreed.code, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  agreed.message = BroadcastText(session, agreed.message);
  return agreed;
}

RankProblem DistributeRuns(const MpiSession* session, const DistributedWork& work) {
  if (work.threads < 1) throw SweepError("a sweep needs at least one worker thread");
  if (session == nullptr) return Coordinate(nullptr, work, 0);
  const int remote = session->Rank() == 0 ? 0 : work.threads;
  int remote_slots = 0;
  Check(MPI_Reduce(&remote, &remote_slots, 1, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD), "MPI_Reduce");
  if (session->Rank() == 0) return Coordinate(session, work, remote_slots);
  Work(work);
  return {};
}

#endif

}  // namespace bristle
