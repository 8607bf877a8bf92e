# SPDX-License-Identifier: MIT
"""bristle.run and Result against `bristle run`: the same trace bit for bit, the same files, the same summary."""
import csv
import json
import os

import numpy as np
import pytest

import bristle
from conftest import cli

SCENARIO = "fig1_rendezvous_leader"


def read_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    """The same run from the command line and from Python (seed 3, noise 0.05, 12 robots)."""
    out = tmp_path_factory.mktemp("cli")
    cli("run", SCENARIO, "--seed", 3, "--noise", 0.05, "--robots", 12, "--trace", "--contacts", "--quiet", "--out", out)
    result = bristle.run(SCENARIO, seed=3, noise=0.05, robots=12)
    return out, result


def test_trace_is_bit_identical_to_the_cli(pair):
    out, result = pair
    written = read_csv(out / "trace.csv")
    assert result.trace.dtype.names == ("round", "uid", "x", "y", "heading", "status")
    assert len(result.trace) == len(written) > 0
    for field in ("round", "uid", "x", "y", "heading"):
        # Bit for bit: the float64 patterns, not a tolerance.
        ours = np.ascontiguousarray(result.trace[field])
        theirs = np.ascontiguousarray(written[field].astype(ours.dtype))
        assert ours.tobytes() == theirs.tobytes(), field
    names = np.array(bristle.STATUS_NAMES)[result.trace["status"]]
    assert (names == written["status"]).all()


def test_trace_rows_are_whole_rounds_in_uid_order(pair):
    _, result = pair
    trace = result.trace
    rounds = result.summary["rounds"]
    assert trace["round"].min() == 0 and trace["round"].max() == rounds
    assert len(trace) == 12 * (rounds + 1)
    assert (trace["uid"].reshape(rounds + 1, 12) == np.arange(1, 13)).all()
    assert not trace.flags.writeable  # the recorded trace; frames are drawn from the same run


def test_summary_equals_the_cli_summary_but_for_the_clock(pair):
    out, result = pair
    theirs = json.loads((out / "summary.json").read_text())
    ours = json.loads(json.dumps(result.summary))
    assert ours.pop("wall_seconds") >= 0
    theirs.pop("wall_seconds")
    # --out is recorded as output.dir; a Python run has no folder until Result.save
    assert theirs["resolved"]["output"].pop("dir") == str(out)
    assert ours["resolved"]["output"].pop("dir") == ""
    assert ours == theirs
    assert result.success == theirs["success"] and result.success
    assert result.success_round == theirs["success_round"] == result.summary["rounds"]


def test_contacts_have_the_csv_columns_and_values(pair):
    out, result = pair
    header = (out / "contacts.csv").read_text().splitlines()[0].split(",")
    contacts = result.contacts
    assert list(contacts.dtype.names) == header
    written = read_csv(out / "contacts.csv")
    assert len(contacts) == len(written) == result.summary["contacts"]["robot_robot"] + result.summary["contacts"]["robot_wall"]
    assert (contacts["begin_round"] == written["begin_round"]).all()
    assert (contacts["a"] == written["a"]).all()
    assert (contacts["kind"] == written["kind"].astype(str)).all()
    assert ((contacts["kind"] == "wall") == np.isin(contacts["b"], ["left", "right", "bottom", "top"])).all()
    assert np.allclose(contacts["peak_impulse"], written["peak_impulse"], rtol=0, atol=0)
    with open(out / "contacts.csv", newline="") as text:
        ends = [row["end_round"] for row in csv.DictReader(text)]
    assert [str(e) if e >= 0 else "" for e in contacts["end_round"]] == ends


def test_save_writes_the_cli_files(pair, tmp_path):
    out, result = pair
    saved = result.save(tmp_path / "saved")
    assert sorted(os.listdir(saved)) == ["contacts.csv", "contacts.png", "robots.csv", "summary.json", "trace.csv"]
    for name in ("trace.csv", "contacts.csv"):
        assert (saved / name).read_bytes() == (out / name).read_bytes(), name
    assert json.loads((saved / "summary.json").read_text()) == result.summary


