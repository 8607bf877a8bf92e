#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# bench_engine --placement_seed places the robots: seeds 1 and 2 start them elsewhere (the mean
# starting x of the JSON's start_x_mean differs), seed 2 twice alike, and the context records it.
#   placement_seed_test.sh BENCH_ENGINE
set -euo pipefail
bench=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for run in 1 2 2b; do
  "$bench" --placement_seed="${run%b}" --benchmark_filter='^Full/scripted/allpairs/100$' \
    --benchmark_min_time=0.001 --benchmark_format=json >"$work/$run.json"
done
python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
runs = {}
for run in ("1", "2", "2b"):
    with open(f"{work}/{run}.json", encoding="utf-8") as handle:
        data = json.load(handle)
    runs[run] = (data["context"]["placement_seed"], data["benchmarks"][0]["start_x_mean"])
print(runs)
assert runs["1"][0] == "1" and runs["2"][0] == "2" and runs["2b"][0] == "2", "context placement_seed"
assert runs["1"][1] != runs["2"][1], "seeds 1 and 2 gave the same placement"
assert runs["2"][1] == runs["2b"][1], "seed 2 twice gave two placements"
print("placement seeds move the robots")
PY
