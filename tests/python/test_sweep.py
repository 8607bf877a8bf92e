# SPDX-License-Identifier: MIT
"""bristle.sweep: table.csv's rows as `bristle sweep` writes them, the command's progress bar, GIL released."""
import csv
import os
import pty
import re
import subprocess
import threading
import time

import pytest

import bristle
from conftest import BIN, cli

SCENARIO = "fig1_rendezvous_leader"
GRID = dict(noise=[0, 0.1], seeds=range(1, 4), robots=6, set={"behavior.params.variant": ["literal", "robust"]})
CLI_GRID = ("--noise", "0,0.1", "--seeds", "1..3", "--robots", "6", "--set", "behavior.params.variant=literal,robust")
BAR = re.compile(r"\r(\S+) \[[=> ]{30}\] (\d+)/(\d+) runs  [0-9.]+ runs/s  ETA")


def table_rows(path):
    with open(path, newline="") as text:
        return list(csv.DictReader(text))


def as_text(value):
    return "" if value is None else str(value)


def test_rows_are_the_cli_table(tmp_path):
    cli("sweep", SCENARIO, *CLI_GRID, "-j", 2, "--quiet", "--no-plots", "--out", tmp_path / "cli")
    rows = bristle.sweep(SCENARIO, **GRID, jobs=2, out=tmp_path / "py")
    theirs = table_rows(tmp_path / "cli" / "table.csv")
    assert len(rows) == len(theirs) == 4
    assert [list(row) for row in rows] == [list(row) for row in theirs]
    assert (tmp_path / "py" / "table.csv").read_bytes() == (tmp_path / "cli" / "table.csv").read_bytes()
    for ours, written in zip(rows, theirs):
        for key, value in written.items():
            parsed = ours[key]
            assert value == as_text(parsed) or float(value) == parsed, key
    assert {row["behavior.params.variant"] for row in rows} == {"literal", "robust"}
    assert all(row["runs"] == 3 and row["robots"] == 6 for row in rows)
    assert isinstance(rows[0]["rate"], (int, float)) and isinstance(rows[0]["noise"], (int, float))


def test_jobs_do_not_change_the_table_and_no_out_leaves_nothing(private_tmp):
    one = bristle.sweep(SCENARIO, noise=0.05, seeds="1..4", robots=5, jobs=1)
    two = bristle.sweep(SCENARIO, noise=0.05, seeds=[1, 2, 3, 4], robots=5, jobs=2)
    assert one == two and one[0]["runs"] == 4
    assert os.listdir(private_tmp) == []


def test_a_scenario_object_with_overrides_sweeps_its_own_values(tmp_path):
    text = bristle.Scenario.from_toml('behavior.name = "com_rendezvous"\nrobots = 5\nrounds = 50\n', name="tiny")
    rows = bristle.sweep(text, seeds=2, out=tmp_path / "t")
    assert rows[0]["behavior"] == "com_rendezvous" and rows[0]["robots"] == 5 and rows[0]["runs"] == 1
    assert (tmp_path / "t" / "runs.jsonl").read_text().count('"scenario":"tiny"') == 1
    loaded = bristle.load(SCENARIO, robots=4, rounds=30)
    assert bristle.sweep(loaded, seeds=1)[0]["robots"] == 4


def test_bad_sweep_input_is_a_scenario_error():
    with pytest.raises(bristle.ScenarioError, match="consecutive"):
        bristle.sweep(SCENARIO, seeds=[1, 3])
    with pytest.raises(bristle.ScenarioError, match="--seeds, --noise or --robots"):
        bristle.sweep(SCENARIO, set={"seed": [4, 5]}, seeds=1)
    with pytest.raises(bristle.ScenarioError) as caught:
        bristle.sweep(SCENARIO, noise=[-1], seeds=1)
    assert caught.value.key == "sensing.sigma"


def test_the_progress_bar_is_the_commands(capfd, tmp_path):
    bristle.sweep(SCENARIO, noise=0, seeds="1..3", robots=5, jobs=2, progress=True)
    python_bar = capfd.readouterr().err
    # The command draws its bar only on a terminal: give it one.
    leader, follower = pty.openpty()
    done = subprocess.run([BIN, "sweep", SCENARIO, "--noise", "0", "--seeds", "1..3", "--robots", "5", "-j", "2",
                           "--no-plots", "--out", str(tmp_path / "c")], stderr=follower, stdout=subprocess.DEVNULL)
    os.close(follower)
    cli_bar = b""
    while True:
        try:
            chunk = os.read(leader, 65536)
        except OSError:
            break
        if not chunk:
            break
        cli_bar += chunk
    os.close(leader)
    assert done.returncode == 0
    ours, theirs = BAR.findall(python_bar), BAR.findall(cli_bar.decode())
    assert ours and theirs
    assert ours[-1] == theirs[-1] == (SCENARIO, "3", "3")
    assert python_bar.endswith("\x1b[K\n")


def test_the_gil_is_released_while_cpp_behaviors_run():
    ticks = []
    worker = threading.Thread(target=bristle.sweep, args=(SCENARIO,),
                              kwargs=dict(noise=0, seeds="1..6", robots=12, jobs=2))
    worker.start()
    while worker.is_alive():
        ticks.append(1)  # Python code on this thread keeps running during the sweep
        time.sleep(0.002)
    worker.join()
    assert len(ticks) >= 10
