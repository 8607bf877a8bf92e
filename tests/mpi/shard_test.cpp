// SPDX-License-Identifier: MIT
// Shards: parsing K/N, slices that partition a plan, and the spec written into shard.json reading back.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "bristle/studies/shard.h"

namespace bristle {
namespace {

TEST(Shard, ParsesKOverN) {
  const Shard shard = ParseShard("2/8");
  EXPECT_EQ(shard.index, 2);
  EXPECT_EQ(shard.count, 8);
  EXPECT_EQ(ShardName(shard), "2/8");
  EXPECT_EQ(ParseShard("1/1").count, 1);
}

TEST(Shard, RejectsWhatIsNotKOverN) {
  for (const char* bad : {"", "3", "0/3", "4/3", "1/0", "a/3", "1/3x", "-1/3", "1//3", "/3", "2/"}) {
    EXPECT_THROW(ParseShard(bad), SweepError) << bad;
  }
  try {
    ParseShard("4/3");
    FAIL() << "4/3 accepted";
  } catch (const SweepError& error) {
    EXPECT_NE(std::string(error.what()).find("K = 4 is more than N = 3"), std::string::npos) << error.what();
  }
}

TEST(Shard, SlicesPartitionThePlanRoundRobin) {
  for (const int count : {1, 2, 3, 7}) {
    for (const std::size_t total : {std::size_t{0}, std::size_t{1}, std::size_t{5}, std::size_t{24}}) {
      std::multiset<std::size_t> all;
      for (int index = 1; index <= count; ++index) {
        const Shard shard{index, count};
        const std::vector<std::size_t> slice = ShardIndices(total, shard);
        EXPECT_TRUE(std::is_sorted(slice.begin(), slice.end()));
        // Sizes differ by at most one: round-robin spreads every cell's seeds over the shards.
        EXPECT_LE(slice.size(), (total + static_cast<std::size_t>(count) - 1) / static_cast<std::size_t>(count));
        EXPECT_GE(slice.size(), total / static_cast<std::size_t>(count));
        for (const std::size_t run : slice) {
          EXPECT_TRUE(InShard(run, shard));
          all.insert(run);
        }
      }
      ASSERT_EQ(all.size(), total) << count << " shards of " << total;
      for (std::size_t run = 0; run < total; ++run) EXPECT_EQ(all.count(run), 1U) << run;
    }
  }
  EXPECT_EQ(ShardIndices(8, {2, 3}), (std::vector<std::size_t>{1, 4, 7}));
}

TEST(Shard, SpecReadsBackFromJson) {
  SweepSpec spec;
  spec.scenario_file = "some/dir/../my.toml";
  spec.fixed = {{"rounds", "300", "--set rounds=300"}};
  spec.noise = {"0", "0.05"};
  spec.robots = {"10", "20"};
  spec.seed_first = 3;
  spec.seed_last = 9;
  spec.axes = {{"behavior.params.variant", {"literal", "robust"}}};
  const SweepSpec back = SpecFromJson(SpecToJson(spec));
  EXPECT_TRUE(back.scenario_file.is_absolute());
  EXPECT_EQ(back.scenario_file.filename(), "my.toml");
  EXPECT_EQ(back.scenario_file.parent_path().filename(), "some");
  ASSERT_EQ(back.fixed.size(), 1U);
  EXPECT_EQ(back.fixed[0].key, "rounds");
  EXPECT_EQ(back.fixed[0].value, "300");
  EXPECT_EQ(back.fixed[0].origin, "--set rounds=300");
  EXPECT_EQ(back.noise, spec.noise);
  EXPECT_EQ(back.robots, spec.robots);
  EXPECT_EQ(back.seed_first, 3U);
  EXPECT_EQ(back.seed_last, 9U);
  ASSERT_EQ(back.axes.size(), 1U);
  EXPECT_EQ(back.axes[0].key, "behavior.params.variant");
  EXPECT_EQ(back.axes[0].values, spec.axes[0].values);
  // Written again, it is the same text: shard.json comparisons do not depend on how a path was spelled.
  EXPECT_EQ(SpecToJson(back), SpecToJson(spec));
  EXPECT_THROW(SpecFromJson(nlohmann::json{{"noise", 1}}), SweepError);
}

}  // namespace
}  // namespace bristle
