#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The hardware-budget study behind docs/budgets.md: for each paper algorithm, `bristle budget`
# at the paper's n and at 10x, instructions per controller call under callgrind (compute.sh),
# and one `bristle sweep` per constrained key at sigma 0 and a moderate sigma; then report.py
# writes the Markdown. Usage: scripts/budget/study.sh BUILD_DIR OUT_DIR [SEEDS] [REPORT]
#   SEEDS defaults to 1..5 (paired seeds in every cell); REPORT defaults to docs/budgets.md.
set -euo pipefail
build=${1:?usage: study.sh BUILD_DIR OUT_DIR [SEEDS] [REPORT]}
out=${2:?usage: study.sh BUILD_DIR OUT_DIR [SEEDS] [REPORT]}
seeds=${3:-1..5}
report=${4:-docs/budgets.md}
here=$(cd "$(dirname "$0")" && pwd)
bristle="$build/bristle"
[[ -x $bristle ]] || { echo "study.sh: $bristle not built (cmake --build $build --target bristle)" >&2; exit 2; }
mkdir -p "$out"

# scenario, paper n; the moderate sigma is the same for all (room units)
scenarios=(fig1_rendezvous_leader fig2_follow_leader fig3_circle fig4_com_rendezvous)
moderate=0.05

for s in "${scenarios[@]}"; do
  n=$("$bristle" validate "$s" | awk -F' = ' '/^robots = /{print $2; exit}')
  mkdir -p "$out/$s"
  "$bristle" budget "$s" --json > "$out/$s/budget_n.json"
  "$bristle" budget "$s" --noise "$moderate" --json > "$out/$s/budget_n_noisy.json"
  # 10x the paper's n for 200 rounds: what grows with n (readings, state, channel bytes).
  "$bristle" budget "$s" --robots $((10 * n)) --rounds 200 --json > "$out/$s/budget_10n.json"
done

"$here/compute.sh" "$build" "$out/compute.jsonl"

# One sweep per key (the first value of each list is the unconstrained one); all cells share seeds.
sweep() {  # scenario key values
  local dir="$out/$1/sweep_${2//./_}"
  "$bristle" sweep "$1" --noise "0,$moderate" --seeds "$seeds" --set "$2=$3" -j 2 --out "$dir" --quiet --no-plots
}
for s in "${scenarios[@]}"; do
  sweep "$s" sensing.bits 0,4,8
  sweep "$s" sensing.period 1,3
  sweep "$s" sensing.range 0,3
  sweep "$s" sensing.max_neighbors 0,3
done

python3 "$here/report.py" "$out" "$report" --seeds "$seeds" --moderate "$moderate"
