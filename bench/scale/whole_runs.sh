#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Target 3 of issue 18: whole `bristle run`s of 10,000 robots at density 1.0 (room 100, sensing
# and radio range 1.0), scripted (turn_deg = 4) and com_rendezvous, under a list of physics
# settings. The figure per round is a 25-round run less a 5-round run of the same scenario (so
# building and placing are taken off), wall clock by /usr/bin/time, the fastest of REPS pairs.
#
#   bench/scale/whole_runs.sh [BRISTLE] [REPS] [ROBOTS] [ROOM]
#
# Prints one row per (behavior, setting): ms per round (wall and CPU) and rounds per second.
set -euo pipefail
bristle=${1:-build/release/bristle}
reps=${2:-3}
robots=${3:-10000}
room=${4:-100}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/scripted.toml" <<TOML
name = "scripted_scale"
robots = $robots
seed = 1
[room]
size = $room
[sensing]
range = 1.0
[radio]
range = 1.0
[behavior]
name = "scripted"
[behavior.params]
turn_deg = 4
TOML
settings=(
  "default|"
  "threads=2|--set threads=2"
  "regions=2, threads=2|--set physics.regions=2 --set threads=2"
  "regions=8, threads=2|--set physics.regions=8 --set threads=2"
  "lazy+adaptive, threads=2|--set physics.lazy_joints=true --set physics.adaptive_substeps=true --set threads=2"
  "regions=8 + lazy+adaptive, threads=2|--set physics.regions=8 --set physics.lazy_joints=true --set physics.adaptive_substeps=true --set threads=2"
)
# seconds (wall, cpu) of one run of `rounds` rounds
measure() {
  local scenario=$1 rounds=$2 extra=$3
  # shellcheck disable=SC2086  # extra is a list of options
  /usr/bin/time -f "%e %U %S" -o "$work/time" "$bristle" run "$scenario" --quiet --rounds "$rounds" \
    --out "$work/out" $extra >/dev/null 2>&1 || { echo "bristle run $scenario $extra failed" >&2; exit 1; }
  awk '{printf "%s %s\n", $1, $2 + $3}' "$work/time"
}
printf '%-20s %-50s %12s %12s %10s\n' behavior setting "wall ms/rd" "cpu ms/rd" "rounds/s"
for behavior in scripted com_rendezvous; do
  if [[ $behavior == scripted ]]; then
    base=("$work/scripted.toml")
  else
    base=(fig4_com_rendezvous --robots "$robots" --set room.size="$room" --set sensing.range=1 --set radio.range=1)
  fi
  for entry in "${settings[@]}"; do
    label=${entry%%|*}
    extra=${entry#*|}
    best_wall="" best_cpu=""
    for ((rep = 0; rep < reps; ++rep)); do
      read -r long_wall long_cpu < <(measure "${base[0]}" 25 "${base[*]:1} $extra")
      read -r short_wall short_cpu < <(measure "${base[0]}" 5 "${base[*]:1} $extra")
      wall=$(awk -v a="$long_wall" -v b="$short_wall" 'BEGIN { printf "%.1f", (a - b) / 20 * 1000 }')
      cpu=$(awk -v a="$long_cpu" -v b="$short_cpu" 'BEGIN { printf "%.1f", (a - b) / 20 * 1000 }')
      if [[ -z $best_wall ]] || awk -v a="$wall" -v b="$best_wall" 'BEGIN { exit !(a < b) }'; then
        best_wall=$wall best_cpu=$cpu
      fi
    done
    rate=$(awk -v w="$best_wall" 'BEGIN { printf "%.1f", 1000 / w }')
    printf '%-20s %-50s %12s %12s %10s\n' "$behavior" "$label" "$best_wall" "$best_cpu" "$rate"
  done
done
