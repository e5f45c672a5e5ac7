"""A regular (non-editable) install works from another directory: the defaults ship.

Before: a wheel had no default config (``config.py`` looked for ``msgs_config/`` next to the
source tree and package data held only ``*.xml``), so ``fishtail-twin config`` failed after
``pip install .``.

How: the wheel is built from a copy of the sources (pip, with build isolation: setuptools
comes from the pip cache or the index) and installed with ``--no-deps`` into a new venv
with no site packages; a ``.pth`` file lends it this venv's dependencies (numpy, numba,
...), so the install takes seconds instead of the ~500 MB of ROS and numba wheels, while
``fishtail_twin`` itself comes only from the wheel. ``simulate`` compiles the numba kernels
afresh there (about 30 s). rclpy is not usable that way (its libraries are found relative
to its own venv), so the ROS commands are not run here.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.slow


def _run(cmd, **kw):
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=600, **kw)
    assert out.returncode == 0, out.stdout + out.stderr
    return out


def test_wheel_installed_elsewhere_has_its_defaults(tmp_path):
    src = tmp_path / "src"
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "*.nbi", "*.nbc")
    shutil.copytree(ROOT / "fishtail_twin", src / "fishtail_twin", ignore=ignore)
    shutil.copytree(ROOT / "msgs_config", src / "msgs_config")
    for name in ("pyproject.toml", "setup.py", "README.md"):
        shutil.copy(ROOT / name, src / name)
    _run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", str(src), "-w", str(tmp_path)])
    (wheel,) = tmp_path.glob("fishtail_twin-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for f in (ROOT / "msgs_config").glob("*.yaml"):
        assert f"fishtail_twin/msgs_config/{f.name}" in names
    assert "fishtail_twin/ros/fastdds_discovery.xml" in names

    venv = tmp_path / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", str(venv)])
    py = venv / "bin" / "python"
    _run([sys.executable, "-m", "pip", "--python", str(py), "install", "-q", "--no-deps", wheel])
    site = Path(
        _run(
            [str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]
        ).stdout.strip()
    )
    (site / "_borrowed_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")

    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("FISHTAIL_CONFIG", "PYTHONPATH")}
    probe = [str(py), "-c", "import fishtail_twin; print(fishtail_twin.__file__)"]
    where = _run(probe, cwd=elsewhere, env=env)
    assert where.stdout.startswith(str(site)), where.stdout  # the wheel's copy, not ours
    cli = str(venv / "bin" / "fishtail-twin")
    out = _run([cli, "config"], cwd=elsewhere, env=env)
    assert out.stdout.startswith(f"config OK: {site / 'fishtail_twin' / 'msgs_config'}")
    out = _run([cli, "simulate", "--cycles", "3", "--json"], cwd=elsewhere, env=env)
    stats = json.loads(out.stdout)
    assert stats["steps"] == 150 and stats["mean_thrust_n"] > 0
    # the benchmarks are not in the wheel, and `bench` says so in one line
    assert not any(n.startswith("benchmarks/") for n in names)
    out = subprocess.run(
        [cli, "bench", "twin"], cwd=elsewhere, env=env, capture_output=True, text=True, timeout=60
    )
    assert out.returncode == 2, out.stdout + out.stderr
    assert "source checkout" in out.stderr and len(out.stderr.strip().splitlines()) == 1
