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

Several files are merged: repetitions split over runs (compare.sh, placements.sh). Files from
bench_engine runs with different --placement_seed values (the JSON context's placement_seed) are
reported per placement instead: every cell's ratio and every series' slope is taken on each
placement alone (from its own fastest or median repetition), over the cells every placement
has, then given as the median over the placements with their range. At n = 10,000 Box2D's round
moves by up to a third between placements, so a figure from one placement holds for that
placement only.
"""
import argparse
import json
import math
import statistics
import sys


def read(paths):
    """The benchmarks of JSON files (repetitions of one run split over files) and the files, by placement seed."""
    by_seed = {}
    for path in paths:
        try:
            with open(path, encoding="utf-8") as handle:
                data = json.load(handle)
        except (OSError, json.JSONDecodeError) as error:
            sys.exit(f"report.py: cannot read {path}: {error}")
        context = data.get("context", {}) if isinstance(data, dict) else None
        if not isinstance(data, dict) or not isinstance(data.get("benchmarks"), list) or not isinstance(context, dict):
            sys.exit(f"report.py: {path} is not bench_engine JSON output (an object with a 'benchmarks' list)")
        seed = str(context.get("placement_seed", "1"))
        if not seed.isdigit():
            sys.exit(f"report.py: {path}: placement_seed must be a non-negative integer, got '{seed}'")
        benchmarks, files = by_seed.setdefault(seed, ([], []))
        benchmarks.extend(data["benchmarks"])
        files.append(path)
    return by_seed


def load(benchmarks, files, stat="median"):
    """CPU seconds per round by (side, behavior, sensing, n): the median or fastest repetition."""
    singles = {}
    medians = {}
    for bench in benchmarks:
        if bench.get("error_occurred"):
            sys.exit(f"report.py: {bench['name']} failed: {bench.get('error_message', '')}")
        kind = bench.get("aggregate_name", "")
        if kind not in ("", "median"):
            continue
        # run_name: Full/<behavior>/<sensing>/<n> (without the aggregate suffix).
        parts = bench.get("run_name", bench["name"]).split("/")
        if len(parts) != 4:
            continue
        key = (parts[0], parts[1], parts[2], int(parts[3]))
        # Google Benchmark divides rate counters by the CPU time.
        cpu_per_round = 1.0 / bench["rounds_per_s"]
        (singles if kind == "" else medians).setdefault(key, []).append(cpu_per_round)
    if stat == "min":
        if not singles:
            sys.exit(f"report.py: {', '.join(files)} has no single repetitions; run bench_engine without "
                     "--benchmark_report_aggregates_only for --stat min")
        return {key: min(values) for key, values in singles.items()}
    # Google Benchmark's own median where the file has one, else the median of the repetitions.
    runs = {key: statistics.median(values) for key, values in singles.items()}
    runs.update({key: statistics.median(values) for key, values in medians.items()})
    return runs


def slope(points):
    xs = [math.log(n) for n, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    den = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / den if den > 0 else float("nan")


def series_slopes(runs, behavior, sensing, side):
    """(label, slope) of one series: from n = 100 up, and from 1,000 up when that is a subset."""
    # From n = 100 up: the paper's sizes run in a fixed 10 x 10 room, not at the series' density.
    points = sorted((n, t) for (k, b, s, n), t in runs.items() if (k, b, s) == (side, behavior, sensing) and n >= 100)
    if len(points) < 2:
        return []
    result = [(f"{points[0][0]:,} .. {points[-1][0]:,}", slope(points))]
    upper = [(n, t) for n, t in points if n >= 1000]
    if 2 <= len(upper) < len(points):
        result.append((f"{upper[0][0]:,} .. {upper[-1][0]:,}", slope(upper)))
    return result


def report_one(runs):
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
            for sizes, value in series_slopes(runs, behavior, sensing, side):
                print(f"| {side} {behavior} {sensing} | {sizes} | {value:.2f} |")


def report_placements(per_seed):
    """Each cell's ratio and each series' slope on every placement, as the median and the range."""
    seeds = sorted(per_seed, key=int)
    # Only cells every placement has, so each median and each slope is over the same points.
    common = set.intersection(*(set(runs) for runs in per_seed.values()))
    left_out = sorted(set.union(*(set(runs) for runs in per_seed.values())) - common)
    for side, behavior, sensing, n in left_out:
        print(f"report.py: left out {side}/{behavior}/{sensing}/{n}: not on every placement", file=sys.stderr)
    per_seed = {seed: {key: t for key, t in runs.items() if key in common} for seed, runs in per_seed.items()}
    keys = sorted({(b, s, n) for (k, b, s, n) in common if ("Full", b, s, n) in common and ("Physics", b, s, n) in common})
    if not keys:
        sys.exit(f"report.py: no Full and Physics pair is on every placement (seeds {', '.join(seeds)})")
    print(f"Placements (seeds): {', '.join(seeds)}; per cell the median over them [lowest, highest].")
    print()
    print("| behavior | sensing | n | physics (ms/round), median [range] | ratio full / physics, median [range] |")
    print("|---|---|---|---|---|")
    for behavior, sensing, n in keys:
        physics = [per_seed[seed][("Physics", behavior, sensing, n)] * 1e3 for seed in seeds]
        ratios = [per_seed[seed][("Full", behavior, sensing, n)] / per_seed[seed][("Physics", behavior, sensing, n)]
                  for seed in seeds]
        print(f"| {behavior} | {sensing} | {n:,} | {statistics.median(physics):.3f} [{min(physics):.3f}, "
              f"{max(physics):.3f}] | {statistics.median(ratios):.3f} [{min(ratios):.3f}, {max(ratios):.3f}] |")
    print()
    print("| series | sizes | slope, median [range] | per placement |")
    print("|---|---|---|---|")
    for behavior, sensing in sorted({(b, s) for (b, s, _) in keys}):
        for side in ("Full", "Physics"):
            by_sizes = {}
            for seed in seeds:
                for sizes, value in series_slopes(per_seed[seed], behavior, sensing, side):
                    by_sizes.setdefault(sizes, []).append(value)
            for sizes, values in by_sizes.items():
                listed = ", ".join(f"{v:.3f}" for v in values)
                print(f"| {side} {behavior} {sensing} | {sizes} | {statistics.median(values):.3f} "
                      f"[{min(values):.3f}, {max(values):.3f}] | {listed} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("files", nargs="+", metavar="BENCH_ENGINE_JSON",
                        help="bench_engine JSON output; several files are merged (repetitions), and "
                             "files of several --placement_seed values are reported per placement")
    parser.add_argument("--stat", choices=("median", "min"), default="median",
                        help="the repetitions' median (default) or fastest")
    args = parser.parse_args()
    by_seed = read(args.files)
    per_seed = {seed: load(benchmarks, files, args.stat) for seed, (benchmarks, files) in by_seed.items()}
    if len(per_seed) == 1:
        report_one(next(iter(per_seed.values())))
    else:
        report_placements(per_seed)


if __name__ == "__main__":
    main()
