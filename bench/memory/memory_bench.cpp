// SPDX-License-Identifier: MIT
// Peak resident memory and time per round of one world, for the memory and scaling
// figures of docs/performance.md:
//   bench_memory <behavior> <n> <rounds> [range]
// range > 0: sensing and radio range `range`, room grown to the paper's density (15 robots
// per 100 square units); range 0 (default): all-pairs sensing and radio in a room of density
// 0.4 robots per square unit, as bench_engine uses for n = 1,000. Prints one line:
//   behavior n range room rounds build_s ms_per_round robot_rounds_per_s peak_rss_mib
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "bristle/behaviors/registry.h"
#include "bristle/engine/world.h"

namespace {

double PeakRssMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: bench_memory <behavior> <n> <rounds> [range]\n");
    return 2;
  }
  const std::string behavior = argv[1];
  const int n = std::atoi(argv[2]);
  const int rounds = std::atoi(argv[3]);
  const double range = argc > 4 ? std::atof(argv[4]) : 0.0;
  const bristle::BehaviorInfo* info = bristle::FindBehavior(behavior);
  if (info == nullptr || n < 1 || rounds < 1) {
    std::fprintf(stderr, "bench_memory: unknown behavior or bad counts\n");
    return 2;
  }
  const double density = range > 0.0 ? 0.15 : 0.4;
  bristle::WorldDef def;
  def.room_size = std::max(10.0, std::sqrt(static_cast<double>(n) / density));
  def.sensing.range = range;
  def.radio.range = range;
  def.beacons.push_back({"P", def.room_size / 2.0, def.room_size / 2.0, 0.0, 0.0});
  std::map<std::string, bristle::ParamValue, std::less<>> given;
  if (behavior == "scripted") given["turn_deg"] = 4.0;
  const bristle::Params params = bristle::ResolveParams(info->params, given);
  const auto start = std::chrono::steady_clock::now();
  const auto poses = bristle::RandomPlacement(def, n, 1);
  bristle::World world(def, poses, [&](const bristle::ControllerContext& context) { return info->make(context, params); });
  world.Step();
  const auto built = std::chrono::steady_clock::now();
  for (int r = 0; r < rounds; ++r) world.Step();
  const auto done = std::chrono::steady_clock::now();
  const double build_s = std::chrono::duration<double>(built - start).count();
  const double run_s = std::chrono::duration<double>(done - built).count();
  const double ms = 1000.0 * run_s / rounds;
  std::printf("%s n=%d range=%g room=%.1f rounds=%d build_s=%.2f ms_per_round=%.3f robot_rounds_per_s=%.3g peak_rss_mib=%.1f\n",
              behavior.c_str(), n, range, def.room_size, rounds, build_s, ms, 1000.0 * n / ms, PeakRssMiB());
  return 0;
}
