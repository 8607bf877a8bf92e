// SPDX-License-Identifier: MIT
// What the sections of reproduction.md are made from: the plan, the finished sweeps and the crowd claim.
#pragma once

#include <string>
#include <vector>

#include "bristle/studies/reproduce.h"
#include "reproduce_crowd.h"
#include "reproduce_plan.h"
#include "reproduce_stats.h"

namespace bristle::reproduce {

/// A reproduction whose sweeps have all run.
struct Study {
  bool quick = false;                 ///< the quick grids
  Seeds seeds;                        ///< the seeds of every sweep of the plan (Study::jobs)
  Seeds crowd_seeds;                  ///< the seeds of the crowd sweep (fewer under --quick)
  std::vector<BehaviorSetup> setups;  ///< the four algorithms
  std::vector<Job> jobs;              ///< every sweep, in report order
  FinishedSweeps done;                ///< every sweep's runs, by id
  CrowdReport crowd;                  ///< the crowd claim, run and reported by itself
};

/// The "Claims" section: one row per claim of the paper's Results with what was measured and the verdict.
std::string ClaimsSection(const Study& study);

/// The "Robust runs that failed without noise" section: each failing seed of the claims that say "every time" or
/// "always", with what its own metrics say went wrong (empty text when every such run succeeded).
std::string FailuresSection(const Study& study);

/// The "C: neighbour determination against n and sigma" section: success and the circle's measures per cell.
std::string CircleNeighbourSection(const Finished& done);

}  // namespace bristle::reproduce
