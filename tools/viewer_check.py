"""``make viewer-check``: the live twin in a real viewer, Lichtblick's web app.

Serves the Lichtblick web build in ``$LICHTBLICK_WEB`` (its ``web/`` directory; skipped
with a note when unset) on 127.0.0.1 with the headers Lichtblick's own server sends
(``Cross-Origin-Opener-Policy: same-origin``, ``Cross-Origin-Embedder-Policy:
credentialless``, ``.wasm`` as ``application/wasm``), launches the twin in real time with
its Foxglove bridge (``fishtail-twin launch --mode realtime --foxglove``; the panel method,
or ``--standin``), and opens
``/?ds=foxglove-websocket&ds.url=ws://127.0.0.1:PORT&layoutUrl=...`` with the project's
layout (``fishtail-twin layout``) in Debian's headless Chromium, driven by Playwright.
It saves screenshots of the page, the 3D panel and the plots (``-o DIR``, default
``out/viewer/``) and fails (exit 1) if

* the 3D panel shows no fish (too few pixels of the scene differ from its background, or
  none has the saturated colour of a Cp or wake panel);
* a plot stays flat (its series' pixels span less than a tenth of its height) or does
  not move between two screenshots some seconds apart;
* the page logs an error (console error, uncaught exception) or an alert of severity
  warn or error (Lichtblick logs each as ``Player alert ...``), or its Alerts tab counts
  any.

Needs: ``pip install playwright`` (the ``viewer`` extra) and ``/usr/bin/chromium``
(``apt-get install -y chromium``; Playwright's own browser download is not used). On two
busy cores the software-rendered 3D panel makes a screenshot take up to a minute, hence
the long timeouts.
"""

from __future__ import annotations

import argparse
import functools
import http.server
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from urllib.parse import quote

REPO = Path(__file__).resolve().parents[1]
CHROMIUM_ARGS = [
    "--headless=new",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-dev-shm-usage",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--ignore-gpu-blocklist",
    "--no-first-run",
]
# Console warnings of the app that say nothing about the twin (React dev notices, the
# software renderer's ReadPixels stalls, frames that arrive before the first transform).
BENIGN = re.compile(
    r"GL Driver Message|called render done function twice|identical config|"
    r"changing frequently|No coordinate frames found|Frame fish_body not found|"
    r"Missing transform from frame|Disposing renderer|receiveTime very different"
)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class _Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {
        **http.server.SimpleHTTPRequestHandler.extensions_map,
        ".wasm": "application/wasm",
        ".js": "text/javascript",
    }
    layout_file: Path

    def end_headers(self) -> None:
        self.send_header("Cross-Origin-Opener-Policy", "same-origin")
        self.send_header("Cross-Origin-Embedder-Policy", "credentialless")
        self.send_header("Cache-Control", "no-store")
        super().end_headers()

    def translate_path(self, path: str) -> str:
        if path.split("?", 1)[0] == "/_fishtail/fishtail.json":
            return str(self.layout_file)
        return super().translate_path(path)

    def log_message(self, *args: object) -> None:
        pass


def _serve(web: Path, layout: Path) -> tuple[http.server.ThreadingHTTPServer, int]:
    handler = type("Handler", (_Handler,), {"layout_file": layout})
    port = _free_port()
    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", port), functools.partial(handler, directory=str(web))
    )
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, port


def _launch(config: Path, port: int, duration: float, env: dict) -> tuple[subprocess.Popen, str]:
    cmd = [sys.executable, "-m", "fishtail_twin", "launch", "--config", str(config)]
    cmd += ["--mode", "realtime", "--duration", str(duration), "--foxglove"]
    cmd += ["--foxglove-port", str(port)]
    proc = subprocess.Popen(
        cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env
    )
    assert proc.stderr is not None
    for line in proc.stderr:
        sys.stderr.write("  twin: " + line)
        m = re.search(r"open (ws://\S+)", line)
        if m:
            threading.Thread(target=proc.stderr.read, daemon=True).start()  # drain
            return proc, m.group(1)
    raise SystemExit(f"viewer-check: the twin did not start (exit {proc.wait()})")


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def _hex(color: str) -> tuple[int, int, int]:
    return tuple(int(color[i : i + 2], 16) for i in (1, 3, 5))  # type: ignore[return-value]


