#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Tables from a bench_engine JSON file: full round against physics alone, and scaling slopes.

    bench_engine --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
        --benchmark_out=engine.json --benchmark_out_format=json
    python3 bench/engine/report.py engine.json

Uses the median of the repetitions (or the single run when there are none); with
`--stat min`, the fastest repetition instead (the file must then hold every repetition: run
without --benchmark_report_aggregates_only). On a shared machine noise only ever adds time, so
the minimum is the steadier estimate of the undisturbed cost. The ratio is
Full/<behavior>/<sensing>/<n> over Physics/<behavior>/<sensing>/<n> in CPU time per round,
both from the same file, i.e. the same binary and run; "ns / pair above physics" is
(full - physics) / (n (n - 1)), the engine's cost per (robot, other robot) pair per round
(all-pairs rows). Slopes are least-squares fits of log(CPU time per round) against log(n).
"""
import json
import math
import sys


def load(path, stat="median"):
    try:
        with open(path, encoding="utf-8") as handle:
            data = json.load(handle)
    except (OSError, json.JSONDecodeError) as error:
        sys.exit(f"report.py: cannot read {path}: {error}")
    runs = {}
    fastest = {}
    for bench in data.get("benchmarks", []):
        if bench.get("error_occurred"):
            sys.exit(f"report.py: {bench['name']} failed: {bench.get('error_message', '')}")
        kind = bench.get("aggregate_name", "")
        if kind == "" and stat == "min":
            parts = bench.get("run_name", bench["name"]).split("/")
            if len(parts) == 4:
                key = (parts[0], parts[1], parts[2], int(parts[3]))
                fastest[key] = min(fastest.get(key, math.inf), 1.0 / bench["rounds_per_s"])
            continue
        if kind not in ("", "median"):
            continue
        # run_name: Full/<behavior>/<sensing>/<n> (without the aggregate suffix).
        parts = bench.get("run_name", bench["name"]).split("/")
        if len(parts) != 4:
            continue
        side, behavior, sensing, n = parts
        # Google Benchmark divides rate counters by the CPU time.
        cpu_per_round = 1.0 / bench["rounds_per_s"]
        if kind == "median" or (side, behavior, sensing, int(n)) not in runs:
            runs[(side, behavior, sensing, int(n))] = cpu_per_round
    if stat == "min":
        if not fastest:
            sys.exit(f"report.py: {path} has no single repetitions; run bench_engine without "
                     "--benchmark_report_aggregates_only for --stat min")
        return fastest
    return runs


def slope(points):
    xs = [math.log(n) for n, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    den = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / den if den > 0 else float("nan")


def main():
    args = sys.argv[1:]
    stat = "median"
    if len(args) == 3 and args[1] == "--stat" and args[2] in ("median", "min"):
        stat = args[2]
        args = args[:1]
    if len(args) != 1:
        sys.exit("usage: report.py BENCH_ENGINE_JSON [--stat median|min]")
    runs = load(args[0], stat)
    keys = sorted({(b, s, n) for (_, b, s, n) in runs})
    print("| behavior | sensing | n | full (ms/round) | physics (ms/round) | full rounds/s | full robot-rounds/s "
          "| ratio full / physics | ns / pair above physics |")
    print("|---|---|---|---|---|---|---|---|---|")
    for behavior, sensing, n in keys:
        full = runs.get(("Full", behavior, sensing, n))
        physics = runs.get(("Physics", behavior, sensing, n))
        if full is None or physics is None:
            continue
        per_pair = f"{(full - physics) / (n * (n - 1)) * 1e9:.2f}" if sensing.startswith("allpairs") and n > 1 else ""
        print(f"| {behavior} | {sensing} | {n:,} | {full * 1e3:.3f} | {physics * 1e3:.3f} | {1.0 / full:.1f} | "
              f"{n / full / 1e3:.1f}k | {full / physics:.2f} | {per_pair} |")
    print()
    print("| series | sizes | slope |")
    print("|---|---|---|")
    for behavior, sensing in sorted({(b, s) for (b, s, _) in keys}):
        for side in ("Full", "Physics"):
            # From n = 100 up: the paper's sizes run in a fixed 10 x 10 room, not at the series' density.
            points = sorted((n, t) for (k, b, s, n), t in runs.items()
                            if (k, b, s) == (side, behavior, sensing) and n >= 100)
            if len(points) < 2:
                continue
            print(f"| {side} {behavior} {sensing} | {points[0][0]:,} .. {points[-1][0]:,} | {slope(points):.2f} |")
            upper = [(n, t) for n, t in points if n >= 1000]
            if len(upper) >= 2 and len(upper) < len(points):
                print(f"| {side} {behavior} {sensing} | {upper[0][0]:,} .. {upper[-1][0]:,} | {slope(upper):.2f} |")


if __name__ == "__main__":
    main()
