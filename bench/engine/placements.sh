#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One bench_engine filter on several random placements (--placement_seed), repetitions
# interleaved (seed 1, seed 2, ..., seed 1, ...) so the machine's drift hits every placement
# alike; then report.py per placement: each cell's ratio and each series' slope on the fastest
# repetition of each placement, as the median over the placements and their range.
#   bench/engine/placements.sh BENCH FILTER [SEEDS] [REPETITIONS] [OUT_DIR]
# SEEDS is a comma-separated list of distinct non-negative integers (default 1,2,3,4,5),
# REPETITIONS defaults to 3, OUT_DIR to a new temporary folder (one JSON file per seed and
# repetition is kept there).
set -euo pipefail
[[ $# -ge 2 && $# -le 5 ]] || { echo "usage: placements.sh BENCH FILTER [SEEDS] [REPETITIONS] [OUT_DIR]" >&2; exit 2; }
filter=$2
seeds=${3:-1,2,3,4,5}
reps=${4:-3}
[[ -f $1 && -x $1 ]] || { echo "placements.sh: $1 is not an executable bench_engine" >&2; exit 2; }
bench=$(realpath -- "$1")
[[ $seeds =~ ^(0|[1-9][0-9]*)(,(0|[1-9][0-9]*))*$ ]] ||
  { echo "placements.sh: SEEDS must be a comma-separated list of non-negative integers, got '$seeds'" >&2; exit 2; }
IFS=, read -r -a seed_list <<<"$seeds"
duplicate=$(printf '%s\n' "${seed_list[@]}" | sort | uniq -d | head -n 1)
[[ -z $duplicate ]] || { echo "placements.sh: SEEDS has seed $duplicate more than once" >&2; exit 2; }
[[ $reps =~ ^[1-9][0-9]*$ ]] || { echo "placements.sh: REPETITIONS must be a positive integer, got '$reps'" >&2; exit 2; }
out=${5:-$(mktemp -d)}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mkdir -p "$out"
files=()
for ((i = 1; i <= reps; ++i)); do
  for seed in "${seed_list[@]}"; do
    file="$out/seed-$seed-rep-$i.json"
    "$bench" --placement_seed="$seed" --benchmark_filter="$filter" --benchmark_min_time=0.01 \
      --benchmark_format=json >"$file"
    # bench_engine writes nothing (and exits 0) when the filter matches no benchmark.
    [[ -s $file ]] || { echo "placements.sh: FILTER '$filter' matched no benchmark" >&2; exit 2; }
    files+=("$file")
  done
done
echo "== $bench, $filter: placements $seeds, fastest of $reps each ($out)"
python3 "$here/report.py" "${files[@]}" --stat min
