#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Sweep throughput for docs/performance.md: runs per second of `bristle sweep` with -j 1 and
# -j 2 on one grid, and the wall time of the paper grid (4 behaviors x 8 noise levels x
# 50 seeds at the paper's n) on 2 workers.
#   bench/sweep.sh [path/to/bristle] [scratch dir]
# Prints one line per measurement; every sweep writes into a fresh folder (no resume).
set -euo pipefail
BRISTLE=${1:-build/release/bristle}
SCRATCH=${2:-$(mktemp -d)}
NOISE=0,0.01,0.02,0.05,0.1,0.15,0.2,0.3

now() { date +%s.%N; }
sweep() {  # label jobs scenario seeds noise; prints a line and leaves the wall time in $WALL
  local out="$SCRATCH/$1-j$2"
  rm -rf "$out"
  local t0 t1 runs
  t0=$(now)
  "$BRISTLE" sweep "$3" --noise "$5" --seeds "$4" -j "$2" --out "$out" --quiet --no-plots >/dev/null
  t1=$(now)
  runs=$(wc -l <"$out/runs.jsonl")
  WALL=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.4f", b - a }')
  awk -v l="$1" -v j="$2" -v r="$runs" -v w="$WALL" \
    'BEGIN { printf "%-28s -j %s  runs %5d  wall %7.2f s  %6.2f runs/s\n", l, j, r, w, r / w }'
}
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

echo "# machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
# Scaling grid: the same 40 runs of fig4 (D, n = 20) with one and with two workers, 5 times
# alternating (one pair takes 3 s, so one disturbance on a shared machine moves a single
# ratio by 10%); the ratio is of the median wall times.
one=() two=()
for _ in 1 2 3 4 5; do
  sweep scaling_fig4 1 fig4_com_rendezvous 1..10 0,0.05,0.1,0.2
  one+=("$WALL")
  sweep scaling_fig4 2 fig4_com_rendezvous 1..10 0,0.05,0.1,0.2
  two+=("$WALL")
done
awk -v a="$(median "${one[@]}")" -v b="$(median "${two[@]}")" \
  'BEGIN { printf "scaling_fig4 median wall: -j 1 %.2f s, -j 2 %.2f s, ratio %.2f\n", a, b, a / b }'
# Paper grid: 4 x 8 x 50 = 1,600 runs on two workers.
t0=$(now)
for scenario in fig1_rendezvous_leader fig2_follow_leader fig3_circle fig4_com_rendezvous; do
  sweep "paper_$scenario" 2 "$scenario" 1..50 "$NOISE"
done
t1=$(now)
awk -v a="$t0" -v b="$t1" 'BEGIN { printf "paper grid (1600 runs, -j 2): %.1f s\n", b - a }'
echo "# load after: $(cut -d' ' -f1-3 /proc/loadavg)"