def test_trace_and_contacts_off_write_neither(tmp_path):
    result = bristle.run(SCENARIO, rounds=20, trace=False, contacts=False)
    assert result.trace is None
    assert result.summary["files"] == []
    assert sorted(os.listdir(result.save(tmp_path / "s"))) == ["summary.json"]
    with pytest.raises(ValueError, match="trace=True"):
        result.frame(0)


def test_overrides_match_the_command_line_options(bristle_cli, tmp_path):
    out = tmp_path / "cli"
    bristle_cli("run", SCENARIO, "--seed", 5, "--rounds", 40, "--set", "behavior.params.variant=literal",
                "--set", "room.size=12", "--quiet", "--out", out)
    result = bristle.run(SCENARIO, seed=5, rounds=40, set={"behavior.params.variant": "literal", "room.size": 12})
    theirs = json.loads((out / "summary.json").read_text())
    assert theirs["resolved"].pop("output")["dir"] == str(out)
    assert result.summary["resolved"].pop("output")["dir"] == ""
    assert result.summary["resolved"] == theirs["resolved"]
    assert result.summary["metrics"] == theirs["metrics"]
    assert result.summary["resolved"]["room"]["size"] == 12


def test_a_scenario_object_runs_like_its_name():
    scenario = bristle.load(SCENARIO, seed=4, robots=8, rounds=60)
    assert (scenario.name, scenario.seed, scenario.robots, scenario.rounds) == (SCENARIO, 4, 8, 60)
    assert scenario.behavior == "rendezvous_leader" and "variant" in scenario.params
    a = bristle.run(scenario)
    b = bristle.run(SCENARIO, seed=4, robots=8, rounds=60)
    assert all(np.array_equal(a.trace[f], b.trace[f]) for f in a.trace.dtype.names)
    # run's overrides apply on top of the scenario's own
    c = bristle.run(scenario, seed=5)
    assert c.summary["seed"] == 5 and c.summary["robots"] == 8


def test_from_toml_runs_a_three_line_scenario():
    scenario = bristle.Scenario.from_toml('behavior.name = "com_rendezvous"\nrobots = 6\nrounds = 30\n')
    assert (scenario.name, scenario.behavior, scenario.robots) == ("scenario", "com_rendezvous", 6)
    named = bristle.Scenario.from_toml('robots = 6\n', name="mine")
    assert named.name == "mine"
    result = bristle.run(scenario, seed=2)
    assert result.summary["scenario"] == "scenario" and result.summary["behavior"] == "com_rendezvous"
    assert len(result.trace) == 6 * (result.summary["rounds"] + 1)
    assert bristle.Scenario.from_toml(scenario.to_toml()).resolved == scenario.resolved


def test_a_path_runs_like_a_shipped_name(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text('behavior.name = "rendezvous_leader"\nrobots = 5\nrounds = 25\n')
    result = bristle.run(path)
    assert result.summary["scenario"] == "mine" and result.summary["robots"] == 5
    assert bristle.load(str(path)).file == str(path)


def test_a_run_leaves_no_temporary_files_once_dropped(private_tmp):
    result = bristle.run(SCENARIO, rounds=10)
    assert len(os.listdir(private_tmp)) == 1
    del result
    import gc
    gc.collect()
    assert os.listdir(private_tmp) == []


def test_regions_run_the_same_on_one_thread_or_two():
    """physics.regions from Python: two Box2D worlds give the same trace on 1 or 2 threads."""
    runs = [bristle.run("fig4_com_rendezvous", robots=200, rounds=60,
                        set={"room.size": 15, "physics.regions": 2, "threads": threads}) for threads in (1, 2)]
    assert np.array_equal(runs[0].trace["x"], runs[1].trace["x"])
    assert np.array_equal(runs[0].trace["heading"], runs[1].trace["heading"])
    physics = runs[1].summary["physics"]
    assert physics["regions"] == 2 and physics["region_misses"] == 0 and physics["migrations"] > 0
