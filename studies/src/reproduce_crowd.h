// SPDX-License-Identifier: MIT
// The crowd claim of `bristle reproduce`: follow the leader with many robots, the paper's transitive
// "close" against the direct-only rule, measured in contacts, contact duration, jams, lag and success.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "bristle/studies/reproduce.h"
#include "reproduce_plan.h"

namespace bristle::reproduce {

/// What the crowd sweep found, ready for reproduction.md.
struct CrowdReport {
  std::string claim;     ///< the paper's claim, quoted (names "collision")
  std::string measured;  ///< the numbers behind the verdict, one cell
  std::string verdict;   ///< "**holds**", "**partly holds**" or "**does not hold**"
  std::string section;   ///< a markdown section: the table per n, rule and sigma, and the paired test per n
  std::string command;   ///< the equivalent `bristle sweep` command line
  Seeds seeds;           ///< the seeds of every cell
  std::size_t runs = 0;  ///< runs in the sweep
  double seconds = 0.0;  ///< wall time of the sweep
};

/// Runs (or resumes) the crowd sweep in OUT/sweeps/B-crowd/ as `options` say: fig2_follow_leader with
/// n in {8, 16, 24, 32, 48} (quick: {8, 24, 48}) x behavior.params.max_hops in {0 (transitive), 1 (direct)} x
/// sigma in {0, 0.02}, paired seeds options.seed_first..seed_last (quick: the first 2 of them); draws
/// OUT/plots/B-crowd-contacts.png (contacts per robot-round against n, one line per rule, a panel per sigma) when
/// gnuplot is there. Throws SweepStopped on a stop.
CrowdReport RunCrowdClaim(const ReproduceOptions& options);

}  // namespace bristle::reproduce