def fish_pixels(png: Path, background: str) -> tuple[float, int]:
    """(share of pixels that differ from the background, saturated-colour pixels)."""
    import numpy as np
    from PIL import Image

    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    bg = np.array(_hex(background))
    differ = np.abs(img - bg).sum(axis=2) > 60
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    saturated = ((r - np.maximum(g, b)) > 80) | ((b - np.maximum(r, g)) > 80)
    return float(differ.mean()), int(saturated.sum())


def series_extent(png: Path, colors: list[str]) -> float:
    """Vertical extent of the series' pixels (of any of ``colors``) over the image height."""
    import numpy as np
    from PIL import Image

    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    mask = np.zeros(img.shape[:2], dtype=bool)
    for c in colors:
        mask |= np.abs(img - np.array(_hex(c))).sum(axis=2) < 40
    rows = np.flatnonzero(mask.any(axis=1))
    return float((rows.max() - rows.min()) / img.shape[0]) if rows.size > 1 else 0.0


def _changed(a: Path, b: Path) -> bool:
    import numpy as np
    from PIL import Image

    x = np.asarray(Image.open(a).convert("RGB")).astype(int)
    y = np.asarray(Image.open(b).convert("RGB")).astype(int)
    return x.shape != y.shape or float(np.abs(x - y).sum(axis=2).astype(bool).mean()) > 0.002


