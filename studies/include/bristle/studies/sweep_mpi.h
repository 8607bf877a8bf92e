// SPDX-License-Identifier: MIT
// MPI distribution of a sweep's runs (docs/cluster.md): rank 0 hands out run indices on request
// (dynamic load balancing: runs differ in length), every rank computes runs, rank 0 receives the
// records in completion order and is the only rank that writes files.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace bristle {

/// True when an MPI launcher started this process: Open MPI's mpirun/mpiexec (OMPI_COMM_WORLD_SIZE)
/// or a PMIx launcher such as `srun --mpi=pmix` (PMIX_RANK).
bool StartedByMpiLauncher();

/// True when this bristle was built with MPI (the CMake option BRISTLE_MPI).
bool MpiBuilt();

/// MPI_Init_thread (funneled: only the main thread calls MPI) for the life of the object, then MPI_Finalize.
/// Throws SweepError when bristle was built without MPI.
class MpiSession {
 public:
  MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  /// MPI_Finalize.
  ~MpiSession();
  /// This process's rank in MPI_COMM_WORLD (0 is the coordinator).
  int Rank() const { return m_rank; }
  /// Number of ranks in MPI_COMM_WORLD.
  int Size() const { return m_size; }

 private:
  int m_rank = 0;
  int m_size = 1;
};

/// A problem one rank met: the exit code it stands for (0 = none, 2 = bad input, 1 = failure) and its message.
struct RankProblem {
  int code = 0;         ///< exit code; 0 when there is no problem
  std::string message;  ///< what went wrong, for standard error
};

/// Collective over every rank: each passes its own problem (code 0 for none); every rank gets the
/// worst code, and the messages of every rank that had one (labelled by rank, identical ones once).
RankProblem AgreeOnProblems(const MpiSession& session, const RankProblem& mine);

/// Collective: rank 0's `text` on every rank.
std::string BroadcastText(const MpiSession& session, const std::string& text);

/// The work of one distributed sweep.
struct DistributedWork {
  std::vector<std::size_t> pending;  ///< rank 0: run indices to hand out, in this order (other ranks ignore it)
  int threads = 1;                   ///< compute threads in this rank (each asks rank 0 for its own runs)
  std::function<std::string(std::size_t)> compute;               ///< every rank: one run's record, from its index
  std::function<void(std::size_t, const std::string&)> deliver;  ///< rank 0's main thread: a finished run
  /// Rank 0's main thread, between reports: a problem (code != 0, such as 128 + a signal) stops handing out runs.
  std::function<RankProblem()> stop;
};

/// Collective (with a session; without one, this process alone on its own threads): runs every index of
/// `work.pending` once, somewhere, and delivers each record on rank 0 as it arrives. After a failure (a run throws,
/// delivery throws, or `work.stop` reports a problem) no new run is handed out, but runs already under way are still
/// delivered. Returns the first problem on rank 0 (code 1, or work.stop's code), and code 0 on the other ranks; pass it
/// to AgreeOnProblems.
RankProblem DistributeRuns(const MpiSession* session, const DistributedWork& work);

}  // namespace bristle
