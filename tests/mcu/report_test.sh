#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# ctest `mcu.report` (label mcu): what scripts/mcu-budget does, on 20-round recordings: cross-builds
# every replay image and the bare harness, records and replays each shipped behavior, runs
# scripts/mcu/report.py and checks mcu.json (every field docs/budgets.md lists, for all five behaviors)
# and mcu.md; then that report.py refuses a replay that did not finish. Exit 77 (skipped) when the
# toolchain or qemu is missing.  report_test.sh SOURCE_DIR RECORDER WORK_DIR
set -euo pipefail
src=$1 recorder=$2 work=$3
source "$(dirname "${BASH_SOURCE[0]}")/mcu_setup.sh"
mkdir -p "$work/out"
cmake --build "$work/build" >/dev/null
for pair in fig1_rendezvous_leader:rendezvous_leader fig2_follow_leader:follow_leader fig3_circle:circle \
            fig4_com_rendezvous:com_rendezvous contact_demo:scripted; do
  scenario=${pair%%:*} behavior=${pair##*:}
  "$recorder" "$scenario" "$work/out/$behavior.rec" --rounds 20 > "$work/out/$behavior.rec.json"
  bash "$src/scripts/mcu/replay.sh" "$work/build/mcu/mcu_$behavior.elf" "$work/out/$behavior.rec" "$work/out/$behavior.out"
done
python3 "$src/scripts/mcu/report.py" "$work/out" "$work/build"
python3 - "$work/out" <<'PY'
import json, os, sys
out = sys.argv[1]
doc = json.load(open(os.path.join(out, "mcu.json")))
for key in ("machine", "compiler", "counting", "harness_flash_bytes", "harness_static_ram_bytes", "behaviors"):
    assert key in doc, f"mcu.json has no {key}"
fields = ("behavior", "algorithm", "scenario", "robots", "flash_bytes", "behavior_flash_bytes", "harness_flash_bytes",
          "static_ram_bytes", "heap_peak_bytes", "heap_state_bytes", "heap_setup_peak_bytes", "stack_peak_bytes",
          "ram_per_robot_bytes", "communicate_instructions_median", "communicate_instructions_max",
          "decide_instructions_median", "decide_instructions_max", "replay_rounds", "replay_robot_rounds",
          "replay_identical", "mismatches", "first_mismatch", "notes")
names = [entry["behavior"] for entry in doc["behaviors"]]
assert names == ["rendezvous_leader", "follow_leader", "circle", "com_rendezvous", "scripted"], names
for entry in doc["behaviors"]:
    missing = [f for f in fields if f not in entry]
    assert not missing, f"{entry['behavior']}: no {missing}"
    assert entry["replay_identical"] and entry["mismatches"] == 0, entry
    assert entry["replay_rounds"] == 20 and entry["replay_robot_rounds"] == 20 * entry["robots"], entry
    assert 0 < entry["behavior_flash_bytes"] < entry["flash_bytes"], entry
    assert entry["ram_per_robot_bytes"] == entry["static_ram_bytes"] + entry["heap_peak_bytes"] + entry["stack_peak_bytes"]
    assert 0 < entry["decide_instructions_median"] <= entry["decide_instructions_max"], entry
table = open(os.path.join(out, "mcu.md")).read()
for name in names:
    assert name in table, f"mcu.md does not name {name}"
print("mcu report: mcu.json has every field for the five behaviors, all replays identical")
PY
# A replay that did not finish (no summary line) is an error, not a report.
grep -v '^summary' "$work/out/circle.out" > "$work/out/circle.cut" && mv "$work/out/circle.cut" "$work/out/circle.out"
status=0
python3 "$src/scripts/mcu/report.py" "$work/out" "$work/build" 2> "$work/err.txt" || status=$?
[[ $status -eq 2 ]] || { echo "FAIL: report.py on an unfinished replay exited $status, want 2"; exit 1; }
grep -q 'circle.out: no summary line' "$work/err.txt" || { echo "FAIL: message: $(cat "$work/err.txt")"; exit 1; }
echo "mcu report: an unfinished replay is refused with exit 2"