def check(args: argparse.Namespace, web: Path) -> int:
    from playwright.sync_api import sync_playwright

    from fishtail_twin.config import config_variant, load_config
    from fishtail_twin.ros.env import ros_environment
    from fishtail_twin.ros.foxglove.layout import PLOTS, THREE_D, build_layout, write_layout

    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    failures: list[str] = []
    log: list[str] = []
    with tempfile.TemporaryDirectory(prefix="fishtail_viewer_") as tmp:
        config = Path(args.config) if args.config else Path(tmp) / "config"
        if args.standin:
            config = config_variant(Path(tmp) / "standin", args.config, hydro={"model": "standin"})
        elif not args.config:
            config = config_variant(config)  # the defaults, in a directory of their own
        cfg = load_config(config)
        layout = build_layout(cfg.topics, cfg.robot.n_links)
        layout_path = write_layout(layout, Path(tmp) / "fishtail.json")
        server, http_port = _serve(web, layout_path)
        env = ros_environment(args.domain_id)
        env.setdefault("ROS_LOG_DIR", str(Path(tmp) / "ros_log"))
        twin, ws_url = _launch(config, _free_port(), args.duration, env)
        try:
            base = f"http://127.0.0.1:{http_port}"
            url = (
                f"{base}/?ds=foxglove-websocket&ds.url={quote(ws_url, safe='')}"
                f"&layoutUrl={quote(base + '/_fishtail/fishtail.json', safe='')}"
            )
            print(f"viewer-check: {url}", file=sys.stderr)
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=args.chromium, args=CHROMIUM_ARGS)
                page = browser.new_page(viewport={"width": 1600, "height": 1000})
                page.on("console", lambda m: log.append(f"console.{m.type}: {m.text}"))
                page.on("pageerror", lambda e: log.append(f"pageerror: {e}"))
                page.goto(url, timeout=180_000)
                time.sleep(args.settle)
                shots = {}
                for round_ in (1, 2):
                    page.screenshot(path=str(out / f"page_{round_}.png"), timeout=180_000)
                    for pid in (THREE_D, *PLOTS):
                        title = layout["configById"][pid]["lichtblickPanelTitle"]
                        tile = page.locator(".mosaic-tile").filter(has_text=title).first
                        path = out / f"{pid.replace('!', '_')}_{round_}.png"
                        tile.screenshot(path=str(path), timeout=180_000)
                        shots[(pid, round_)] = path
                    if round_ == 1:
                        time.sleep(args.interval)
                alerts = page.locator('[role="tab"]').filter(has_text="Alerts").first.inner_text()
                browser.close()
        finally:
            _stop(twin)
            server.shutdown()
    # ------------------------------------------------------------------ verdict
    (out / "console.txt").write_text("\n".join(log) + "\n")
    bg = layout["configById"][THREE_D]["scene"]["backgroundColor"]
    share, saturated = fish_pixels(shots[(THREE_D, 2)], bg)
    report: dict = {"3d_scene_share": round(share, 4), "3d_saturated_pixels": saturated}
    if share < 0.02 or saturated < 50:
        failures.append(
            f"the 3D panel shows no fish ({share:.1%} scene pixels, {saturated} coloured)"
        )
    for pid in PLOTS:
        colors = [s["color"] for s in layout["configById"][pid]["paths"]]
        extent = series_extent(shots[(pid, 2)], colors)
        moved = _changed(shots[(pid, 1)], shots[(pid, 2)])
        report[f"{pid}_extent"], report[f"{pid}_moved"] = round(extent, 3), moved
        if extent < 0.1 or not moved:
            failures.append(f"{pid} stays flat (series span {extent:.0%} of it, moved: {moved})")
    errors = [x for x in log if x.startswith(("console.error", "pageerror"))]
    alerts_logged = [x for x in log if "Player alert" in x and "severity: info" not in x]
    warnings = [x for x in log if x.startswith("console.warn") and not BENIGN.search(x)]
    badge = re.sub(r"\D", "", alerts)
    report.update(errors=errors, alerts=alerts_logged, alerts_tab=alerts, other_warnings=warnings)
    if errors:
        failures.append(f"the page logged {len(errors)} error(s): {errors[0][:200]}")
    if alerts_logged or badge:
        failures.append(f"the page shows alerts: {alerts_logged[:1] or alerts!r}")
    for (pid, round_), path in shots.items():
        if round_ == 2:
            shutil.copy(path, out / f"{pid.replace('!', '_')}.png")
    shutil.copy(out / "page_2.png", out / "page.png")
    report["failures"] = failures
    (out / "report.json").write_text(json.dumps(report, indent=2) + "\n")
    print(json.dumps(report, indent=2))
    for f in failures:
        print(f"viewer-check: FAILED: {f}", file=sys.stderr)
    print(
        f"viewer-check: screenshots in {out}/ (page.png, 3D_fish.png, Plot_*.png)", file=sys.stderr
    )
    return 1 if failures else 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="viewer_check", description=__doc__.split("\n")[0])
    parser.add_argument("-o", "--output", default=str(REPO / "out" / "viewer"), help="screenshots")
    parser.add_argument("--config", help="params directory (default: the repository's)")
    parser.add_argument("--standin", action="store_true", help="the stand-in water (no wake)")
    parser.add_argument("--duration", type=float, default=400.0, help="sim time the twin runs, s")
    parser.add_argument("--settle", type=float, default=40.0, help="wait before the shots, s")
    parser.add_argument("--interval", type=float, default=5.0, help="between the two shots, s")
    parser.add_argument("--chromium", default=os.environ.get("CHROMIUM", "/usr/bin/chromium"))
    parser.add_argument("--domain-id", type=int, help="ROS_DOMAIN_ID (default: the environment's)")
    args = parser.parse_args(argv)
    web = os.environ.get("LICHTBLICK_WEB")
    if not web:
        print(
            "viewer-check: skipped: LICHTBLICK_WEB is not set (the directory of a Lichtblick "
            "web build, its web/ with index.html; see README, 'Open the twin in Lichtblick')",
            file=sys.stderr,
        )
        return 0
    if not (Path(web) / "index.html").is_file():
        print(f"viewer-check: error: {web}/index.html not found (LICHTBLICK_WEB)", file=sys.stderr)
        return 2
    if not Path(args.chromium).is_file():
        print(
            f"viewer-check: error: no Chromium at {args.chromium} (apt-get install -y chromium, "
            "or set CHROMIUM)",
            file=sys.stderr,
        )
        return 2
    try:
        import playwright  # noqa: F401
    except ImportError:
        print(
            "viewer-check: error: playwright is not installed (pip install -e '.[viewer]')",
            file=sys.stderr,
        )
        return 2
    return check(args, Path(web))


if __name__ == "__main__":
    sys.exit(main())
