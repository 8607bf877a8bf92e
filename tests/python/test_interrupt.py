# SPDX-License-Identifier: MIT
"""Ctrl-C stops a long sweep or run from Python cleanly: KeyboardInterrupt, finished runs kept, no partial output."""
import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import bristle

SCRIPT_SWEEP = textwrap.dedent("""
    import sys, bristle
    try:
        bristle.sweep("fig1_rendezvous_leader", noise=[0, 0.05], seeds="1..400", robots=15, jobs=2,
                      out=sys.argv[1], progress=False)
    except KeyboardInterrupt as stop:
        print("stopped:", *getattr(stop, "__notes__", []))
        sys.exit(3)
    print("finished")
""")

SCRIPT_RUN = textwrap.dedent("""
    import sys, bristle
    print("starting", flush=True)
    try:
        # A leader threshold no cluster can reach (mean distance 0.01 < one diameter): the run
        # cannot end before the signal, however fast the machine.
        bristle.run("fig4_com_rendezvous", robots=300, rounds=1000000,
                    set={"output.figure": True, "behavior.params.stop_scale": 0.0,
                         "behavior.params.stop_mean_distance": 0.01})
    except KeyboardInterrupt:
        print("stopped")
        sys.exit(3)
    print("finished")
""")


def start(script, *args, tmp):
    env = dict(os.environ, TMPDIR=str(tmp))
    return subprocess.Popen([sys.executable, "-c", script, *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)


def test_ctrl_c_stops_a_sweep_and_keeps_the_finished_runs(tmp_path):
    out = tmp_path / "sweep"
    scratch = tmp_path / "sweep-scratch"
    scratch.mkdir()
    process = start(SCRIPT_SWEEP, out, tmp=scratch)
    runs = out / "runs.jsonl"
    while process.poll() is None and (not runs.exists() or runs.read_text().count("\n") < 2):
        time.sleep(0.05)
    assert process.poll() is None, process.communicate()
    process.send_signal(signal.SIGINT)
    stdout, stderr = process.communicate(timeout=120)
    assert process.returncode == 3, stderr
    assert stdout.startswith("stopped: bristle: interrupted;") and "rerun" not in stdout
    lines = runs.read_text().splitlines()
    assert 2 <= len(lines) < 800
    records = [json.loads(line) for line in lines]  # every line whole
    table = (out / "table.csv").read_text().splitlines()
    header = table[0].split(",")
    assert sum(int(row.split(",")[header.index("runs")]) for row in table[1:]) == len(records)
    assert f"{len(records)} of 800 runs kept" in stdout
    assert os.listdir(scratch) == []


def test_ctrl_c_stops_a_run_and_leaves_no_output(tmp_path):
    scratch = tmp_path / "run-scratch"
    scratch.mkdir()
    process = start(SCRIPT_RUN, tmp=scratch)
    assert process.stdout.readline() == "starting\n"
    time.sleep(1.0)  # into the round loop (the swarm is placed in well under a second)
    process.send_signal(signal.SIGINT)
    stdout, stderr = process.communicate(timeout=60)
    assert process.returncode == 3, stderr
    assert stdout == "stopped\n"
    assert os.listdir(scratch) == []
