"""Launch log directories: under ROS_LOG_DIR (else ~/.ros/log), the newest 5 kept.

Before: every launch left a ``fishtail_launch_*`` directory in the system temp dir (41
after one afternoon), and nothing said where they were.
"""

from __future__ import annotations

import os

from fishtail_twin.ros.launch_logs import KEEP, PREFIX, LaunchLogs, logs_root


def test_only_the_newest_launch_logs_are_kept(tmp_path, monkeypatch):
    monkeypatch.setenv("ROS_LOG_DIR", str(tmp_path))
    made = []
    for i in range(KEEP + 4):
        logs = LaunchLogs()
        (logs.path / "pump.log").write_text(f"run {i}\n")
        os.utime(logs.path, (1000.0 + i, 1000.0 + i))  # distinct ages, oldest first
        made.append(logs)
        logs.release()
    left = sorted(p for p in tmp_path.iterdir() if p.name.startswith(PREFIX))
    assert set(left) == {m.path for m in made[-KEEP:]}  # each new one prunes the oldest


def test_a_running_launch_keeps_its_logs(tmp_path, monkeypatch):
    monkeypatch.setenv("ROS_LOG_DIR", str(tmp_path))
    running = LaunchLogs()  # not released: a launch still running
    os.utime(running.path, (1.0, 1.0))  # the oldest of all
    for _ in range(KEEP + 2):
        LaunchLogs().release()
    assert running.path.is_dir()
    running.release()


def test_root_follows_ros_conventions(monkeypatch, tmp_path):
    monkeypatch.delenv("ROS_LOG_DIR", raising=False)
    monkeypatch.setenv("ROS_HOME", str(tmp_path / "roshome"))
    assert logs_root() == tmp_path / "roshome" / "log"
    monkeypatch.delenv("ROS_HOME")
    monkeypatch.setenv("HOME", str(tmp_path))
    assert logs_root() == tmp_path / ".ros" / "log"
