#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs one replay image in QEMU: scripts/mcu/replay.sh IMAGE.elf RECORDING OUT
# Machine: `microbit` (nRF51822, Cortex-M0, ARMv6-M) with its SRAM enlarged to 256 KB; -icount
# shift=8 makes every instruction 256 ns of virtual time, which the firmware reads from TIMER0.
set -euo pipefail
image=${1:?usage: replay.sh IMAGE.elf RECORDING OUT}
recording=${2:?usage: replay.sh IMAGE.elf RECORDING OUT}
out=${3:?usage: replay.sh IMAGE.elf RECORDING OUT}
[[ $recording != *[\ ,]* && $out != *[\ ,]* ]] || { echo "replay.sh: paths may not contain spaces or commas" >&2; exit 2; }
exec timeout 900 qemu-system-arm -machine microbit -global nrf51-soc.sram-size=262144 -nographic -monitor none \
  -serial none -icount shift=8 \
  -semihosting-config "enable=on,target=native,arg=replay,arg=$recording,arg=$out" -kernel "$image"
