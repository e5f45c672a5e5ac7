"""Where a launch's node logs go, and how many old ones are kept (no rclpy).

Each launch writes its nodes' logs into a directory of its own, ``fishtail_launch_<time>_
<pid>`` under ``$ROS_LOG_DIR``, else ``$ROS_HOME/log``, else ``~/.ros/log`` (where ROS 2
itself keeps its logs). Only the newest :data:`KEEP` such directories are kept: older ones
are removed when a new launch starts, unless a launch still running holds them (each
running launch holds a lock on its directory). The launcher's summary says where they are.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import shutil
import time
from pathlib import Path

from fishtail_twin.errors import InputError

__all__ = ["KEEP", "PREFIX", "logs_root", "LaunchLogs"]

#: Launch log directories kept (the newest ones).
KEEP = 5
PREFIX = "fishtail_launch_"
_LOCK = ".in_use"


def logs_root() -> Path:
    """``$ROS_LOG_DIR``, else ``$ROS_HOME/log``, else ``~/.ros/log`` (as ROS 2 does)."""
    if os.environ.get("ROS_LOG_DIR"):
        return Path(os.environ["ROS_LOG_DIR"]).expanduser()
    if os.environ.get("ROS_HOME"):
        return Path(os.environ["ROS_HOME"]).expanduser() / "log"
    return Path.home() / ".ros" / "log"


class LaunchLogs:
    """The log directory of one launch: created, locked while in use, old ones pruned.

    Args:
        path: use this directory as it is (no pruning, no lock); None = a new one under
            :func:`logs_root`.
        keep: how many launch directories to keep under the root.

    Raises:
        InputError: the directory cannot be created.
    """

    def __init__(self, path: str | os.PathLike | None = None, keep: int = KEEP):
        self._lock_fd: int | None = None
        if path is not None:
            self.path = Path(path)
            self._mkdir(self.path)
            return
        root = logs_root()
        self._mkdir(root)
        stamp = time.strftime("%Y%m%d-%H%M%S")
        self.path = root / f"{PREFIX}{stamp}_{os.getpid()}_{time.monotonic_ns() % 10**6:06d}"
        self._mkdir(self.path)
        self._lock_fd = os.open(self.path / _LOCK, os.O_CREAT | os.O_RDWR, 0o644)
        fcntl.flock(self._lock_fd, fcntl.LOCK_EX)
        prune(root, keep)

    @staticmethod
    def _mkdir(path: Path) -> None:
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"{path}: cannot create the log directory ({exc.strerror})") from None

    def release(self) -> None:
        """Unlock the directory (the launch is over; it may be pruned later); idempotent."""
        if self._lock_fd is not None:
            os.close(self._lock_fd)
            self._lock_fd = None


def prune(root: Path, keep: int = KEEP) -> list[Path]:
    """Remove all but the newest ``keep`` launch directories under ``root`` that no
    running launch holds; returns the removed ones."""
    dirs = sorted((p for p in root.glob(f"{PREFIX}*") if p.is_dir()), key=_mtime, reverse=True)
    removed = []
    for old in dirs[keep:]:
        lock = old / _LOCK
        try:
            fd = os.open(lock, os.O_RDWR)
        except OSError:
            fd = None  # no lock file: not made by a running launch
        try:
            if fd is not None:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)  # BlockingIOError: in use
            shutil.rmtree(old, ignore_errors=True)
            removed.append(old)
        except BlockingIOError:
            continue
        finally:
            if fd is not None:
                with contextlib.suppress(OSError):
                    os.close(fd)
    return removed


def _mtime(path: Path) -> float:
    try:
        return path.stat().st_mtime
    except OSError:
        return 0.0
