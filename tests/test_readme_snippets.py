"""The README's code runs as shown.

Before, the rclpy listener snippet ended in a KeyboardInterrupt traceback on Ctrl-C; it now
uses the Jazzy shutdown idiom. The snippet is taken from the README itself, run as a
script, and stopped with SIGINT once its node is in the graph.
"""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import rclpy
from rclpy.context import Context

README = Path(__file__).resolve().parents[1] / "README.md"


def python_blocks(text: str) -> list[str]:
    return re.findall(r"```python\n(.*?)```", text, re.S)


@pytest.mark.ros
def test_listener_snippet_stops_cleanly_on_ctrl_c(tmp_path):
    (snippet,) = [b for b in python_blocks(README.read_text()) if '"my_listener"' in b]
    script = tmp_path / "listener.py"
    script.write_text(snippet)
    ctx = Context()
    rclpy.init(context=ctx)
    probe = rclpy.create_node("readme_probe", context=ctx)
    proc = subprocess.Popen(
        [sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        deadline = time.monotonic() + 60
        while ("my_listener", "/") not in probe.get_node_names_and_namespaces():
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "the snippet's node never appeared"
            time.sleep(0.05)  # polling the graph, not waiting a fixed time
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        probe.destroy_node()
        rclpy.try_shutdown(context=ctx)
    assert proc.returncode == 0, err
    assert "Traceback" not in err and "KeyboardInterrupt" not in err
