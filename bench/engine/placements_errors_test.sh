#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Bad arguments to placements.sh and to bench_engine's --placement_seed: each exits 2 with its reason.
#   placements_errors_test.sh PLACEMENTS_SH BENCH_ENGINE
set -uo pipefail
script=$1
bench=$2
failures=0
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# expect STATUS TEXT COMMAND...: the command exits STATUS and says TEXT
expect() {
  local status=$1 text=$2
  shift 2
  local out rc
  out=$("$@" 2>&1)
  rc=$?
  if [[ $rc -ne $status || $out != *"$text"* ]]; then
    echo "FAIL: $* exited $rc, want $status with '$text'; said: $out"
    failures=$((failures + 1))
  fi
}
expect 2 "SEEDS must be a comma-separated list of non-negative integers, got '1,x'" bash "$script" "$bench" x 1,x
expect 2 "SEEDS has seed 2 more than once" bash "$script" "$bench" x 2,1,2
expect 2 "REPETITIONS must be a positive integer, got '0'" bash "$script" "$bench" x 1 0
expect 2 "/nonexistent/bench_engine is not an executable bench_engine" bash "$script" /nonexistent/bench_engine x
expect 2 "FILTER 'no-such-benchmark' matched no benchmark" bash "$script" "$bench" no-such-benchmark 1 1 "$work"
for bad in 1x -1 "" 18446744073709551616; do
  expect 2 "--placement_seed must be an integer from 0 to 18446744073709551615, got '$bad'" \
    "$bench" --placement_seed="$bad" --benchmark_list_tests=true
done
expect 2 "--placement_seed is given more than once" "$bench" --placement_seed=1 --placement_seed=2 --benchmark_list_tests=true
[[ $failures -eq 0 ]] && echo "all placement errors reported"
exit $((failures > 0))
