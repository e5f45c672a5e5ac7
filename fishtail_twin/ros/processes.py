"""OS processes of the launched twin: start, watch, stop, and signal forwarding (no rclpy).

:class:`NodeProcesses` runs each node as ``python -m fishtail_twin node ...`` in its own
session (so a terminal's Ctrl-C reaches only the launcher, which forwards it), with its
stdout and stderr in one log file. Stopping sends SIGINT and, after a grace time, SIGKILL;
Fast DDS shared memory left by killed processes is then cleaned up (docs/toolchain.md §2).
"""

from __future__ import annotations

import os
import signal
import subprocess
import threading
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import FrameType
from typing import Any

from fishtail_twin.ros.shm import cleanup_fastdds_shm, fastdds_shm_files

__all__ = ["NodeStatus", "NodeProcesses", "SignalLatch", "log_tail"]


@dataclass
class NodeStatus:
    """What became of one node.

    Attributes:
        name: node (``pump``, ``dynamics``, ``hydro``, ``recorder``).
        pid: its process id (the launcher's in composed mode).
        status: ``running``, ``stopped`` (ended cleanly when asked), ``killed`` (did not stop
            in time), or ``died`` (ended on its own).
        exit_code: process exit code (negative: signal), None while running.
        log: its stdout/stderr file.
        physics_calls, physics_first_s, physics_rest_s: the physics timing the node
            reported (:mod:`fishtail_twin.ros.timing`): calls, the first call's time and
            the total of the others, s (None: not reported).
    """

    name: str
    pid: int
    status: str = "running"
    exit_code: int | None = None
    log: str = ""
    physics_calls: int | None = None
    physics_first_s: float | None = None
    physics_rest_s: float | None = None


def log_tail(path: str, n: int = 15) -> list[str]:
    """The last ``n`` lines of a log file (none if it cannot be read)."""
    try:
        with open(path, errors="replace") as f:
            return f.readlines()[-n:]
    except OSError:
        return []


class NodeProcesses:
    """The node processes of one launch, by name."""

    def __init__(self) -> None:
        self.procs: dict[str, subprocess.Popen] = {}
        self.status: dict[str, NodeStatus] = {}
        self.shm: dict[str, set[str]] = {}  # each node's Fast DDS files, once it is up

    def spawn(self, name: str, cmd: Sequence[str], log: Path, env: Mapping[str, str]) -> None:
        """Start ``cmd`` as node ``name`` with stdout and stderr in ``log``."""
        with open(log, "w") as out:
            proc = subprocess.Popen(
                list(cmd),
                stdout=out,
                stderr=subprocess.STDOUT,
                stdin=subprocess.DEVNULL,
                env=dict(env),
                start_new_session=True,  # signals are forwarded by the launcher
            )
        self.procs[name] = proc
        self.status[name] = NodeStatus(name=name, pid=proc.pid, log=str(log))

    def first_dead(self) -> str | None:
        """Name of a node that ended on its own (marked ``died``), if any."""
        for name, proc in self.procs.items():
            code = proc.poll()
            st = self.status[name]
            if code is not None and st.status == "running":
                st.status, st.exit_code = "died", code
                return name
        return None

    def note_shm(self) -> None:
        """Note the Fast DDS shared-memory files each running node holds (call once the
        graph is up), so that those of a node killed later can be removed even while the
        surviving processes still map them (an unlinked file stays valid for them)."""
        for name, proc in self.procs.items():
            if proc.poll() is None:
                self.shm[name] = fastdds_shm_files(proc.pid)

    def remove_shm_of_killed(self) -> None:
        """Remove the noted files of the nodes that ended by a signal, then every orphan."""
        for name, st in self.status.items():
            if _killed(st):
                for path in self.shm.get(name, ()):
                    try:
                        os.remove(path)
                    except OSError:
                        pass
        cleanup_fastdds_shm()

    def stop(
        self, grace_s: float, last: Sequence[str] = (), last_grace_s: float | None = None
    ) -> None:
        """SIGINT every running node, SIGKILL those still running after ``grace_s``.

        The nodes in ``last`` (the recorder) are stopped only once the others have ended,
        so that they still take the messages that were in flight at the stop; they get
        ``last_grace_s`` (default ``grace_s``) to finish their files.
        """
        first = [n for n in self.procs if n not in last]
        killed = self._stop(first, grace_s)
        rest = [n for n in self.procs if n in last]
        killed |= self._stop(rest, grace_s if last_grace_s is None else last_grace_s)
        if killed:
            self.remove_shm_of_killed()

    def any_killed(self) -> bool:
        """Whether a node ended by a signal other than SIGINT (its shared memory is left)."""
        return any(_killed(st) for st in self.status.values())

    def _stop(self, names: list[str], grace_s: float) -> bool:
        """Stop ``names``; True if one of them ended by a signal other than SIGINT."""
        for name in names:
            proc = self.procs[name]
            if proc.poll() is None:
                try:
                    proc.send_signal(signal.SIGINT)
                except ProcessLookupError:
                    pass
        deadline = _now() + grace_s
        killed = False
        for name in names:
            proc = self.procs[name]
            st = self.status[name]
            try:
                code = proc.wait(timeout=max(0.0, deadline - _now()))
            except subprocess.TimeoutExpired:
                proc.kill()
                code = proc.wait()
                st.status = "killed"
            if st.status == "running":
                st.status = "stopped"
            st.exit_code = code
            killed |= code is not None and code < 0 and code != -signal.SIGINT
        return killed


class SignalLatch:
    """Context manager: SIGINT/SIGTERM only record the signal (``signum``) while inside.

    A no-op outside the main thread (Python delivers signals there only).
    """

    def __init__(self) -> None:
        self.signum = 0
        self._old: dict[int, Any] = {}

    def _handler(self, signum: int, _frame: FrameType | None) -> None:
        self.signum = signum

    def __enter__(self) -> SignalLatch:
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._old[sig] = signal.signal(sig, self._handler)
        return self

    def __exit__(self, *exc: object) -> None:
        for sig, old in self._old.items():
            signal.signal(sig, old)
        self._old = {}


def _killed(st: NodeStatus) -> bool:
    return st.exit_code is not None and st.exit_code < 0 and st.exit_code != -signal.SIGINT


def _now() -> float:
    import time

    return time.monotonic()
