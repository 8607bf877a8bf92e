# SPDX-License-Identifier: MIT
"""`cmake --install` puts the module where Debian's python3 looks under the prefix, and it works from there."""
import os
import site
import subprocess
import sys
from pathlib import Path

import pytest

BUILD = os.environ.get("BRISTLE_BUILD_DIR")
INSTALL_DIR = os.environ.get("BRISTLE_PYTHON_INSTALL_DIR")


@pytest.mark.skipif(not BUILD or not INSTALL_DIR, reason="needs the build folder (run through ctest)")
def test_installed_module_imports_and_runs(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", BUILD, "--prefix", str(prefix)], check=True, capture_output=True)
    package = prefix / INSTALL_DIR / "bristle"
    assert (package / "__init__.py").is_file()
    assert any(name.startswith("_bristle.") and name.endswith(".so") for name in os.listdir(package))
    assert (package / "scenarios" / "fig1_rendezvous_leader.toml").is_file()  # its own copy of the shipped ones
    # The folder is the one this interpreter reads under /usr/local (Debian: lib/python3.X/dist-packages).
    local = [Path(p).relative_to("/usr/local") for p in site.getsitepackages() if p.startswith("/usr/local/")]
    assert Path(INSTALL_DIR) in local
    code = ("import bristle, sys; r = bristle.run('fig1_rendezvous_leader', robots=4, rounds=20); "
            "print(bristle.__file__, r.summary['rounds'], bristle.load('fig3_circle').file)")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "BRISTLE_SCENARIOS")}
    env["PYTHONPATH"] = str(prefix / INSTALL_DIR)
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    where, rounds, shipped = done.stdout.split()
    assert where == str(package / "__init__.py") and int(rounds) >= 1
    assert shipped == str(package / "scenarios" / "fig3_circle.toml")
