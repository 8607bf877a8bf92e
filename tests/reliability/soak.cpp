// SPDX-License-Identifier: MIT
// reliability_soak: the long soak (not in the default suite). Runs N rounds of R circling robots
// and prints the invariant report; exit 0 when valid, 1 when an invariant broke, 2 on bad usage.
//   reliability_soak [ROUNDS [ROBOTS [SEED]]]     (default 1000000 20 1)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "stress_support.h"

int main(int argc, char** argv) {
  using bristle::reliability::RunChecked;
  using bristle::reliability::SoakScenario;
  std::int64_t rounds = 1'000'000;
  int robots = 20;
  std::uint64_t seed = 1;
  try {
    if (argc > 1) rounds = std::stoll(argv[1]);
    if (argc > 2) robots = std::stoi(argv[2]);
    if (argc > 3) seed = std::stoull(argv[3]);
    if (argc > 4 || rounds < 1 || robots < 1) throw std::invalid_argument("arguments");
  } catch (const std::exception&) {
    std::fputs("usage: reliability_soak [ROUNDS >= 1 [ROBOTS >= 1 [SEED]]]\n", stderr);
    return 2;
  }
  try {
    const auto start = std::chrono::steady_clock::now();
    std::int64_t done = 0;
    const auto report = RunChecked(SoakScenario(robots, rounds, seed), &done);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf(
        "soak: %lld rounds of %d robots (seed %llu) in %.1f s: %s\n"
        "  non-finite poses %lld, outside the room %lld, overlaps beyond 0.1 diameter %lld, count changes %lld\n"
        "  deepest overlap %.5f, deepest into a wall %.5f (room units)\n",
        static_cast<long long>(done), robots, static_cast<unsigned long long>(seed), seconds,
        report.Valid() ? "valid" : "INVALID", static_cast<long long>(report.non_finite),
        static_cast<long long>(report.outside), static_cast<long long>(report.overlapping),
        static_cast<long long>(report.count_changes), report.worst_overlap, report.worst_wall);
    if (!report.Valid()) std::printf("  first problem: %s\n", report.first_problem.c_str());
    return report.Valid() && done == rounds ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "reliability_soak: %s\n", error.what());
    return 1;
  }
}
