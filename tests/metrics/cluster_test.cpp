// SPDX-License-Identifier: MIT
// com_rendezvous's largest cluster (largest_cluster_fraction): touching discs are linked when their
// centres are at most diameter + 0.05 apart. The evaluator unions pairs through a grid one link
// wide; these layouts check it finds what all pairs would: chains that cross many cells in both
// axes, a robot just beyond the link, and robots far apart.
#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bristle/api/params.h"
#include "bristle/engine/world.h"
#include "bristle/metrics/evaluators.h"

namespace bristle {
namespace {

// Stands still, so the poses the test lays out are the ones the evaluator sees.
class Standing final : public Controller {
 public:
  std::optional<Message> Communicate(const Perception& perception) override {
    (void)perception;
    return std::nullopt;
  }
  Decision Decide(const Perception& perception) override {
    (void)perception;
    return {{0.0, 0.0}, Status::Close};
  }
};

double LargestClusterFraction(const std::vector<Pose>& poses) {
  WorldDef def;
  def.room_size = 20.0;
  World world(def, poses, [](const ControllerContext&) { return std::make_unique<Standing>(); });
  const std::unique_ptr<Evaluator> evaluator = MakeComRendezvousEvaluator(Params{}, def);
  Observer* observers[] = {evaluator.get()};
  RunRounds(world, 2, observers);
  for (const auto& [name, value] : evaluator->Result().metrics) {
    if (name == "largest_cluster_fraction") return value;
  }
  ADD_FAILURE() << "no largest_cluster_fraction";
  return -1.0;
}

TEST(ComCluster, ChainsAcrossCellsNearMissAndSinglesGiveTheAllPairsLargest) {
  std::vector<Pose> poses;
  // 30 robots on a diagonal going down and left, 0.283 apart (linked: the link is 0.25 + 0.05): one
  // cluster over ~20 cells a side; later UIDs lie lower and to the left, so links run to cells below and left too.
  for (int k = 0; k < 30; ++k) poses.push_back({7.0 - 0.2 * k, 7.0 - 0.2 * k, 0.0});
  // 10 robots along x going left, 0.29 apart, then one 0.31 beyond the last (not linked).
  for (int k = 0; k < 10; ++k) poses.push_back({4.0 - 0.29 * k, 15.0, 0.0});
  poses.push_back({4.0 - 0.29 * 9 - 0.31, 15.0, 0.0});
  // 10 robots 1.0 apart: ten clusters of one.
  for (int k = 0; k < 10; ++k) poses.push_back({18.0, 1.0 + 1.0 * k, 0.0});
  EXPECT_DOUBLE_EQ(LargestClusterFraction(poses), 30.0 / 51.0);
}

TEST(ComCluster, TwoChainsJoinedByOneLinkAreOneCluster) {
  std::vector<Pose> poses;
  for (int k = 0; k < 20; ++k) poses.push_back({2.0 + 0.29 * k, 5.0, 0.0});    // ends at x = 7.51
  for (int k = 0; k < 20; ++k) poses.push_back({7.51, 5.29 + 0.29 * k, 0.0});  // up from the end, 0.29 above it
  poses.push_back({15.0, 15.0, 0.0});
  EXPECT_DOUBLE_EQ(LargestClusterFraction(poses), 40.0 / 41.0);
}

}  // namespace
}  // namespace bristle
