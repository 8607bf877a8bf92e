# SPDX-License-Identifier: MIT
# Sourced by the mcu ctest scripts (replay_test.sh, report_test.sh) after `src` and `work` are set:
# exits 77 (skipped) when the cross toolchain or qemu is missing, empties $work and configures the
# cross build in $work/build (MinSizeRel, the Cortex-M0+ toolchain file, ccache when present).
for tool in arm-none-eabi-g++ arm-none-eabi-size qemu-system-arm; do
  if ! command -v "$tool" >/dev/null; then
    echo "SKIPPED: $tool not found (bash scripts/setup mcu installs scripts/packages-mcu.txt)"
    exit 77
  fi
done
rm -rf "$work" && mkdir -p "$work"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S "$src" -B "$work/build" -G Ninja "${launcher[@]}" -DCMAKE_TOOLCHAIN_FILE="$src/cmake/toolchains/arm-none-eabi-cortex-m0plus.cmake" \
  -DCMAKE_BUILD_TYPE=MinSizeRel -DBRISTLE_MCU=ON -DBRISTLE_WARNINGS_AS_ERRORS=ON >/dev/null
