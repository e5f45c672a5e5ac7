"""Recorder throughput before it drops messages, and replay timing accuracy at 1x.

Throughput: for each offered rate, a fresh recorder process (``fishtail-twin record -a``,
default chunk size, zstd) and a flood publisher process (this module with ``--flood``:
JointState with 4 joints and WrenchStamped, alternating, reliable, depth 1000) that sends
``rate * seconds`` messages paced in 1 ms ticks and waits until all are acknowledged.
The recorder is then stopped with SIGINT and the bag counted. The sustained throughput is
the highest offered rate with nothing lost.

Replay: the committed ``bags/sample`` (the launched twin, 3 s) is replayed at ``-r 1`` into
a running recorder; the player reports the lateness of each publish against its schedule.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

NAME = "recorder"
FLOOD_TOPICS = ("/fishtail/joint_states", "/fishtail/hydro/wrench")


def _flood(rate: float, seconds: float) -> int:
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from rclpy.duration import Duration
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState

    rclpy.init()
    node = rclpy.create_node("bench_flood")
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    pubs = [node.create_publisher(JointState, FLOOD_TOPICS[0], qos),
            node.create_publisher(WrenchStamped, FLOOD_TOPICS[1], qos)]  # fmt: skip
    js = JointState()
    js.name = [f"joint_{k + 1}" for k in range(4)]
    js.position = js.velocity = js.effort = [0.1, 0.2, 0.3, 0.4]
    wr = WrenchStamped()
    wr.header.frame_id = "fish_body"
    deadline = time.monotonic() + 20
    while any(p.get_subscription_count() < 1 for p in pubs):
        if time.monotonic() > deadline:
            return 1
        time.sleep(0.01)
    total = int(rate * seconds)
    t0 = time.perf_counter()
    sent = 0
    bytes_sent = 0
    while sent < total:
        due = int((time.perf_counter() - t0) * rate) + 1
        while sent < min(due, total):
            msg = js if sent % 2 == 0 else wr
            ns = int(sent * 1e9 / rate)
            msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 1_000_000_000)
            pubs[sent % 2].publish(msg)
            sent += 1
        time.sleep(0.001)
    elapsed = time.perf_counter() - t0
    for p in pubs:
        p.wait_for_all_acked(Duration(seconds=10))
    from rclpy.serialization import serialize_message

    bytes_sent = (len(serialize_message(js)) + len(serialize_message(wr))) * total / 2
    print(json.dumps({"sent": sent, "seconds": elapsed, "bytes": bytes_sent}), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


def _bag_count(path: Path) -> int:
    from fishtail_twin.ros.bag.reader import BagReader

    return sum(t.count for t in BagReader(path).topics().values())


def _one_rate(rate: float, seconds: float, work: Path) -> dict:
    bag = work / f"flood_{int(rate)}"
    py = sys.executable
    rec = subprocess.Popen(
        [py, "-m", "fishtail_twin", "record", "-o", str(bag), "-a"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        out = subprocess.run(
            [py, "-m", "benchmarks.recorder", "--flood", str(rate), str(seconds)],
            capture_output=True,
            text=True,
            timeout=120,
        )
        rec.send_signal(signal.SIGINT)
        rec.wait(timeout=60)
    finally:
        if rec.poll() is None:
            rec.kill()
    info = json.loads(out.stdout.strip().splitlines()[-1])
    got = _bag_count(bag)
    return {
        "rate": rate,
        "sent": info["sent"],
        "got": got,
        "achieved": info["sent"] / info["seconds"],
        "mb_s": info["bytes"] / info["seconds"] / 1e6,
        "bag_mb": sum(f.stat().st_size for f in bag.glob("*.mcap")) / 1e6,
    }


SAMPLE = Path(__file__).resolve().parents[2] / "bags" / "sample"


def _replay_timing(work: Path) -> dict:
    src = SAMPLE
    py = sys.executable
    rec = subprocess.Popen(
        [py, "-m", "fishtail_twin", "record", "-o", str(work / "replay_dst"), "-a"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        out = subprocess.run(
            [py, "-m", "fishtail_twin", "replay", str(src), "--json", "--wait-for-subscribers",
             "20"],
            capture_output=True, text=True, timeout=120,
        )  # fmt: skip
        rec.send_signal(signal.SIGINT)
        rec.wait(timeout=60)
    finally:
        if rec.poll() is None:
            rec.kill()
    if out.returncode != 0:
        raise RuntimeError(f"replay failed: {out.stderr.strip()[-500:]}")
    result = json.loads(out.stdout)
    result["recorded"] = _bag_count(work / "replay_dst")
    result["messages"] = _bag_count(src)
    return result


def run(quick: bool) -> str:
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.setdefault("ROS_DOMAIN_ID", str(1 + os.getpid() % 100))  # not the users' 0
    seconds = 2.0 if quick else 5.0
    rates = [1000.0, 2000.0, 4000.0] if quick else [1000.0, 2000.0, 4000.0, 6000.0, 8000.0, 12000.0]
    rows = []
    with tempfile.TemporaryDirectory(prefix="fishtail_bench_rec_") as tmp:
        work = Path(tmp)
        for rate in rates:
            rows.append(_one_rate(rate, seconds, work))
        replay = _replay_timing(work)
    clean = [r for r in rows if r["got"] == r["sent"]]
    best = max(clean, key=lambda r: r["achieved"]) if clean else None
    lines = [
        "Recorder (`fishtail-twin record -a`, one process, SingleThreadedExecutor, raw "
        "subscriptions, zstd, 768 KiB chunks) against a flood publisher process "
        f"(JointState 4 joints + WrenchStamped, reliable), {seconds:g} s per rate:",
        "",
        "| offered msg/s | achieved msg/s | sent | recorded | lost | MB/s (CDR) | bag MB |",
        "|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r['rate']:.0f} | {r['achieved']:.0f} | {r['sent']} | {r['got']} | "
            f"{r['sent'] - r['got']} | {r['mb_s']:.3f} | {r['bag_mb']:.3f} |"
        )
    lines.append("")
    if best:
        lines.append(
            f"Sustained without loss: **{best['achieved']:.0f} msg/s, {best['mb_s']:.2f} MB/s** "
            "(the highest offered rate with nothing lost; the 2-core machine is shared, so "
            "this is a lower bound that varies run to run)."
        )
    else:
        lines.append("Every offered rate lost messages.")
    lines += [
        "",
        f"Replay of `bags/sample` at 1x ({replay['messages']} messages on 14 topics, 3 s, "
        f"into a running recorder, which recorded {replay['recorded']}): lateness against "
        "the schedule "
        f"median **{replay['lateness_median_ms']:.3f} ms**, p99 "
        f"**{replay['lateness_p99_ms']:.3f} ms**.",
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--flood", nargs=2, type=float, metavar=("RATE", "SECONDS"))
    a = ap.parse_args()
    sys.exit(_flood(*a.flood) if a.flood else 0)
