"""Launcher and supervisor of the ROS twin (there is no ``launch_ros`` wheel).

``launch_twin(...)`` starts the pump, dynamics and hydro nodes (and the recorder with
``record``), each as its own OS process ``fishtail-twin node NAME`` by default or all in
this process on one SingleThreadedExecutor (``composed=True``). It then:

1. waits until the graph is up: every node discovered, every handshake topic with its
   publisher and subscriber, and the launcher's own subscriptions matched; no fixed
   sleeps, only ``spin_once`` with a deadline;
2. starts sim time by publishing ``run_until`` (the dynamics node advances it, lockstep or
   real time) and follows the run on ``hydro/wrench`` (the last message of each step);
3. ends at ``duration_s`` of sim time, on SIGINT/SIGTERM (forwarded to the nodes as
   SIGINT), or when a node dies: it names the node, prints its last log lines, stops the
   others (SIGINT, then SIGKILL after ``stop_timeout_s``) and returns a failed result.
   Fast DDS shared memory left by killed processes is cleaned up.

:class:`TwinLaunch` is the same machinery step by step (``start``, ``run_until``,
``stop``) for tests and scripts that act on the twin while it runs.

Size: about 540 lines, over the project's ~400, because :class:`TwinLaunch` is one state
machine (start -> run -> stop, with failure and signal paths through all three) whose
steps share the processes, the rclpy context and the result; what stands apart is
already out (the launcher node and graph check, ``launch_graph``; the result,
``launch_result``; timing read-back, ``timing``; processes, ``processes``; logs,
``launch_logs``; config variants, :func:`fishtail_twin.config.config_variant`).
"""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any

from fishtail_twin.config import TwinConfig, load_config
from fishtail_twin.core.cycles import whole_cycles
from fishtail_twin.errors import InputError, SimulationError
from fishtail_twin.ros.env import ros_environment
from fishtail_twin.ros.launch_logs import LaunchLogs
from fishtail_twin.ros.launch_result import LaunchResult
from fishtail_twin.ros.pacing import LagMonitor
from fishtail_twin.ros.processes import NodeProcesses, NodeStatus, SignalLatch, log_tail
from fishtail_twin.ros.registry import TIME_MODES, TWIN_NODES, params_files
from fishtail_twin.ros.timing import physics_split, read_back, report_lines

__all__ = ["NodeStatus", "LaunchResult", "TwinLaunch", "launch_twin", "TWIN_NODES"]

#: Least time the recorder gets to drain and finish its bag at a stop, s (its drain takes
#: at most 0.5 s; start-up imports make a loaded machine slower).
RECORDER_GRACE_S = 3.0


def _check_duration(sim_time_s: float) -> None:
    if not (math.isfinite(sim_time_s) and sim_time_s > 0):
        raise InputError(f"--duration must be a finite time > 0 s, got {sim_time_s!r}")


