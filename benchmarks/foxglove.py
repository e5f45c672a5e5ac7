"""Benchmark ``foxglove``: does a connected Foxglove client slow the launched twin?

One launched twin (default config, panel method, lockstep) with the Foxglove bridge, run
in alternating segments of equal sim time: no client connected, then a client (the
protocol client of :mod:`fishtail_twin.ros.foxglove.client`) subscribed to every channel
(all topics, the scene and the transforms) and reading everything, then no client again,
and so on, ending with no client. Both conditions share the run; each client segment is
compared with the mean of the no-client segments just before and after it, which cancels
slow drifts of the machine's load, and the result is the median of those ratios. The
bridge subscribes to ROS topics only while a client wants them, so "no client" is the
twin plus an idle bridge process.
"""

from __future__ import annotations

import os
import statistics
import tempfile
from functools import partial
from pathlib import Path

from fishtail_twin.ros.launch import TwinLaunch

NAME = "foxglove"


def _cpu_s(pid: int) -> float:
    """User + system CPU time of a process so far, s (``/proc/PID/stat``)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _segment(twin: TwinLaunch, until: float) -> tuple[float, float, float]:
    """Run to ``until`` s of sim time; (sim s, wall s, bridge CPU s) of this segment."""
    before_sim, before_wall = twin.result.sim_time_s, twin.result.wall_time_s
    pid = twin.procs["foxglove"].pid
    cpu0 = _cpu_s(pid)
    res = twin.run_until(until)
    if not res.ok:
        raise RuntimeError(res.message)
    return res.sim_time_s - before_sim, res.wall_time_s - before_wall, _cpu_s(pid) - cpu0


def _bridge_subscribed(twin: TwinLaunch, names: set[str]) -> bool:
    """Whether the bridge node has a subscription on every topic of ``names``."""
    return all(
        any(i.node_name == "foxglove" for i in twin.node.get_subscriptions_info_by_topic(n))
        for n in names
    )


def _bridge_unsubscribed(twin: TwinLaunch, names: set[str]) -> bool:
    """Whether the bridge node has dropped its subscription on every topic of ``names``."""
    return not any(_bridge_subscribed(twin, {n}) for n in names)


def run(quick: bool = False) -> str:
    import json

    from fishtail_twin.ros.foxglove.client import FoxgloveClient
    from fishtail_twin.ros.foxglove.layout import DEFAULT_PATH, layout_topics

    seg = 1.0 if quick else 2.0
    rounds = 1 if quick else 4
    kinds = ("layout", "all channels")
    # what the app subscribes to with the layout: its panels' topics (the raw markers are
    # hidden in its 3D panel) and the transforms, which the 3D panel always takes
    layout = layout_topics(json.loads(DEFAULT_PATH.read_text()))
    layout = (layout - {"/fishtail/hydro/markers"}) | {"/fishtail/foxglove/transforms"}
    domain = 1 + os.getpid() % 100
    load0 = os.getloadavg()
    rtf: dict[str, list[float]] = {"no client": [], **{k: [] for k in kinds}}
    cpu: dict[str, list[float]] = {k: [] for k in rtf}  # bridge CPU s per sim s
    received = dict.fromkeys(kinds, 0)
    sources = {"/fishtail/foxglove/scene": "/fishtail/hydro/markers"}
    with tempfile.TemporaryDirectory(prefix="fishtail_bench_fox_") as tmp:
        with TwinLaunch(
            foxglove=True, foxglove_port=0, domain_id=domain, log_dir=Path(tmp)
        ) as twin:
            twin.start()
            t = 0.5
            _segment(twin, t)  # warm-up: numba cache load, first steps

            def measure(kind: str) -> None:
                nonlocal t
                t += seg
                sim, wall, c = _segment(twin, t)
                rtf[kind].append(sim / wall)
                cpu[kind].append(c / sim)

            measure("no client")
            url = twin.result.foxglove_url
            assert url is not None
            for _ in range(rounds):
                for kind in kinds:
                    client = FoxgloveClient(url)
                    offered = set(client.got.channels)
                    topics = sorted(offered if kind == "all channels" else layout & offered)
                    client.subscribe(topics)
                    ros = {sources.get(n, n) for n in topics if n.startswith("/fishtail/hydro")}
                    twin.wait_for(partial(_bridge_subscribed, twin, ros), 20.0, "subs")
                    measure(kind)
                    received[kind] += sum(len(v) for v in client.got.messages.values())
                    client.close()
                    twin.wait_for(
                        partial(_bridge_unsubscribed, twin, ros),
                        20.0,
                        "the bridge to unsubscribe",
                    )
                    measure("no client")
            res = twin.stop()
        log = Path(res.nodes["foxglove"].log).read_text(errors="replace")
    stats = [line for line in log.splitlines() if line.startswith("[foxglove] forwarded")]
    load1 = os.getloadavg()
    med = {k: statistics.median(v) for k, v in rtf.items()}
    free = rtf["no client"]
    lines = [
        "Launched twin (default config, panel method, lockstep) with the Foxglove bridge, in "
        f"one run: segments of {seg:g} s sim time without a client, alternating with a "
        "client subscribed to the layout's channels (`foxglove/fishtail.json`: wrench, "
        "pressure, joint states, scene, transforms) or to every channel (all topics, scene, "
        "transforms), reading all it gets. Each client segment is compared with the mean "
        "of the no-client segments just before and after it.",
        "",
        "| segment | RTF per segment | median RTF | RTF / neighbours' (median) "
        "| bridge CPU s per sim s (median) |",
        "|---|---|---|---|---|",
    ]
    ratios: dict[str, list[float]] = {}
    for k in rtf:
        if k == "no client":
            rel = "-"
        else:
            # client segment j of kind k sits between no-client segments idx and idx + 1
            offset = kinds.index(k)
            ratios[k] = [
                c / (0.5 * (free[j * 2 + offset] + free[j * 2 + offset + 1]))
                for j, c in enumerate(rtf[k])
            ]
            rel = f"**{statistics.median(ratios[k]):.2f}**"
        lines.append(
            f"| {k} | {', '.join(f'{x:.2f}' for x in rtf[k])} | {med[k]:.2f} | {rel} | "
            f"{statistics.median(cpu[k]):.3f} |"
        )
    lines += [
        "",
        "On this 2-core machine the bridge's CPU is taken from the twin's nodes (the "
        "slowdown); without a client the bridge has no ROS subscription and idles. Messages "
        f"received by the clients: {received['layout']} (layout), "
        f"{received['all channels']} (every channel). The bridge's own count at exit: "
        f"{stats[-1][len('[foxglove] ') :] if stats else 'not reported'}.",
        "",
        f"Load average {load0[0]:.1f} at the start, {load1[0]:.1f} at the end (2 cores, shared "
        "with other work: RTFs vary between runs; the ratios come from one run).",
    ]
    return "\n".join(lines)
