# SPDX-License-Identifier: MIT
"""Shared fixtures: the bristle program built beside the module, and a runner for it."""
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("BRISTLE_BIN", str(ROOT / "build" / "release" / "bristle"))


def cli(*args, check=True):
    """Runs the bristle program; returns the CompletedProcess (text)."""
    done = subprocess.run([BIN, *map(str, args)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"bristle {' '.join(map(str, args))} exited {done.returncode}: {done.stderr}")
    return done


@pytest.fixture
def bristle_cli():
    return cli


@pytest.fixture(autouse=True)
def private_tmp(tmp_path, monkeypatch):
    """Each test gets its own temporary folder, so a test can check that a run left nothing behind in it."""
    scratch = tmp_path / "scratch"
    scratch.mkdir()
    monkeypatch.setenv("TMPDIR", str(scratch))
    import tempfile
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    return scratch