class TwinLaunch:
    """The launched twin, step by step. Use as a context manager (``stop`` on exit).

    Args:
        config_dir: params-file directory (default: the repository's ``msgs_config/``).
        mode: ``lockstep`` or ``realtime``.
        composed: run the three nodes in this process on one executor.
        record: bag path; starts ``fishtail-twin node recorder`` with ``-o PATH -a``.
        foxglove: start the Foxglove bridge (``fishtail-twin node foxglove``) too; its
            URL is ``result.foxglove_url`` once the graph is up.
        foxglove_host, foxglove_port: its interface and port (default: ``foxglove.yaml``;
            port 0: any free port).
        domain_id: ROS_DOMAIN_ID for every process (default: the environment's).
        node_args: extra ROS arguments per node name, e.g. ``{"pump": ["-p", "x:=1.0"]}``.
        free: free swimming (the dynamics node's ``mode: free``, odometry on ``odom``).
        sensors: the sensors stage (``sensors.yaml``; :mod:`fishtail_twin.ros.sensors`).
        follow: the robot's pressure topic: the twin follows it in real time (the follow
            node in the pump's place, :mod:`fishtail_twin.ros.follow_node`).
        follow_map: NAME -> the robot's topic of each measurement to publish a residual
            of (``joint_states``, ``wrench``, ``imu``).
        follow_timeout_s: how long, once the twin is up, to wait for the robot's first
            pressure sample before giving up.
        collect: topic names whose raw payloads are kept in ``result.messages``.
        log_dir: where the node logs go (default: a new directory under ROS_LOG_DIR or
            ~/.ros/log; the newest 5 such are kept, see :mod:`.launch_logs`).
        startup_timeout_s: deadline for the graph to come up.
        stall_timeout_s: a run that makes no sim-time progress this long fails.
        stop_timeout_s: time a node gets to exit on SIGINT before SIGKILL after another
            node died; then the recorder gets at least ``RECORDER_GRACE_S`` to finish its
            bag (the failure exit stays within about 4 s, usually 1-2 s).
        shutdown_timeout_s: the same for a normal stop (end of run, Ctrl-C).
        echo: print a dead node's last log lines on stderr.
    """

    def __init__(
        self,
        config_dir: str | os.PathLike | None = None,
        *,
        mode: str = "lockstep",
        composed: bool = False,
        record: str | os.PathLike | None = None,
        foxglove: bool = False,
        foxglove_host: str | None = None,
        foxglove_port: int | None = None,
        domain_id: int | None = None,
        node_args: dict[str, Sequence[str]] | None = None,
        free: bool = False,
        sensors: bool = False,
        follow: str | None = None,
        follow_map: dict[str, str] | None = None,
        follow_timeout_s: float = 300.0,
        collect: Sequence[str] = (),
        log_dir: str | os.PathLike | None = None,
        startup_timeout_s: float = 30.0,
        stall_timeout_s: float = 30.0,
        stop_timeout_s: float = 0.7,
        shutdown_timeout_s: float = 5.0,
        echo: bool = True,
    ):
        if mode not in TIME_MODES:
            raise InputError(f"--mode must be one of {list(TIME_MODES)}, got {mode!r}")
        if domain_id is not None and not 0 <= int(domain_id) <= 101:
            raise InputError(f"--domain-id must be in 0..101 (Fast DDS ports), got {domain_id}")
        self.cfg: TwinConfig = load_config(config_dir)
        self.mode = mode
        self.composed = composed
        self.record = record
        self.foxglove = foxglove
        self.foxglove_params = [
            f"{k}:={v}"
            for k, v in (("host", foxglove_host), ("port", foxglove_port))
            if v is not None
        ]
        self.domain_id = domain_id
        self.node_args = {k: list(v) for k, v in (node_args or {}).items()}
        self.free = free  # free swimming: the dynamics node's mode: free
        if free and self.cfg.hydro.free_stream_speed_m_s != 0.0:
            raise InputError(
                "--free needs hydro.yaml free_stream_speed_m_s = 0 (the fish's own motion is "
                f"the flow), got {self.cfg.hydro.free_stream_speed_m_s:g} m/s"
            )
        if free:
            self.node_args.setdefault("dynamics", []).extend(["-p", "mode:=free"])
        self.follow = follow
        self.follow_timeout_s = follow_timeout_s
        self._waiting_for_robot = False
        self.twin_nodes = TWIN_NODES
        self._residual_topics: list[str] = []
        if follow is not None:
            self._follow_args(follow, follow_map or {}, free)
        self.sensors = None  # the sensors stage's config when it is on
        if sensors:
            from fishtail_twin.config import load_named_section

            self.sensors = load_named_section("sensors", self.cfg.directory)
            # the hydro node's sensor is the load cell at the clamp: not on a free fish
            for name in ("pump", "dynamics") if free else self.twin_nodes:
                self.node_args.setdefault(name, []).extend(["-p", "sensors:=true"])
        self.collect = list(collect)
        # Under ROS_LOG_DIR (else ~/.ros/log), the newest 5 launches kept (launch_logs.py).
        self._logs = LaunchLogs(log_dir)
        self.log_dir = self._logs.path
        self.startup_timeout_s = startup_timeout_s
        self.stall_timeout_s = stall_timeout_s
        self.stop_timeout_s = stop_timeout_s
        self.shutdown_timeout_s = shutdown_timeout_s
        self.echo = echo
        self.env = ros_environment(domain_id)
        self.env["ROS_LOG_DIR"] = str(self.log_dir)
        self._procs = NodeProcesses()
        self.result = LaunchResult(
            mode=self.mode, composed=composed, nodes=self._procs.status, log_dir=str(self.log_dir)
        )
        # rclpy objects, made by start(): Context, SingleThreadedExecutor, LauncherNode
        self._ctx: Any = None
        self._executor: Any = None
        self._node: Any = None
        self._inproc: dict[str, Any] = {}  # composed mode: the nodes by name
        self._param_clients: dict[str, Any] = {}  # set_parameters: node name -> client
        self._done_ns: int = -1  # the launcher node's progress, once it is gone
        self._done_thrust: list[tuple[int, float]] = []
        # Real time, as the launcher sees it (the wrench of a step comes one hydro solve
        # after the state): a lag over two steps that lasts is reported.
        self._lag = LagMonitor(threshold_s=2.0 * self.cfg.chain.dt_s)
        self._latch = SignalLatch()
        self._t_run0 = 0.0
        self._t_paused = 0.0
        self._started = False

    # ------------------------------------------------------------------ context manager
    def __enter__(self) -> TwinLaunch:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.stop()

    # ------------------------------------------------------------------ start
    @property
    def procs(self) -> dict[str, Any]:
        """The node processes (``subprocess.Popen``) by node name."""
        return self._procs.procs

    def _spawn(self, name: str, extra: list[str]) -> None:
        cmd = [sys.executable, "-m", "fishtail_twin", "node", "--config", self.cfg.directory, name]
        cmd += extra if name == "recorder" else ["--ros-args", *extra]
        self._procs.spawn(name, cmd, self.log_dir / f"{name}.log", self.env)

    def _follow_args(self, topic: str, mapping: dict[str, str], free: bool) -> None:
        """``launch --follow``: the follow node's parameters; sim time in real time."""
        from fishtail_twin.ros.registry import FOLLOW_NODES
        from fishtail_twin.ros.sensors import RESIDUAL_NAMES

        if not topic.startswith("/"):
            raise InputError(f"--follow {topic}: expected an absolute topic name (/robot/...)")
        for name in mapping:
            if name not in RESIDUAL_NAMES:
                raise InputError(
                    f"--map {name}=...: a residual needs NAME in {list(RESIDUAL_NAMES)}"
                )
        self.twin_nodes = FOLLOW_NODES
        self.mode = "realtime"
        ns = self.cfg.topics.namespace
        self._residual_topics = [
            f"{ns.rstrip('/')}/residual/{g}"
            for g in mapping
            if (g != "imu" or free) and (g != "wrench" or not free)
        ]
        items = [f"{k}={v}" for k, v in mapping.items()] or [""]
        args = ["-p", f"input_topic:={topic}", "-p", f"residuals:={items!r}"]
        if free:
            args += ["-p", "mode:=free"]
        self.node_args.setdefault("follow", []).extend(args)

    def _node_extra(self, name: str) -> list[str]:
        extra = list(self.node_args.get(name, []))
        if name == "dynamics":
            extra = ["-p", f"time_mode:={self.mode}", *extra]
        return extra

    def start(self) -> float:
        """Start every node and wait until the graph is up; returns the start-up time, s.

        Raises:
            SimulationError: if a node dies or the graph is not up by the deadline (the
                nodes are stopped first).
        """
        import rclpy
        from rclpy.context import Context
        from rclpy.signals import SignalHandlerOptions

        from fishtail_twin.ros.spin import make_executor

        t0 = time.monotonic()
        self._latch.__enter__()
        os.environ.update(
            {
                k: v
                for k, v in self.env.items()
                if k.startswith(("ROS_", "FAST")) and k != "ROS_LOG_DIR"
            }
        )
        try:
            for name in [] if self.composed else self.twin_nodes:
                self._spawn(name, self._node_extra(name))
            if self.record is not None:
                self._spawn("recorder", ["-o", str(self.record), "-a"])
            if self.foxglove:
                params = [a for p in self.foxglove_params for a in ("-p", p)]
                self._spawn("foxglove", [*params, *self.node_args.get("foxglove", [])])
            self._ctx = Context()
            rclpy.init(
                args=self._composed_args() if self.composed else None,
                context=self._ctx,
                domain_id=self.domain_id,
                signal_handler_options=SignalHandlerOptions.NO,
            )
            self._executor = make_executor(self._ctx)
            if self.composed:
                self._start_composed()
            self._make_launcher_node()
            self._wait_for_graph(t0 + self.startup_timeout_s)
            self._procs.note_shm()
        except BaseException:
            self.stop()
            raise
        self.result.startup_s = time.monotonic() - t0
        return self.result.startup_s

    def _composed_args(self) -> list[str]:
        args = ["--ros-args"]
        for f in params_files(self.twin_nodes, self.cfg.directory):
            args += ["--params-file", f]
        args += ["-p", f"time_mode:={self.mode}"]
        for name in self.twin_nodes:
            args += self.node_args.get(name, [])
        return args

    def _start_composed(self) -> None:
        from fishtail_twin.ros.dynamics_node import DynamicsNode
        from fishtail_twin.ros.follow_node import FollowNode
        from fishtail_twin.ros.hydro_node import HydroNode
        from fishtail_twin.ros.pump_node import PumpNode

        ns = self.cfg.topics.namespace
        makers = {
            "follow": lambda: FollowNode(self.cfg, ns, context=self._ctx),
            "pump": lambda: PumpNode(ns, self.cfg, context=self._ctx),
            "dynamics": lambda: DynamicsNode(ns, self.cfg, context=self._ctx),
            "hydro": lambda: HydroNode(self.cfg, ns, context=self._ctx),
        }
        for name in self.twin_nodes:
            node = makers[name]()
            self._inproc[name] = node
            self._executor.add_node(node)
            self.result.nodes[name] = NodeStatus(name=name, pid=os.getpid())

    def _make_launcher_node(self) -> None:
        from fishtail_twin.ros.launch_graph import LauncherNode

        extra: list[str] = []
        if self.sensors is not None:
            from fishtail_twin.ros.sensors import sensor_topics

            extra = sensor_topics(self.sensors, self.free)
        extra += self._residual_topics
        robot = [self.follow] if self.follow is not None else []
        self._node = LauncherNode(
            self.cfg,
            self.collect,
            self.result.messages,
            self.free,
            extra,
            robot,
            context=self._ctx,
        )
        self._executor.add_node(self._node)

    def _wait_for_graph(self, deadline: float) -> None:
        wanted_nodes = set(self.twin_nodes) | ({"recorder"} if self.record is not None else set())
        wanted_nodes |= {"foxglove"} if self.foxglove else set()
        missing = "nodes"
        while time.monotonic() < deadline:
            self._check_alive()
            if not self.result.ok:
                raise SimulationError(self.result.message)
            if self._latch.signum:
                raise SimulationError("interrupted while waiting for the graph")
            self._executor.spin_once(timeout_sec=0.05)
            foxglove_ready = not self.foxglove or self._foxglove_listening()
            found = self._node.missing(wanted_nodes, self.record is not None, foxglove_ready)
            if found is None:
                return
            if self.follow is not None and found == f"topics ['{self.follow} (no message yet)']":
                # the twin is up; the robot may come later: wait for it (at most
                # follow_timeout_s), saying so once
                if not self._waiting_for_robot:
                    self._waiting_for_robot = True
                    deadline = max(deadline, time.monotonic() + self.follow_timeout_s)
                    if self.echo:
                        print(
                            f"fishtail-twin launch: the twin is up; waiting for the robot's "
                            f"pressure on {self.follow}",
                            file=sys.stderr,
                            flush=True,
                        )
            missing = found
        if self.echo:
            for name, st in self.result.nodes.items():
                if st.log:
                    lines = log_tail(st.log, 5)
                    print(f"--- last {len(lines)} log lines of {name} ---", file=sys.stderr)
                    sys.stderr.writelines(lines)
        raise SimulationError(
            f"the twin's graph was not up after {self.startup_timeout_s:g} s: missing {missing}"
        )

    def _foxglove_listening(self) -> bool:
        """Whether the bridge printed its URL (``[foxglove] listening on ws://...``)."""
        import re

        if self.result.foxglove_url is None:
            log = self.result.nodes["foxglove"].log
            for line in log_tail(log, 50):
                m = re.search(r"\[foxglove\] listening on (ws://\S+)", line)
                if m:
                    self.result.foxglove_url = m.group(1)
        return self.result.foxglove_url is not None

    # ------------------------------------------------------------------ run
    def run_until(
        self, sim_time_s: float, on_progress: Callable[[float], None] | None = None
    ) -> LaunchResult:
        """Advance sim time to ``sim_time_s`` (supervising the nodes); returns the result.

        ``on_progress(t)`` is called with the latest sim time each time it advances.
        """
        from std_msgs.msg import Float64

        _check_duration(sim_time_s)
        dt_ns = int(round(self.cfg.chain.dt_s * 1e9))
        target_ns = (int(round(sim_time_s * 1e9)) // dt_ns) * dt_ns
        if not self._started:
            self._started = True
            self._t_run0 = time.monotonic()
        else:  # a pause between two run_until calls counts neither as run time nor as lag
            self._t_run0 += time.monotonic() - self._t_paused
        self._lag.anchor = self._t_run0
        self._node.run_pub.publish(Float64(data=target_ns * 1e-9))
        last_seen, last_change = self._last_ns, time.monotonic()
        end = last_change
        while self.result.ok:
            if self._latch.signum:
                self.result.interrupted = True
                self.result.message = f"interrupted by signal {self._latch.signum}"
                break
            self._check_alive()
            if not self.result.ok:
                break
            self._spin_once()
            if self._last_ns != last_seen:
                last_seen, last_change = self._last_ns, time.monotonic()
                if self.mode == "realtime":
                    self._check_lag(last_change)
                if on_progress is not None:
                    on_progress(self._last_ns * 1e-9)
            elif time.monotonic() - last_change > self.stall_timeout_s:
                self._fail(None, f"no sim-time progress for {self.stall_timeout_s:g} s")
                break
            if self._last_ns >= target_ns:
                end = time.monotonic()  # the drain below is not run time
                if self.mode == "realtime":
                    self._warn_lag(self._lag.finish(self._last_ns * 1e-9))
                self._drain()
                break
        self._t_paused = end if self._last_ns >= target_ns else time.monotonic()
        self._summarize()
        return self.result

    def _check_lag(self, now: float) -> None:
        """Real time: how far sim time is behind the wall clock; warn when it lasts."""
        self._warn_lag(self._lag.observe(self._last_ns * 1e-9))
        self.result.max_lag_s = self._lag.stats.max_lag_s
        self.result.lag_reports = self._lag.stats.reports

    def _warn_lag(self, report: str | None) -> None:
        if report is not None:
            self.result.lag_reports = self._lag.stats.reports
            if self.echo:
                print(f"fishtail-twin launch: warning: {report}", file=sys.stderr, flush=True)

    def _drain(self) -> None:
        """Take what the collect subscriptions still have in flight: spin until two
        consecutive 50 ms waits bring no new message (the twin is paused at the run limit,
        so nothing new is produced)."""
        if not self.collect:
            return
        quiet = 0
        while quiet < 2:
            before = self._node.collected
            self._spin_once()
            quiet = quiet + 1 if self._node.collected == before else 0

    def _spin_once(self) -> None:
        try:
            self._executor.spin_once(timeout_sec=0.05)
        except Exception as exc:  # a composed node's callback raised
            if not self.composed:
                raise
            self._fail("composed", f"a node callback raised {type(exc).__name__}: {exc}")

    def _check_alive(self) -> None:
        name = self._procs.first_dead()
        if name is not None:
            self._fail(name, f"node '{name}' died (exit code {self.result.nodes[name].exit_code})")

    def _fail(self, name: str | None, message: str) -> None:
        self.result.ok = False
        self.result.failed_node = name
        self.result.message = message
        if self.echo:
            print(f"fishtail-twin launch: {message}", file=sys.stderr)
            if name in self.result.nodes and self.result.nodes[name].log:
                lines = log_tail(self.result.nodes[name].log)
                print(f"--- last {len(lines)} log lines of {name} ---", file=sys.stderr)
                sys.stderr.writelines(lines)
        self.stop(self.stop_timeout_s)

    def _summarize(self) -> None:
        r = self.result
        r.wall_time_s = self._t_paused - self._t_run0 if self._started else 0.0
        r.sim_time_s = max(self._last_ns, 0) * 1e-9
        dt_ns = int(round(self.cfg.chain.dt_s * 1e9))
        r.steps = max(self._last_ns, 0) // dt_ns
        r.real_time_factor = r.sim_time_s / r.wall_time_s if r.wall_time_s > 0 else 0.0
        r.mean_thrust_n, r.mean_thrust_window_s = self._mean_thrust()

    def _mean_thrust(self) -> tuple[float | None, list[float]]:
        """Mean thrust over the whole pump cycles after the start-up ramp (or all samples)."""
        if not self._thrust:
            return None, []
        pump = self.cfg.pump
        t_end = self._thrust[-1][0] * 1e-9
        t0, t1, cycles = whole_cycles(t_end, pump.frequency_hz, math.ceil(pump.ramp_cycles))
        if cycles < 1:
            t0, t1 = 0.0, t_end
        sel = [f for ns, f in self._thrust if t0 - 1e-12 < ns * 1e-9 <= t1 + 1e-12]
        if not sel:
            sel = [f for _, f in self._thrust]
        return sum(sel) / len(sel), [t0, t1]

    @property
    def _last_ns(self) -> int:
        """The latest sim time seen, ns (-1 before the first step)."""
        return self._node.last_ns if self._node is not None else self._done_ns

    @property
    def _thrust(self) -> list[tuple[int, float]]:
        return self._node.thrust if self._node is not None else self._done_thrust

    @property
    def node(self) -> Any:
        """The launcher's own rclpy node (for graph queries and clients)."""
        return self._node

    def wait_for(self, condition: Callable[[], bool], timeout_s: float, what: str) -> None:
        """Spin the launcher until ``condition()`` holds; SimulationError after the deadline."""
        deadline = time.monotonic() + timeout_s
        while not condition():
            self._check_alive()
            if not self.result.ok or time.monotonic() > deadline:
                raise SimulationError(f"timed out after {timeout_s:g} s waiting for {what}")
            self._executor.spin_once(timeout_sec=0.05)

    def set_parameters(self, node: str, values: dict[str, Any], timeout_s: float = 10.0) -> Any:
        """Set parameters of a twin node through its parameter services (rclpy's
        ``AsyncParameterClient``, as ``examples/thrust_controller.py`` does).

        Args:
            node: node name (``pump``, ...), in the twin's namespace.
            values: parameter name -> value.
            timeout_s: deadline for the service to appear and answer.

        Returns:
            The list of ``rcl_interfaces/msg/SetParametersResult`` (``successful``,
            ``reason``), one per parameter.
        """
        from rclpy.parameter import Parameter
        from rclpy.parameter_client import AsyncParameterClient

        name = f"{self.cfg.topics.namespace}/{node}"
        # One client per node, kept: its service clients go with the launcher's node.
        client = self._param_clients.get(name)
        if client is None:
            client = self._param_clients[name] = AsyncParameterClient(self._node, name)
        if not client.wait_for_services(timeout_sec=timeout_s):
            raise SimulationError(f"the parameter services of {name} are not available")
        future = client.set_parameters([Parameter(k, value=v) for k, v in values.items()])
        self.wait_for(future.done, timeout_s, f"{name} to set its parameters")
        return future.result().results

    # ------------------------------------------------------------------ stop
    def stop(self, timeout_s: float | None = None) -> LaunchResult:
        """Stop every node (SIGINT, then SIGKILL after ``timeout_s``, default
        ``shutdown_timeout_s``), shut rclpy down; idempotent."""
        grace = self.shutdown_timeout_s if timeout_s is None else timeout_s
        if self._inproc and self._ctx is not None and self._ctx.ok():
            from fishtail_twin.ros.spin import flush_publishers

            for node in self._inproc.values():  # as each node process does at its stop
                flush_publishers(node)
        # The recorder always gets the time to drain and finish its bag (a SIGKILL would
        # leave it unindexed), even when a dead node makes the others' stop hurried.
        last_grace = max(grace, RECORDER_GRACE_S)
        self._procs.stop(grace, last=("recorder", "foxglove"), last_grace_s=last_grace)
        record = self.record
        if record is not None and "recorder" in self._procs.procs and not self.result.recording:
            from fishtail_twin.ros.expected import recording_summary

            complete = self.result.ok and not self.result.interrupted
            # following a robot, the residuals' counts follow the robot's samples
            steps = self.result.steps if complete and self.follow is None else None
            self.result.recording = recording_summary(
                record, self.cfg, steps, self.free, self.sensors
            )
        for name, st in self.result.nodes.items():
            if st.log and st.physics_calls is None:
                read_back(self.result, name, "".join(log_tail(st.log, 50)))
        for name, node in self._inproc.items():
            read_back(self.result, name, "\n".join(report_lines(node)))
            node.destroy_node()
            self.result.nodes[name].status = "stopped"
        self._inproc = {}
        physics_split(self.result, lockstep=self.mode == "lockstep")
        if self._node is not None:
            self._done_ns, self._done_thrust = self._node.last_ns, self._node.thrust
            self._node.destroy_node()
            self._node = None
        if self._ctx is not None:
            import rclpy

            rclpy.try_shutdown(context=self._ctx)
            if self._executor is not None:
                self._executor.shutdown(timeout_sec=0)
                self._executor = None
            # Destroy the participant now, not whenever the context is garbage-collected:
            # it maps the other processes' shared memory.
            self._ctx.destroy()
            self._ctx = None
        if self._procs.any_killed():
            self._procs.remove_shm_of_killed()  # again, now this process's participant is gone
        self._latch.__exit__()
        self._logs.release()
        return self.result


def launch_twin(
    config_dir: str | os.PathLike | None = None,
    duration_s: float = 5.0,
    *,
    on_progress: Callable[[float], None] | None = None,
    on_start: Callable[[LaunchResult], None] | None = None,
    **options: Any,
) -> LaunchResult:
    """Launch the twin, run ``duration_s`` of sim time, stop it and return the summary.

    ``options`` are :class:`TwinLaunch`'s keyword arguments (``mode``, ``composed``,
    ``record``, ``domain_id``, ``node_args``, ``collect``, timeouts ...). A node that dies
    gives ``result.ok = False`` with ``result.failed_node`` set (its last log lines are
    printed on stderr); SIGINT/SIGTERM give ``result.interrupted``. ``on_start(result)``
    is called once the graph is up, just before sim time starts; ``on_progress(t)`` as
    sim time advances.
    """
    _check_duration(duration_s)
    with TwinLaunch(config_dir, **options) as twin:
        try:
            twin.start()
        except SimulationError as exc:
            twin.result.ok = False
            twin.result.message = str(exc)
            if twin.result.failed_node is None:
                twin.stop()
            return twin.result
        if twin.result.ok:
            if on_start is not None:
                on_start(twin.result)
            twin.run_until(duration_s, on_progress)
        twin.stop()
        return twin.result
