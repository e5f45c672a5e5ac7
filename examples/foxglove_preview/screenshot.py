"""Screenshot of ``preview.html`` (beside this file) showing a launched twin's bridge.

    .venv/bin/python examples/foxglove_preview/screenshot.py [-o PNG] [--chromium PATH]

Launches the twin with the Foxglove bridge (lockstep, default config), opens the preview
page in headless Chromium (Debian's ``chromium``) on the bridge's URL, advances sim time
until the page has drawn a few scenes and a few cycles of the wrench, and saves what the
page shows (Chrome DevTools protocol ``Page.captureScreenshot``). The page is not the
Foxglove app; it speaks the same WebSocket protocol. Needs the ``test`` extra
(``websockets``).
"""

from __future__ import annotations

import argparse
import base64
import json
import shutil
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

from websockets.sync.client import connect

from fishtail_twin.ros.launch import TwinLaunch

HERE = Path(__file__).resolve().parent


def devtools_page(user_dir: Path, timeout_s: float = 30.0) -> str:
    """The page target's DevTools WebSocket URL (Chromium writes its port to a file)."""
    deadline = time.monotonic() + timeout_s
    port_file = user_dir / "DevToolsActivePort"
    while time.monotonic() < deadline:
        if port_file.exists() and port_file.read_text().strip():
            port = port_file.read_text().split()[0]
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list") as r:
                pages = [t for t in json.load(r) if t["type"] == "page"]
            if pages:
                return pages[0]["webSocketDebuggerUrl"]
        time.sleep(0.1)
    raise RuntimeError("Chromium did not open its DevTools port")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "-o",
        "--output",
        default=str(HERE.parents[1] / "out" / "foxglove_preview.png"),
        help="PNG to write (default out/; -o docs/foxglove_preview.png remakes the committed one)",
    )
    ap.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    args = ap.parse_args()
    with TwinLaunch(foxglove=True, foxglove_port=0) as twin, tempfile.TemporaryDirectory() as d:
        twin.start()
        page = f"{(HERE / 'preview.html').as_uri()}?ws={twin.result.foxglove_url}"
        flags = "--headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
        flags += "--disable-background-networking --disable-component-update --disable-sync "
        flags += "--remote-debugging-port=0 --window-size=920,660 --hide-scrollbars"
        browser = subprocess.Popen(
            [args.chromium, *flags.split(), f"--user-data-dir={d}", page],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        try:
            with connect(devtools_page(Path(d)), max_size=None) as cdp:
                n = 0

                def call(method: str, **params):
                    nonlocal n
                    n += 1
                    cdp.send(json.dumps({"id": n, "method": method, "params": params}))
                    while True:
                        msg = json.loads(cdp.recv(timeout=30))
                        if msg.get("id") == n:
                            return msg["result"]

                call(
                    "Emulation.setDeviceMetricsOverride",
                    width=920,
                    height=640,
                    deviceScaleFactor=1,
                    mobile=False,
                )
                t = 0.0
                while True:
                    t += 0.5
                    twin.run_until(t)
                    title = call("Runtime.evaluate", expression="document.title")["result"]
                    words = str(title.get("value", "")).split()  # "scene N wrench M"
                    if len(words) == 4 and int(words[1]) >= 4 and int(words[3]) >= 200:
                        break
                    if t > 30:
                        raise RuntimeError(f"the page drew too little: {title}")
                shot = call("Page.captureScreenshot", format="png")
            out = Path(args.output)
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_bytes(base64.b64decode(shot["data"]))
            print(f"wrote {args.output} at sim time {t:g} s")
        finally:
            browser.terminate()
            browser.wait(timeout=10)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
