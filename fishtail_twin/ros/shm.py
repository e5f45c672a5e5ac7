"""Fast DDS shared-memory housekeeping (no rclpy import).

Fast DDS cleans its ``/dev/shm`` segments on SIGINT/SIGTERM but not after SIGKILL
(docs/toolchain.md §2). Whoever kills a process with -9 calls :func:`cleanup_fastdds_shm`.
"""

from __future__ import annotations

import glob
import os

__all__ = ["cleanup_fastdds_shm", "fastdds_shm_files", "orphaned_fastdds_shm", "held_shm_paths"]


def held_shm_paths() -> set[str]:
    """``/dev/shm`` paths some live process has mapped or open (``/proc``)."""
    held: set[str] = set()
    # Fast DDS keeps its segments mmapped (seen in /proc/PID/maps), not always open as fds.
    for maps in glob.glob("/proc/[0-9]*/maps"):
        try:
            with open(maps) as f:
                held.update(line.split(None, 5)[5].strip() for line in f if "/dev/shm/" in line)
        except (OSError, IndexError):
            pass
    for fd_dir in glob.glob("/proc/[0-9]*/fd"):
        try:
            for fd in os.listdir(fd_dir):
                try:
                    held.add(os.readlink(os.path.join(fd_dir, fd)))
                except OSError:
                    pass
        except OSError:
            pass
    return held


def fastdds_shm_files(pid: int | None = None) -> set[str]:
    """Fast DDS shared-memory files: all of them, or those process ``pid`` holds."""
    if pid is None:
        return set(glob.glob("/dev/shm/fastrtps_*") + glob.glob("/dev/shm/sem.fastrtps_*"))
    out: set[str] = set()
    try:
        with open(f"/proc/{pid}/maps") as f:
            out.update(line.split(None, 5)[5].strip() for line in f if "/dev/shm/fastrtps" in line)
    except (OSError, IndexError):
        pass
    try:
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                target = os.readlink(f"/proc/{pid}/fd/{fd}")
            except OSError:
                continue
            if target.startswith(("/dev/shm/fastrtps_", "/dev/shm/sem.fastrtps_")):
                out.add(target)
    except OSError:
        pass
    return out


def orphaned_fastdds_shm(paths: set[str] | None = None) -> set[str]:
    """Those of ``paths`` (default: every Fast DDS file) that exist and no live process
    holds: what a SIGKILL left behind."""
    candidates = fastdds_shm_files() if paths is None else {p for p in paths if os.path.exists(p)}
    return candidates - held_shm_paths() if candidates else set()


def cleanup_fastdds_shm() -> int:
    """Remove Fast DDS shared-memory files left by killed processes; returns how many.

    Segments of live processes are kept: a ``fastrtps_*`` port/lock file is removed only
    if no process holds it open or has it mapped.
    """
    removed = 0
    for path in orphaned_fastdds_shm():
        try:
            os.remove(path)
            removed += 1
        except OSError:
            pass
    return removed
