// SPDX-License-Identifier: MIT
// Bit-identity check for performance work: runs every registered behavior under a set of
// sensing, radio and filter settings and prints one line per case with a digest of the
// bodies' exact float state (World::StateHash after every round), the bytes sent, the
// statuses and the controllers' counters, then the number of readings taken (apart, so a
// change that only reads less, such as a controller reusing a reading of the same round,
// shows as that and nothing else). Build it against the code before and after an
// optimization and diff the two outputs: any change to a result shows.
//   bench_digest [rounds]      (default 300)
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "bristle/behaviors/registry.h"
#include "bristle/engine/noise.h"
#include "bristle/engine/world.h"

namespace {

struct Case {
  const char* label;
  int n;
  double room;
  double sigma;
  double range;
  double dropout;
  int threads;
  std::map<std::string, bristle::ParamValue, std::less<>> params;
};

struct CaseDigest {
  std::uint64_t digest = 0;    // state, statuses, bytes, counters
  std::uint64_t readings = 0;  // World::ReadingsTaken at the end
};

CaseDigest Digest(const std::string& behavior, const Case& c, int rounds) {
  bristle::WorldDef def;
  def.room_size = c.room;
  def.sensing.sigma = c.sigma;
  def.sensing.range = c.range;
  def.sensing.dropout = c.dropout;
  def.radio.range = c.range;
  def.threads = c.threads;
  def.seed = 7;
  def.beacons.push_back({"P", c.room / 2.0, c.room / 2.0, 0.0, 0.0});
  const bristle::BehaviorInfo* info = bristle::FindBehavior(behavior);
  if (info == nullptr) return {};
  // Only the parameters this behavior has (scripted robots have no variant or filter).
  std::map<std::string, bristle::ParamValue, std::less<>> given;
  for (const auto& [name, value] : c.params) {
    for (const bristle::ParamSpec& spec : info->params) {
      if (spec.name == name) given[name] = value;
    }
  }
  if (behavior == "scripted") given["turn_deg"] = 4.0;
  const bristle::Params params = bristle::ResolveParams(info->params, given);
  const auto poses = bristle::RandomPlacement(def, c.n, 3);
  bristle::World world(def, poses, [&](const bristle::ControllerContext& context) { return info->make(context, params); });
  std::uint64_t hash = 0;
  auto add = [&hash](std::uint64_t value) { hash = bristle::Mix64(hash ^ value); };
  for (int r = 0; r < rounds; ++r) {
    world.Step();
    add(world.StateHash());
    for (const bristle::RobotState& robot : world.Robots()) add(static_cast<std::uint64_t>(robot.status));
  }
  add(world.BytesSent());
  for (bristle::Uid uid = 1; uid <= static_cast<bristle::Uid>(c.n); ++uid) {
    for (const auto& [name, value] : world.CountersOf(uid)) add(static_cast<std::uint64_t>(value));
  }
  return {hash, world.ReadingsTaken()};
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 300;
  using P = std::map<std::string, bristle::ParamValue, std::less<>>;
  const std::vector<Case> cases = {
      {"n15_sigma0", 15, 10.0, 0.0, 0.0, 0.0, 1, {}},
      {"n15_sigma0.1", 15, 10.0, 0.1, 0.0, 0.0, 1, {}},
      {"n15_sigma0.3_literal", 15, 10.0, 0.3, 0.0, 0.0, 1, P{{"variant", std::string("literal")}}},
      {"n15_sigma0.2_median", 15, 10.0, 0.2, 0.0, 0.0, 1, P{{"filter", std::string("median")}}},
      {"n15_sigma0.2_hampel", 15, 10.0, 0.2, 0.0, 0.0, 1,
       P{{"filter", std::string("hampel")}, {"filter_window", std::int64_t{6}}}},
      {"n15_sigma0.2_alphabeta", 15, 10.0, 0.2, 0.0, 0.0, 1, P{{"filter", std::string("alphabeta")}}},
      {"n20_sigma0.1_dropout0.1", 20, 10.0, 0.1, 0.0, 0.1, 1, {}},
      {"n60_range2_sigma0.05_dropout0.05_t2", 60, 20.0, 0.05, 2.0, 0.05, 2, {}},
      {"n200_sigma0.05_t2", 200, 22.0, 0.05, 0.0, 0.0, 2, {}},
      // Density 1.0 with range 1.0: neighbours come and go, so com_rendezvous drops and rebuilds
      // touch windows of far readings (with dropouts too, which forget a dropped window).
      {"n400_range1_sigma0.05_t2", 400, 20.0, 0.05, 1.0, 0.0, 2, {}},
      {"n400_range1_sigma0.05_dropout0.02_t2", 400, 20.0, 0.05, 1.0, 0.02, 2, {}},
      // A range of 6 in a room of 10: sums are complete in some rounds only, so com_rendezvous
      // elects, stops and tests touches while robots leave and re-enter range.
      {"n30_range6_sigma0.05", 30, 10.0, 0.05, 6.0, 0.0, 1, {}},
      {"n30_range6_sigma0.05_dropout0.01", 30, 10.0, 0.05, 6.0, 0.01, 1, {}},
  };
  for (const char* behavior : {"scripted", "rendezvous_leader", "follow_leader", "circle", "com_rendezvous"}) {
    for (const Case& c : cases) {
      const int r = c.n >= 200 && c.range == 0.0 ? rounds / 3 : rounds;
      const auto [digest, readings] = Digest(behavior, c, r);
      std::printf("%-18s %-40s %016" PRIx64 " %12" PRIu64 "\n", behavior, c.label, digest, readings);
      std::fflush(stdout);
    }
  }
  return 0;
}
