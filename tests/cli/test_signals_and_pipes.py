"""The command line as a well-behaved Unix tool: a closed pipe, SIGTERM.

Before: ``fishtail-twin config | head -3`` ended in a BrokenPipeError traceback.
"""

from __future__ import annotations

import signal
import subprocess
import sys

import pytest

CLI = [sys.executable, "-m", "fishtail_twin"]


@pytest.mark.parametrize(
    "args", [["config"], ["config", "--json"], pytest.param(["chain-info"], marks=pytest.mark.slow)]
)
def test_a_closed_stdout_ends_quietly_with_141(args):
    proc = subprocess.Popen(
        [*CLI, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    proc.stdout.close()  # the reader is gone before anything is written (head exited)
    err = proc.stderr.read()
    proc.wait(timeout=120)
    assert proc.returncode == 128 + signal.SIGPIPE, err
    assert err == "", err
