"""``sweep`` shows its progress while it runs, also off a terminal (a log file, CI).

Before, it printed nothing until it finished (the bar was off without a terminal). Now a
terminal gets a bar (done / failed / cached, ETA) and anything else one line per finished
case, as each case ends. (Progress inside one case is not shown: see the report of
issue 14.)
"""

from __future__ import annotations

import subprocess
import sys

import pytest


@pytest.mark.slow
def test_sweep_reports_each_case_as_it_finishes_off_a_terminal(tmp_path):
    proc = subprocess.Popen(
        [sys.executable, "-m", "fishtail_twin", "sweep", "--pressures", "1e5,2e5,3e5"]
        + ["--cycles", "3", "--water", "standin", "--jobs", "1", "--no-cache"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
    )
    first = ""
    for line in proc.stderr:  # read while it runs
        if "] case " in line:
            first = line
            break
    assert first.startswith("sweep: [1/3] case 0 ok"), first
    rest, _ = proc.communicate(timeout=300)
    assert proc.returncode == 0
    assert "fit at 1 Hz" in rest  # the table and fit come after the progress lines
