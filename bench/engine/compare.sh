#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Before/after of a hot-path change in one run: two bench_engine binaries (built from the code
# before and after), the same filter, repetitions interleaved (before, after, before, ...) so the
# machine's drift hits both alike; then report.py of each on the fastest repetition.
#   bench/engine/compare.sh BEFORE_BENCH AFTER_BENCH FILTER [REPETITIONS] [OUT_DIR]
# REPETITIONS defaults to 3, OUT_DIR to a new temporary folder (the merged JSON is kept there).
set -euo pipefail
[[ $# -ge 3 && $# -le 5 ]] || { echo "usage: compare.sh BEFORE_BENCH AFTER_BENCH FILTER [REPETITIONS] [OUT_DIR]" >&2; exit 2; }
before=$1
after=$2
filter=$3
reps=${4:-3}
[[ $reps =~ ^[1-9][0-9]*$ ]] || { echo "compare.sh: REPETITIONS must be a positive integer, got '$reps'" >&2; exit 2; }
for bench in "$before" "$after"; do
  [[ -f $bench && -x $bench ]] || { echo "compare.sh: $bench is not an executable bench_engine" >&2; exit 2; }
done
out=${5:-$(mktemp -d)}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mkdir -p "$out"
for ((i = 1; i <= reps; ++i)); do
  for side in before after; do
    bench=$before
    [[ $side == after ]] && bench=$after
    "$bench" --benchmark_filter="$filter" --benchmark_min_time=0.01 --benchmark_format=json >"$out/$side-$i.json"
  done
done
for side in before after; do
  python3 - "$out" "$side" "$reps" <<'PY'
import json, sys
out, side, reps = sys.argv[1], sys.argv[2], int(sys.argv[3])
merged = {"benchmarks": []}
for i in range(1, reps + 1):
    with open(f"{out}/{side}-{i}.json", encoding="utf-8") as handle:
        data = json.load(handle)
    merged.setdefault("context", data.get("context", {}))  # the first run's, with its placement_seed
    merged["benchmarks"] += data["benchmarks"]
with open(f"{out}/{side}.json", "w", encoding="utf-8") as handle:
    json.dump(merged, handle)
PY
  echo "== $side ($out/$side.json, fastest of $reps)"
  python3 "$here/report.py" "$out/$side.json" --stat min
done
