"""Fast DDS shared-memory housekeeping (no rclpy import).

Fast DDS cleans its ``/dev/shm`` segments on SIGINT/SIGTERM but not after SIGKILL
(REFERENCE.md §5). Whoever kills a process with -9 calls :func:`cleanup_fastdds_shm`.
"""

from __future__ import annotations

import glob
import os

__all__ = ["cleanup_fastdds_shm"]


def cleanup_fastdds_shm() -> int:
    """Remove Fast DDS shared-memory files left by killed processes; returns how many.

    Segments of live processes are kept: a ``fastrtps_*`` port/lock file is removed only
    if no process holds it open or has it mapped.
    """
    held = set()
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
    removed = 0
    for path in glob.glob("/dev/shm/fastrtps_*") + glob.glob("/dev/shm/sem.fastrtps_*"):
        if path not in held:
            try:
                os.remove(path)
                removed += 1
            except OSError:
                pass
    return removed
