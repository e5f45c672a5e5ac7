"""Load: a real-time run of the panel-method twin while CPU hogs compete for the cores.

It must report its lag honestly (the largest lag it reports covers how far the run fell
behind the wall clock, and it warned while behind) and lose no message (the recording
holds exactly what the handshake published, ros/expected.py). Nothing here asserts a
speed: whether and how much the twin falls behind depends on the machine.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from fishtail_twin.config import load_config
from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.expected import expected_counts
from fishtail_twin.ros.launch import launch_twin

pytestmark = [pytest.mark.reliability, pytest.mark.ros]

HOGS = 4  # busy loops on a 2-core machine: the twin gets well under its share
DURATION_S = 2.0


def test_realtime_under_cpu_hogs_reports_lag_and_loses_nothing(tmp_path, capfd):
    cfg = load_config()  # the panel method: the real per-step cost
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(HOGS)]
    try:
        result = launch_twin(None, DURATION_S, mode="realtime", record=str(tmp_path / "bag"))
    finally:
        for h in hogs:
            h.kill()
            h.wait()
    assert result.ok, result.message
    err = capfd.readouterr().err
    # Honest lag: at the last step the run was (wall - sim) behind; the reported maximum
    # covers it, and while it was more than two steps behind the launcher said so.
    behind = result.wall_time_s - result.sim_time_s
    assert result.max_lag_s >= behind - 2 * cfg.chain.dt_s
    if result.max_lag_s > 2 * cfg.chain.dt_s:
        assert "behind the wall clock" in err
    # Nothing lost: the recording holds every message of every step.
    counts = {name: t.count for name, t in BagReader(tmp_path / "bag").topics().items()}
    assert counts == expected_counts(cfg, result.steps)
    assert result.recording["messages"] == result.recording["expected_messages"]
    print(f"wall {result.wall_time_s:.2f} s for {result.sim_time_s:.2f} sim s, "
          f"max lag {result.max_lag_s:.3f} s")  # fmt: skip
