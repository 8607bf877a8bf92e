#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Cost of Python in Bristle (docs/performance.md, "Python module"):

1. A controller written in Python at n = 20: rounds per second for a controller that only decides, one that
   reads every neighbour's distance and the inbox and broadcasts 8 bytes (a typical prototype), and the C++
   scripted behavior under the same scenario for reference.
2. The binding's overhead for a C++ behavior: bristle.run(...) against the `bristle run` process, for the
   same scenario and seed, with the trace and contacts (what bristle.run records by default) and without.

Repetitions are interleaved and the fastest and the median are reported (noise on a shared machine only adds time).
Usage: PYTHONPATH=build/release/python /usr/bin/python3 bench/python/bench_python.py [--repeat 5] [--bin build/release/bristle]
"""
import argparse
import os
import statistics
import struct
import subprocess
import tempfile
import time

import bristle

SCRIPTED_20 = 'behavior.name = "scripted"\nrobots = 20\nrounds = {rounds}\nbehavior.params.turn_deg = 2\n'


class Decides(bristle.Controller):
    """Only decides: the fixed cost of calling Python twice per robot and round."""

    def decide(self, p):
        return bristle.Decision(0.05, 0.02, "searching")


class Senses(bristle.Controller):
    """Reads every neighbour's distance and the inbox, broadcasts its nearest distance (8 bytes)."""

    def __init__(self, uid, limits, params):
        super().__init__(uid, limits, params)
        self.nearest = None

    def communicate(self, p):
        return struct.pack("<d", self.nearest) if self.nearest is not None else None

    def decide(self, p):
        readings = [d for d in (p.distance(uid) for uid in p.neighbors()) if d is not None]
        self.nearest = min(readings) if readings else None
        heard = [struct.unpack("<d", payload)[0] for _, payload in p.inbox]
        closest = min(heard) if heard else 10.0
        return bristle.Decision(0.05, 0.02 if self.nearest is not None and self.nearest < closest else -0.02)


def timed(call):
    start = time.perf_counter()
    call()
    return time.perf_counter() - start


def interleaved(cases, repeat):
    times = {name: [] for name in cases}
    for _ in range(repeat):
        for name, call in cases.items():
            times[name].append(timed(call))
    return times


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--rounds", type=int, default=1000, help="rounds of the n = 20 controller runs")
    parser.add_argument("--bin", default=os.path.join("build", "release", "bristle"))
    parser.add_argument("--scenario", default="fig1_rendezvous_leader", help="C++ behavior for the overhead (seed 1)")
    args = parser.parse_args()

    scenario = bristle.Scenario.from_toml(SCRIPTED_20.format(rounds=args.rounds), name="bench_python_20")
    controllers = {
        "C++ scripted": lambda: bristle.run(scenario, trace=False, contacts=False),
        "Python, decide only": lambda: bristle.run(scenario, controller=Decides, trace=False, contacts=False),
        "Python, senses + radio": lambda: bristle.run(scenario, controller=Senses, trace=False, contacts=False),
    }
    times = interleaved(controllers, args.repeat)
    print(f"## Python controllers, n = 20, {args.rounds} rounds (scripted scenario, no trace), {args.repeat} repetitions\n")
    print("| controller | rounds/s (fastest) | rounds/s (median) | us per robot-round (fastest) |")
    print("|---|---|---|---|")
    for name, values in times.items():
        best, median = min(values), statistics.median(values)
        print(f"| {name} | {args.rounds / best:,.0f} | {args.rounds / median:,.0f} | {best / (20 * args.rounds) * 1e6:.2f} |")

    with tempfile.TemporaryDirectory(prefix="bench-python-") as scratch:
        rounds = bristle.run(args.scenario, trace=False, contacts=False).summary["rounds"]
        out = os.path.join(scratch, "cli")
        command = [args.bin, "run", args.scenario, "--quiet", "--out", out]
        cases = {
            "CLI, --trace --contacts": lambda: subprocess.run(command + ["--trace", "--contacts"], check=True,
                                                              stdout=subprocess.DEVNULL),
            "Python, trace and contacts": lambda: bristle.run(args.scenario),
            "CLI, summary only": lambda: subprocess.run(command, check=True, stdout=subprocess.DEVNULL),
            "Python, trace=False, contacts=False": lambda: bristle.run(args.scenario, trace=False, contacts=False),
            "CLI process start (bristle --version)": lambda: subprocess.run([args.bin, "--version"], check=True,
                                                                           stdout=subprocess.DEVNULL),
        }
        times = interleaved(cases, args.repeat)
    print(f"\n## C++ behavior from Python against the CLI: {args.scenario} (seed 1, {rounds} rounds), "
          f"{args.repeat} repetitions\n")
    start = min(times["CLI process start (bristle --version)"])
    print("| how | seconds (fastest) | seconds (median) | / CLI (fastest) | / CLI less its process start (fastest) |")
    print("|---|---|---|---|---|")
    names = list(cases)[:4]
    for i, name in enumerate(names):
        reference = min(times[names[i - i % 2]])
        print(f"| {name} | {min(times[name]):.3f} | {statistics.median(times[name]):.3f} | "
              f"{min(times[name]) / reference:.3f} | "
              f"{min(times[name]) / (reference - start) if i % 2 else 1:.3f} |")
    print(f"| CLI process start (bristle --version) | {start:.3f} | "
          f"{statistics.median(times['CLI process start (bristle --version)']):.3f} | | |")


if __name__ == "__main__":
    main()
