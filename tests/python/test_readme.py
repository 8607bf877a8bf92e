# SPDX-License-Identifier: MIT
"""The README's Python example runs as written and prints what the README says it prints."""
import os
import re
import subprocess
import sys
from pathlib import Path

import bristle

README = Path(__file__).resolve().parents[2] / "README.md"


def test_readme_example_runs_as_written(tmp_path):
    text = README.read_text()
    section = text[text.index("\n## Python\n"):]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    printed = re.search(r"It prints[^\n]*\n\n```text\n(.*?)```", section, re.S).group(1)
    # The README's PYTHONPATH=build/release/python, made absolute for the scratch working folder.
    env = dict(os.environ, PYTHONPATH=str(Path(bristle.__file__).resolve().parents[1]))
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    assert done.stdout == printed
    assert sorted(os.listdir(tmp_path / "out" / "py-fig1")) == ["contacts.csv", "contacts.png", "robots.csv", "summary.json", "trace.csv"]
