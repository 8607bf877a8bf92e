#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Robust follow the leader against its targets (issue "results that hold on seeds nobody tuned on"),
on fresh seeds 1001..1040, which no parameter was tuned on (CONTRIBUTING.md, "Tuning discipline").

Targets, fig2_follow_leader (10 x 10 room, circle course, 1,500 rounds):
  n = 24, sigma 0: success >= 0.9;  n = 24, sigma 0.02: >= 0.8;  n = 48, sigma 0: >= 0.5;
  n = 8: sigma50 >= 0.12 over the noise grid 0..0.2;
  n = 48: transitive / direct robot-robot contacts per robot-round <= 0.5 (sigma 0 and 0.02 pooled).
Usage: follow_leader_targets.py BRISTLE OUT_DIR [SEEDS [SWEEP_ARGS...]]; exit 1 when a target is missed.
SWEEP_ARGS go to every sweep, e.g. --set behavior.params.track=false to see the targets fail.
"""
import csv
import shutil
import subprocess
import sys
from pathlib import Path


EXTRA = []


def sweep(bristle, out, *args):
    if out.exists():
        shutil.rmtree(out)
    command = [bristle, "sweep", "fig2_follow_leader", "--quiet", "--no-plots", "--out", str(out), *args, *EXTRA]
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    with open(out / "table.csv", newline="") as table:
        return list(csv.DictReader(table))


def main():
    bristle, out = sys.argv[1], Path(sys.argv[2])
    seeds = sys.argv[3] if len(sys.argv) > 3 else "1001..1040"
    EXTRA.extend(sys.argv[4:])
    out.mkdir(parents=True, exist_ok=True)
    misses = []

    def check(label, value, target, text, at_most=False):
        ok = value <= target if at_most else value >= target
        print(f"{'ok  ' if ok else 'MISS'} {label}: {text}")
        if not ok:
            misses.append(label)

    crowd24 = sweep(bristle, out / "n24", "--robots", "24", "--noise", "0,0.02", "--seeds", seeds)
    for row, target in zip(crowd24, (0.9, 0.8)):
        check(f"n = 24, sigma {row['noise']}", float(row["rate"]), target,
              f"{row['successes']}/{row['runs']} = {float(row['rate']):.3f} (target >= {target})")

    crowd48 = sweep(bristle, out / "n48", "--robots", "48", "--noise", "0,0.02", "--seeds", seeds,
                    "--set", "behavior.params.max_hops=0,1")
    rule = "behavior.params.max_hops"
    for row in crowd48:
        if row[rule] == "0" and row["noise"] == "0":
            check("n = 48, sigma 0", float(row["rate"]), 0.5,
                  f"{row['successes']}/{row['runs']} = {float(row['rate']):.3f} (target >= 0.5)")
    contacts = {hops: sum(float(r["rr_contacts_per_robot_round"]) for r in crowd48 if r[rule] == hops)
                for hops in ("0", "1")}
    ratio = contacts["0"] / contacts["1"]
    check("n = 48 transitive / direct contacts", ratio, 0.5, f"{ratio:.3f} (target <= 0.5)", at_most=True)

    sweep(bristle, out / "n8", "--noise", "0,0.05,0.1,0.15,0.2", "--seeds", seeds)
    with open(out / "n8" / "sigma50.csv", newline="") as table:
        fit = next(csv.DictReader(table))
    above = fit["note"] == "above range"
    sigma50 = 0.2 if above else float(fit["sigma50"] or "nan")
    check("n = 8 sigma50", sigma50, 0.12,
          ("> 0.2 (at least 50% everywhere tested)" if above else f"{sigma50:.3f}") + " (target >= 0.12)")

    if misses:
        print(f"{len(misses)} target(s) missed on seeds {seeds}: " + ", ".join(misses))
        return 1
    print(f"every target met on seeds {seeds}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
