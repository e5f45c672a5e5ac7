"""Helpers of the fault-injection and bad-input campaign (``-m reliability``).

Processes are watched through ``/proc`` (descendants of a command, Fast DDS shared-memory
files a process holds), so that each fault test can check that nothing is left behind.
"""

from __future__ import annotations

import glob
import os
import subprocess
import sys
import threading
import time
from collections.abc import Callable

CLI = [sys.executable, "-m", "fishtail_twin"]


def descendants(pid: int) -> set[int]:
    """Every live descendant process of ``pid`` (from /proc/*/stat)."""
    children: dict[int, list[int]] = {}
    for stat in glob.glob("/proc/[0-9]*/stat"):
        try:
            with open(stat) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            children.setdefault(int(fields[1]), []).append(int(stat.split("/")[2]))
        except (OSError, IndexError, ValueError):
            pass
    out, todo = set(), [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            if child not in out:
                out.add(child)
                todo.append(child)
    return out


def alive(pids: set[int]) -> set[int]:
    """Those of ``pids`` still running (zombies count as gone)."""
    out = set()
    for pid in pids:
        try:
            with open(f"/proc/{pid}/stat") as f:
                state = f.read().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z":
            out.add(pid)
    return out


def wait_gone(pids: set[int], timeout_s: float = 30.0) -> set[int]:
    """Poll until none of ``pids`` runs (or the deadline); returns those still running."""
    deadline = time.monotonic() + timeout_s
    while alive(pids) and time.monotonic() < deadline:
        time.sleep(0.05)  # polling /proc, not waiting a fixed time
    return alive(pids)


def error_lines(stderr: str) -> list[str]:
    """stderr without ROS/Fast DDS log lines ([INFO] ..., [WARN] ...)."""
    return [ln for ln in stderr.strip().splitlines() if ln and not ln.startswith("[")]


def assert_one_line_error(stderr: str, words: str) -> None:
    """A bad input is refused in one line (argparse adds its usage line), no traceback."""
    assert "Traceback" not in stderr, stderr
    lines = [ln for ln in error_lines(stderr) if not ln.startswith(("usage:", " "))]
    assert len(lines) == 1, stderr
    assert ": error: " in lines[0] and words in lines[0], stderr


class Watched:
    """A command running in the background whose stderr is collected (optionally on a
    pseudo-terminal, so that progress bars are drawn)."""

    def __init__(self, args: list[str], tty: bool = False, **popen):
        self.text = ""
        self._lock = threading.Lock()
        if tty:
            import fcntl
            import pty
            import struct
            import termios

            master, slave = pty.openpty()
            fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))
            self.proc = subprocess.Popen(
                [*CLI, *args], stdout=subprocess.PIPE, stderr=slave, text=True, **popen
            )
            os.close(slave)
            self._thread = threading.Thread(target=self._read_fd, args=(master,), daemon=True)
        else:
            self.proc = subprocess.Popen(
                [*CLI, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **popen
            )
            self._thread = threading.Thread(target=self._read_pipe, daemon=True)
        self._thread.start()

    def _read_fd(self, fd: int) -> None:
        while True:
            try:
                data = os.read(fd, 4096)
            except OSError:
                break
            if not data:
                break
            with self._lock:
                self.text += data.decode(errors="replace")
        os.close(fd)

    def _read_pipe(self) -> None:
        for line in self.proc.stderr:
            with self._lock:
                self.text += line

    def wait_for(self, condition: Callable[[str], bool], timeout_s: float, what: str) -> None:
        deadline = time.monotonic() + timeout_s
        while not condition(self.text):
            assert self.proc.poll() is None, f"exited before {what}:\n{self.text}"
            assert time.monotonic() < deadline, f"no {what} in {timeout_s} s:\n{self.text}"
            time.sleep(0.05)  # polling the output, not waiting a fixed time

    def finish(self, timeout_s: float) -> tuple[int, str, str]:
        out, _ = self.proc.communicate(timeout=timeout_s)
        self._thread.join(timeout=10)
        return self.proc.returncode, out, self.text

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
