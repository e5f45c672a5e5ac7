"""The walk-through of docs/robot.md runs as written, on the shipped synthetic bag.

The block is taken from the page itself (with ``out/robot`` pointed at a temporary
directory) and run by bash with ``set -e``: compare, two fits, simulate, compare, and the
fitted twin following the replayed bag in real time."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from fishtail_twin.ros.bag.reader import BagReader

pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.dask]

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "robot.md"


def walkthrough() -> str:
    m = re.search(r"<!-- walkthrough[^>]*-->\n```bash\n(.*?)```", PAGE.read_text(), re.S)
    assert m, "docs/robot.md has no walk-through block"
    return m.group(1)


def test_the_walkthrough_runs_on_the_shipped_bag(tmp_path):
    out = tmp_path / "robot"
    # the follow run shorter than the page's (the bag's whole 18 s): 6 s show it as well
    block = walkthrough().replace("out/robot", str(out)).replace("--duration 18", "--duration 6")
    script = "set -euo pipefail\n" + block
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}:{os.environ['PATH']}")
    done = subprocess.run(
        ["bash", "-c", script], cwd=ROOT, env=env, capture_output=True, text=True, timeout=900
    )
    assert done.returncode == 0, done.stderr[-3000:]
    fit = json.loads((out / "fit" / "fit.json").read_text())
    truth = {"chain.stiffness_nm_per_rad*": 1.15, "chain.damping_nms_per_rad*": 0.8,
             "chain.torque_poly_coeffs*": 1.12}  # fmt: skip
    for key, value in truth.items():
        assert abs(fit["params"][key] / value - 1) < 0.03
    lag = json.loads((out / "fit_lag" / "fit.json").read_text())
    assert abs(lag["params"]["pump.lag_time_constant_s"] - 0.04) < 0.005
    topics = BagReader(out / "followed").topics()
    for name in ("/fishtail/residual/joint_states", "/fishtail/residual/wrench"):
        assert topics[name].count > 200  # 6 s at 50 Hz, the first 0.1 s aside
    assert (out / "compare_before.png").exists() and (out / "compare_after.png").exists()
