"""The twin driven by a recorded input, and what its sensors would read (no rclpy).

A recording of the robot holds its input: the measured chamber pressure, or the pump
command. :class:`Drive` is that input on the twin's time axis (s from the twin's start),
and :class:`DrivenPump` puts it in the pump's place:

* ``pressure``: p(t_k) = the recorded pressure, linearly interpolated (held before the
  first and after the last sample); the pump model and its parameters are bypassed.
* ``command``: the recorded command goes through the pump's first-order hydraulic lag
  (:class:`~fishtail_twin.core.pump.Pump` in ``mode: direct`` with the command updated at
  every step; its exponential integrator takes the command linear over the step), so
  ``pump.lag_time_constant_s`` shapes the pressure.

:func:`predict` runs the clamped twin (:class:`~fishtail_twin.core.twin.Twin`) or the
free fish (:class:`~fishtail_twin.core.swim.twin.SwimTwin`) on a drive and returns, for
each sensor asked for, what it would publish at every step, without its noise (the
deterministic part of :class:`~fishtail_twin.core.sensors.model.SensorModel`). The times
are those the ROS twin stamps them with: states at t_0..t_N (``joint_states``,
``wrench``, ``imu``), pressures at t_1..t_N (``pressure``, ``command``).
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
from collections.abc import Callable, Collection, Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from fishtail_twin.config import PumpConfig, SensorsConfig, TwinConfig
from fishtail_twin.core.pump import Pump, PumpState
from fishtail_twin.core.scenario import make_water
from fishtail_twin.core.sensors.model import SensorModel, channel_names, sensor_model
from fishtail_twin.core.sensors.signals import imu, load_cell
from fishtail_twin.core.twin import Twin
from fishtail_twin.errors import InputError, SimulationError

__all__ = ["DRIVE_KINDS", "Drive", "DrivenPump", "Prediction", "predict", "PREDICTABLE"]

#: What a recording can drive the twin with.
DRIVE_KINDS = ("pressure", "command")
#: The sensors :func:`predict` can predict (``imu`` only for the free fish, ``wrench``
#: (the load cell) and ``hydro_wrench`` (the water's force and moment) only for the
#: clamped one).
PREDICTABLE = ("pressure", "command", "joint_states", "wrench", "hydro_wrench", "imu")


@dataclass(frozen=True)
class Drive:
    """A recorded input on the twin's time axis.

    Attributes:
        kind: ``pressure`` (the chamber pressure itself) or ``command`` (before the lag).
        t: sample times, s (increasing).
        values: the samples, Pa.
    """

    kind: str
    t: np.ndarray
    values: np.ndarray

    def __post_init__(self) -> None:
        if self.kind not in DRIVE_KINDS:
            raise InputError(f"drive kind must be one of {list(DRIVE_KINDS)}, got {self.kind!r}")
        if len(self.t) < 2 or len(self.t) != len(self.values):
            raise InputError(f"a {self.kind} drive needs at least 2 samples with times")
        if not (np.all(np.isfinite(self.t)) and np.all(np.isfinite(self.values))):
            raise InputError(f"the recorded {self.kind} holds non-finite samples")
        if np.any(np.diff(self.t) <= 0):
            raise InputError(f"the recorded {self.kind}'s times must increase")

    def at(self, t: float) -> float:
        """The input at ``t`` (linear between samples, held beyond them), Pa."""
        return float(np.interp(t, self.t, self.values))


class DrivenPump(Pump):
    """A pump whose output (``pressure``) or command (``command``) is a :class:`Drive`."""

    def __init__(self, cfg: PumpConfig, state: PumpState | None, drive: Drive):
        if drive.kind == "command" and cfg.mode != "direct":
            cfg = dataclasses.replace(cfg, mode="direct")
        super().__init__(cfg, state)
        self.drive = drive

    def advance_to(self, t: float) -> float:
        """The pressure at ``t``: the recorded one, or the command at ``t`` through the lag."""
        if self.drive.kind == "pressure":
            p = self.drive.at(t)
            self.state = dataclasses.replace(self.state, t=t, command_pa=p, pressure_pa=p)
            return p
        self.command(self.drive.at(t))
        return super().advance_to(t)


@dataclass
class Prediction:
    """What each sensor would read, one entry per sensor: (times (M,), values (M, n))."""

    series: dict[str, tuple[np.ndarray, np.ndarray]]
    steps: int


def _model(
    sensors: SensorsConfig, name: str, dt: float, n: int, raw: bool, noise: bool
) -> SensorModel:
    """The model of sensor ``name`` (with its noise or not); ``raw``: the identity (no
    filter, latency, bias or noise)."""
    spec = sensors.specs()["wrench" if name == "hydro_wrench" else name]
    if not raw:
        return sensor_model(sensors, name, dt, n, noise=noise)
    identity = dataclasses.replace(spec, filter_order=0, latency_s=0.0)
    size = len(channel_names("wrench" if name == "hydro_wrench" else name, n))
    return SensorModel(identity, dt, [0.0] * size, [0.0] * size, noise=False)


def _factory(drive: Drive | None) -> Callable[[PumpConfig, PumpState], Pump]:
    if drive is None:
        return Pump

    def make(cfg: PumpConfig, state: PumpState) -> Pump:
        return DrivenPump(cfg, state, drive)

    return make


def predict(
    cfg: TwinConfig,
    sensors: SensorsConfig,
    drive: Drive | None,
    duration_s: float,
    outputs: Sequence[str],
    water: str | None = None,
    free: bool = False,
    raw: Collection[str] = (),
    noise: bool = False,
) -> Prediction:
    """Run the twin on ``drive`` for ``duration_s`` and predict the sensors ``outputs``.

    Args:
        cfg: the twin's config (its pump section matters only for a ``command`` drive).
        sensors: ``sensors.yaml`` (each output's filter, latency and bias).
        drive: the recorded input; None: the twin's own pump (``pump.yaml``), as the
            launched twin runs.
        duration_s: sim time to run.
        outputs: sensors to predict (:data:`PREDICTABLE`).
        water: ``panel``, ``standin`` or ``none`` (default: ``hydro.yaml`` ``model``).
        free: the free-swimming fish (else clamped).
        raw: outputs predicted without their sensor model (the twin's ground truth, as
            its own recordings hold it); ``hydro_wrench`` always is.
        noise: add each sensor's seeded noise: what the sensors stage publishes (the
            launched twin's ``launch --sensors``, sample for sample).

    Raises:
        InputError: an output the mode has no sensor for (``wrench`` free, ``imu`` clamped).
        SimulationError: the run diverged.
    """
    for name in outputs:
        if name not in PREDICTABLE:
            raise InputError(f"cannot predict {name!r}; expected one of {list(PREDICTABLE)}")
        if (name == "imu" and not free) or (name in ("wrench", "hydro_wrench") and free):
            mode = "free" if free else "clamped"
            raise InputError(f"the {mode} fish has no {name} sensor")
    dt = cfg.chain.dt_s
    n = cfg.chain.n_joints
    models = {
        name: _model(sensors, name, dt, n, name in raw or name == "hydro_wrench", noise)
        for name in outputs
    }
    kind = water if water is not None else cfg.hydro.model
    steps = int(round(duration_s / dt))
    if steps < 1:
        raise InputError(f"a prediction needs at least one step of {dt:g} s, got {duration_s:g} s")
    rows: dict[str, list[np.ndarray]] = {name: [] for name in outputs}
    # A measured pressure's noise may cross the chain's rated pressure: the torque is then
    # held (as documented there) without its warning in every prediction of a fit.
    with _quiet("fishtail_twin.core.chain.model"):
        if free:
            _run_free(cfg, sensors, drive, kind, steps, models, rows)
        else:
            _run_clamped(cfg, sensors, drive, kind, steps, models, rows)
    t_states = np.arange(steps + 1) * (int(round(dt * 1e9)) * 1e-9)
    series = {}
    for name in outputs:
        t = t_states[1:] if name in DRIVE_KINDS else t_states
        series[name] = (t, np.asarray(rows[name]))
    return Prediction(series, steps)


def _pump_sensors(pump: PumpState, models: dict, rows: dict) -> None:
    """The pressure and the command of a step (the pump publishes them at t_1..t_N)."""
    for name, value in (("pressure", pump.pressure_pa), ("command", pump.command_pa)):
        if name in models:
            rows[name].append(models[name].push(np.array([value])))


def _run_clamped(cfg, sensors, drive, kind, steps, models, rows) -> None:
    water = make_water(cfg, kind)
    twin = Twin(cfg, water)
    twin.pump_factory = _factory(drive)
    inertia = twin.chain.inertia
    x_cell = sensors.wrench.position_x_m
    s = twin.state
    if water is not None:  # the loads at t_0, as the twin's first step computes them
        twin.state = s = dataclasses.replace(s, loads=water.step(twin.chain.kinematics(s.chain)))
    for k in range(steps + 1):
        if k > 0:
            s = twin.step()
            _pump_sensors(s.pump, models, rows)
        if "joint_states" in models:
            rows["joint_states"].append(models["joint_states"].push(s.chain.q))
        if "wrench" in models or "hydro_wrench" in models:
            if s.loads is None:
                force = moment = np.zeros(3)
            else:
                force, moment = s.loads.force, s.loads.moment
            if "hydro_wrench" in models:
                rows["hydro_wrench"].append(models["hydro_wrench"].push(np.r_[force, moment]))
            if "wrench" in models:
                kin = twin.chain.kinematics(s.chain)
                cell = load_cell(inertia, kin, force, moment, x_cell)
                rows["wrench"].append(models["wrench"].push(cell))
        _check(rows, k)


def _run_free(cfg, sensors, drive, kind, steps, models, rows) -> None:
    from fishtail_twin.core.swim.twin import SwimTwin
    from fishtail_twin.core.swim.water import make_swim_water

    water = make_swim_water(cfg.robot, cfg.hydro, kind) if kind != "none" else None
    twin = SwimTwin(cfg, water)
    twin.pump_factory = _factory(drive)
    fish = twin.fish
    imu_cfg = sensors.imu
    s = twin.state
    for k in range(steps + 1):
        if k > 0:
            s = twin.step()
            _pump_sensors(s.pump, models, rows)
        if "joint_states" in models:
            rows["joint_states"].append(models["joint_states"].push(s.fish.q[3:]))
        if "imu" in models:
            body = fish.body_motion(s.fish)
            x = imu(body, imu_cfg.position_x_m, imu_cfg.gravity_m_s2)
            rows["imu"].append(models["imu"].push(x))
        _check(rows, k)


@contextlib.contextmanager
def _quiet(name: str) -> Iterator[None]:
    log = logging.getLogger(name)
    level = log.level
    log.setLevel(logging.ERROR)
    try:
        yield
    finally:
        log.setLevel(level)


def _check(rows: dict[str, list[np.ndarray]], k: int) -> None:
    for name, values in rows.items():
        if values and not np.all(np.isfinite(values[-1])):
            raise SimulationError(f"the predicted {name} became non-finite at step {k}")


# --------------------------------------------------------------------------- as a task
def prediction_spec(
    cfg: TwinConfig,
    sensors: SensorsConfig,
    drive: Drive,
    duration_s: float,
    outputs: Sequence[str],
    water: str,
    free: bool = False,
    raw: Collection[str] = (),
) -> dict:
    """A :func:`predict` call as a plain, JSON-ready spec (the sweep's form: the full
    config, the run options, the code version; :func:`fishtail_twin.core.sweep.case_key`
    keys it), for :func:`run_prediction_spec` on any engine of
    :mod:`fishtail_twin.sweep_engine`."""
    from fishtail_twin.config import CONFIG_FILES, to_params
    from fishtail_twin.core.sweep import code_version

    config = {name: to_params(getattr(cfg, name)) for name in CONFIG_FILES}
    config["hydro"]["model"] = water if water != "none" else config["hydro"]["model"]
    return {
        "config": config,
        "sensors": to_params(sensors),
        "run": {
            "task": "predict",
            "water": "none" if water == "none" else None,
            "coupling": "added_mass",
            "duration_s": float(duration_s),
            "outputs": list(outputs),
            "raw": sorted(raw),
            "free": bool(free),
        },
        "drive": {"kind": drive.kind, "t": drive.t.tolist(), "values": drive.values.tolist()},
        "code_version": code_version(),
    }


def run_prediction_spec(spec: dict) -> dict:
    """Run a :func:`prediction_spec` (a pure function of it; never raises for a failing
    run). Returns ``status``, ``record`` ({sensor: values, "sensor/t": times}), the task's
    wall and CPU time, and for a failure ``error`` and ``traceback``
    (:func:`fishtail_twin.core.sweep.run_task`)."""
    from fishtail_twin.config import from_params
    from fishtail_twin.core.sweep import config_from_spec, run_task

    def work() -> dict:
        cfg = config_from_spec(spec)
        sensors = from_params(SensorsConfig, spec["sensors"])
        run, d = spec["run"], spec["drive"]
        drive = Drive(d["kind"], np.asarray(d["t"], float), np.asarray(d["values"], float))
        water = run["water"] or cfg.hydro.model
        pred = predict(
            cfg, sensors, drive, run["duration_s"], run["outputs"], water, run["free"], run["raw"]
        )
        record: dict[str, np.ndarray] = {}
        for name, (t, y) in pred.series.items():
            record[name], record[f"{name}/t"] = y, t
        return {"record": record}

    return run_task(spec, work, "fit")
