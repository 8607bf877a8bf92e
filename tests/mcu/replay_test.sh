#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# ctest `mcu.replay` (label mcu): cross-builds the follow_leader replay image with the mcu toolchain,
# records 60 rounds of fig2_follow_leader on the host, replays them in qemu-system-arm and requires
# every message, command and status to match, and the counts to be there. Exit 77 (skipped) when the
# toolchain or qemu is missing.  replay_test.sh SOURCE_DIR RECORDER WORK_DIR
set -euo pipefail
src=$1 recorder=$2 work=$3
source "$(dirname "${BASH_SOURCE[0]}")/mcu_setup.sh"
cmake --build "$work/build" --target mcu_follow_leader >/dev/null
"$recorder" fig2_follow_leader "$work/short.rec" --rounds 60 >/dev/null
status=0
bash "$src/scripts/mcu/replay.sh" "$work/build/mcu/mcu_follow_leader.elf" "$work/short.rec" "$work/short.out" || status=$?
cat "$work/short.out" | grep -v '^call' || true
[[ $status -eq 0 ]] || { echo "FAIL: replay exit $status"; exit 1; }
grep -q '^summary robots 8 rounds 60 mismatches 0 ' "$work/short.out" || { echo "FAIL: summary"; exit 1; }
calls=$(grep -c '^call ' "$work/short.out")
[[ $calls -eq 480 ]] || { echo "FAIL: $calls call lines, want 8 x 60"; exit 1; }
# Every Decide does some work (the leader's course, a follower's search): no zero counts.
if grep -q '^call [0-9]* [0-9]* [0-9]* 0$' "$work/short.out"; then echo "FAIL: a Decide counted 0 instructions"; exit 1; fi
# A corrupted expectation must be found: flip the last byte (robot 8's last status) and replay again.
python3 - "$work/short.rec" <<'PY'
import sys
data = bytearray(open(sys.argv[1], "rb").read())
data[-1] ^= 0x01
open(sys.argv[1], "wb").write(data)
PY
status=0
bash "$src/scripts/mcu/replay.sh" "$work/build/mcu/mcu_follow_leader.elf" "$work/short.rec" "$work/bad.out" || status=$?
[[ $status -eq 1 ]] || { echo "FAIL: a corrupted status was not reported (exit $status)"; exit 1; }
grep -q '^mismatch 8 60 status ' "$work/bad.out" || { echo "FAIL: no mismatch line for robot 8 round 60"; exit 1; }
echo "mcu replay: 8 robots x 60 rounds identical; a flipped status is reported"
