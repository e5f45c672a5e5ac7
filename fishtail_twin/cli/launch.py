"""``fishtail-twin launch``: run the ROS twin (pump, dynamics, hydro [+ recorder])."""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING

from fishtail_twin.cli._common import add_config_argument, print_json, stdout_to_stderr
from fishtail_twin.cli._foxglove import add_foxglove_arguments
from fishtail_twin.ros.registry import TIME_MODES

if TYPE_CHECKING:
    from fishtail_twin.ros.launch_result import LaunchResult

COMMAND = "launch"
HELP = "launch the ROS 2 twin: one process per node (or --composed), lockstep or real time"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_config_argument(parser)
    parser.add_argument(
        "--duration",
        type=float,
        default=5.0,
        metavar="SIM_SECONDS",
        help="sim time to run (default 5; Ctrl-C stops earlier)",
    )
    parser.add_argument("--record", metavar="PATH", help="record every /fishtail topic to PATH")
    parser.add_argument(
        "--mode",
        choices=TIME_MODES,
        default="lockstep",
        help="lockstep: as fast as the physics allows, deterministic (default); "
        "realtime: sim time follows the wall clock",
    )
    parser.add_argument("--composed", action="store_true", help="all nodes in this process")
    parser.add_argument(
        "--free",
        action="store_true",
        help="free swimming: the dynamics node's mode: free (swim.yaml; odometry on "
        "/fishtail/odom)",
    )
    parser.add_argument(
        "--sensors",
        action="store_true",
        help="also publish the simulated sensors of sensors.yaml (/fishtail/sensors/...)",
    )
    parser.add_argument(
        "--follow",
        metavar="TOPIC",
        help="follow a robot: its measured pressure (FluidPressure on TOPIC) drives the twin in "
        "real time, in the pump node's place",
    )
    parser.add_argument(
        "--map",
        action="append",
        default=[],
        metavar="NAME=TOPIC",
        help="with --follow: the robot's measurement NAME (joint_states, wrench, imu) on TOPIC; "
        "the twin publishes measured - predicted on /fishtail/residual/NAME",
    )
    add_foxglove_arguments(parser)
    parser.add_argument(
        "--domain-id",
        type=int,
        metavar="N",
        help="ROS_DOMAIN_ID (0..101; default: the environment's)",
    )
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from fishtail_twin.cli._foxglove import print_foxglove_url
    from fishtail_twin.ros.launch import launch_twin

    follow_map = _follow_map(args)
    bar = tqdm(
        total=round(args.duration, 6),
        unit="sim s",
        file=sys.stderr,
        disable=args.json or not sys.stderr.isatty(),
        bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} sim s [{elapsed}<{remaining}]",
    )

    def progress(t: float) -> None:
        bar.n = min(t, bar.total)
        bar.refresh()

    def started(result: LaunchResult) -> None:
        print(
            f"fishtail-twin launch: graph up in {result.startup_s:.2f} s, sim time running "
            f"({result.mode}{', composed' if result.composed else ''})",
            file=sys.stderr,
            flush=True,
        )
        if result.foxglove_url:
            print_foxglove_url(result.foxglove_url)

    # Fast DDS logs to stdout from C++; with --json keep fd 1 for the JSON alone.
    try:
        with stdout_to_stderr(args.json):
            result = launch_twin(
                args.config,
                args.duration,
                mode=args.mode,
                composed=args.composed,
                record=args.record,
                foxglove=args.foxglove,
                foxglove_host=args.foxglove_host,
                foxglove_port=args.foxglove_port,
                domain_id=args.domain_id,
                free=args.free,
                sensors=args.sensors,
                follow=args.follow,
                follow_map=follow_map,
                on_progress=progress,
                on_start=started,
            )
    finally:
        bar.close()
    if args.json:
        print_json(result.to_json())
    else:
        print("\n".join(summary_lines(result)))
    for line in warning_lines(result):
        print(f"fishtail-twin launch: warning: {line}", file=sys.stderr)
    if result.interrupted:
        return 130
    if not result.ok:
        if not args.json:
            print(f"fishtail-twin launch: error: {result.message}", file=sys.stderr)
        return 1
    return 0


def _follow_map(args: argparse.Namespace) -> dict[str, str]:
    """``--map`` items (only with ``--follow``)."""
    from fishtail_twin.errors import InputError
    from fishtail_twin.robot.recording import parse_map

    if args.map and not args.follow:
        raise InputError("--map names the robot's topics for --follow; give --follow TOPIC")
    return parse_map(args.map)


def summary_lines(result: LaunchResult) -> list[str]:
    """The human-readable summary of a :class:`~fishtail_twin.ros.launch.LaunchResult`."""
    thrust = "n/a" if result.mean_thrust_n is None else f"{result.mean_thrust_n:.5f} N"
    lines = [
        f"{result.mode}{' composed' if result.composed else ''}: "
        f"{result.sim_time_s:.3f} sim s in {result.wall_time_s:.3f} wall s "
        f"(real-time factor {result.real_time_factor:.2f}, {result.steps} steps, "
        f"start-up {result.startup_s:.2f} s), mean thrust {thrust}"
    ]
    if result.messaging_share is not None and result.physics_s_per_step is not None:
        lines.append(
            f"  physics {1e3 * result.physics_s_per_step:.2f} ms per step, "
            f"messaging {result.messaging_share:.0%} of the step"
        )
    if result.mode == "realtime":
        lines.append(f"  largest lag behind the wall clock: {result.max_lag_s:.3f} s")
    c = result.pump_commands
    if c is not None and c["received"]:
        lines.append(
            f"  pump commands: {c['received']} received, {c['clamped']} clamped to the rated "
            f"range, {c['rejected']} rejected (not finite)"
        )
    rec = result.recording
    if rec is not None:
        expected = rec["expected_messages"]
        check = ""
        if expected is not None:
            check = (
                " (all of the run's messages)"
                if rec["messages"] == expected
                else f" (a complete run has {expected})"
            )
        lines.append(
            f"  recorded {rec['messages']} messages on {rec['topics']} topics to "
            f"{rec['path']}{check}"
        )
    for name, st in result.nodes.items():
        lines.append(f"  {name:9s} pid {st.pid:<7d} {st.status} (exit {st.exit_code})")
    lines.append(f"  node logs: {result.log_dir}")
    return lines


def warning_lines(result: LaunchResult) -> list[str]:
    """What the user should not miss, for stderr (also with --json)."""
    out = []
    c = result.pump_commands
    if c is not None and (c["clamped"] or c["rejected"]):
        out.append(
            f"the pump clamped {c['clamped']} and rejected {c['rejected']} of "
            f"{c['received']} pressure commands (see {result.log_dir}/pump.log)"
        )
    rec = result.recording
    if rec is not None and rec["damage"]:
        out.append(f"the recording is damaged: {'; '.join(rec['damage'])}")
    elif rec is not None and rec["expected_messages"] not in (None, rec["messages"]):
        out.append(
            f"the recording holds {rec['messages']} messages, a complete run "
            f"{rec['expected_messages']}"
        )
    return out
