#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Instructions per controller call, counted by callgrind: this machine's kernel gives no
# hardware counters to perf_event_open (`perf stat -e instructions true` says <not supported>),
# so bench_budget_compute toggles callgrind's collection on around every Communicate/Decide and
# off around the sensor calls inside them. Writes one JSON line per run to OUT.
# Usage: scripts/budget/compute.sh BUILD_DIR OUT.jsonl
set -euo pipefail
build=${1:?usage: compute.sh BUILD_DIR OUT.jsonl}
out=${2:?usage: compute.sh BUILD_DIR OUT.jsonl}
bench="$build/bench/budget/bench_budget_compute"
[[ -x $bench ]] || { echo "compute.sh: $bench not built (configure with -DBRISTLE_BUILD_BENCH=ON)" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "compute.sh: valgrind is not installed" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
: > "$tmp/out.jsonl"
# scenario, paper n, rounds at n, rounds at 10n (callgrind is ~50x slower; 10n runs are kept short)
while read -r s n rounds rounds10; do
  for robots in "$n" $((10 * n)); do
    r=$rounds; [[ $robots == "$n" ]] || r=$rounds10
    valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$tmp/cg" \
      "$bench" "$s" "robots=$robots" "rounds=$r" > "$tmp/line.json" 2> "$tmp/valgrind.log"
    total=$(awk '/^totals:/{print $2}' "$tmp/cg")
    python3 - "$tmp/line.json" "$total" >> "$tmp/out.jsonl" <<'PY'
import json, sys
line = json.load(open(sys.argv[1]))
line["counter"] = "callgrind"
line["instructions"] = int(sys.argv[2])
line["instructions_per_robot_round"] = int(sys.argv[2]) / max(line["robot_rounds"], 1)
print(json.dumps(line))
PY
  done
done <<'LIST'
fig1_rendezvous_leader 15 300 60
fig2_follow_leader 8 300 60
fig3_circle 15 600 60
fig4_com_rendezvous 20 150 40
LIST
mv "$tmp/out.jsonl" "$out"
