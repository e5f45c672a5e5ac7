"""Test-session isolation for ROS 2: one unique domain, localhost-only discovery, logs in
a temp dir. Set before anything imports rclpy (pytest_configure runs first)."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path


def pytest_configure(config):
    # A domain id unique to this test session, so parallel sessions never see each other.
    # Fast DDS port arithmetic allows 0..101 on Linux; 0 is the users' default, so avoid it.
    os.environ.setdefault("ROS_DOMAIN_ID", str(1 + os.getpid() % 100))
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    os.environ["ROS_LOG_DIR"] = tempfile.mkdtemp(prefix="fishtail_roslog_")
    os.environ.setdefault("MPLBACKEND", "Agg")

    # Kernels into numba's cache first, so this process loads them as the nodes and Dask
    # workers do (a kernel compiled in-process differs in the last bits: warm_kernels.py).
    warm = Path(__file__).with_name("warm_kernels.py")
    subprocess.run([sys.executable, str(warm)], check=True, env=os.environ.copy())
