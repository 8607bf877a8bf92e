// SPDX-License-Identifier: MIT
// Sharding a sweep for batch schedulers without MPI (docs/cluster.md): `bristle sweep ... --shard K/N`
// runs a deterministic slice of the plan into its own folder, and `bristle merge` checks that the
// shards are exactly 1/N ... N/N of one sweep, each complete, before combining them.
#pragma once

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bristle/studies/sweep.h"

namespace bristle {

/// Slice `index` of `count` of a plan: the runs whose plan index i has i % count == index - 1.
/// Round-robin rather than blocks, so that every shard gets every cell's seeds (runs at high noise
/// last longer; blocks of cells would give one shard all the slow ones).
struct Shard {
  int index = 1;  ///< K, from 1
  int count = 1;  ///< N, the number of shards
};

/// Parses "K/N" with 1 <= K <= N; throws SweepError saying what is expected.
Shard ParseShard(std::string_view text);

/// "K/N".
std::string ShardName(const Shard& shard);

/// Whether run `index` of a plan belongs to `shard`.
bool InShard(std::size_t index, const Shard& shard);

/// The run indices of a plan with `total` runs that belong to `shard`, ascending.
std::vector<std::size_t> ShardIndices(std::size_t total, const Shard& shard);

/// The sweep's spec as JSON (the scenario file made absolute), enough for SweepPlan::Expand to rebuild it.
nlohmann::json SpecToJson(const SweepSpec& spec);

/// The spec written by SpecToJson; throws SweepError when `json` is not one.
SweepSpec SpecFromJson(const nlohmann::json& json);

/// Claims `dir` for `shard` of `plan` (ClaimSweepDir, then DIR/shard.json); throws SweepError when the
/// folder belongs to another shard or another grid.
void ClaimShardDir(const SweepPlan& plan, const Shard& shard, const std::filesystem::path& dir);

/// What a distributed sweep (MPI or one shard) finds in its folder before any run.
struct SweepResume {
  std::vector<std::optional<nlohmann::json>> records;  ///< per plan index: the record already in runs.jsonl, if any
  std::vector<std::size_t> pending;                    ///< plan indices to run now, in plan order
  std::size_t slice = 0;                               ///< runs of the plan (or of the shard)
  std::size_t done = 0;                                ///< of those, already in runs.jsonl
};

/// Claims `dir` for `plan` (or for its `shard`), repairs a truncated runs.jsonl and lists what is done and
/// what is left, at most `run_limit` runs; throws SweepError when the folder belongs to another grid or shard.
SweepResume ResumeSweep(const SweepPlan& plan, const std::filesystem::path& dir, const std::optional<Shard>& shard,
                        std::optional<std::size_t> run_limit);

/// What MergeShards combined.
struct MergeReport {
  std::size_t runs = 0;  ///< runs in the merged runs.jsonl (the whole plan)
  int shards = 0;        ///< shards merged (N)
  std::string scenario;  ///< the sweep's scenario name
};

/// Checks that `shard_dirs` hold every shard 1/N ... N/N of one sweep exactly once, each complete, then writes
/// out/sweep.json, out/runs.jsonl (plan order), out/table.csv and out/sigma50.csv, each whole or not at all.
/// Throws SweepError naming a missing, duplicated, foreign or incomplete shard; nothing is written then.
MergeReport MergeShards(std::span<const std::filesystem::path> shard_dirs, const std::filesystem::path& out);

}  // namespace bristle
