"""``fit``: identify config keys from a recording with ``scipy.optimize.least_squares``.

The residuals are the recorded outputs minus the twin's prediction of them (the twin
driven by the recorded input, :mod:`.predict`), each divided by its channel's noise
level estimated from the data (:mod:`fishtail_twin.core.identify`). The optimizer works
on the parameters normalised by their start values (u = theta / |theta_0|), inside the
bounds of their declared ranges, with the trust-region reflective method (Branch,
Coleman & Li, SIAM J. Sci. Comput. 21 (1999) 1; scipy's ``trf``) and ``x_scale="jac"``.

Every twin run is a spec (:func:`fishtail_twin.core.drive.prediction_spec`) run on an
engine of :mod:`fishtail_twin.sweep_engine`, as the sweep's cases are: the Jacobian is
one-sided differences whose p runs go out together (``--jobs`` workers, or a cluster
through ``--scheduler``), each residual evaluation is one run. Every finished run is kept
in a :class:`~fishtail_twin.core.sweep_cache.ResultCache` under its key, so a fit
interrupted with Ctrl-C keeps its runs (and writes its best point so far), and the same
command run again goes through them without recomputing.

The standard errors are the classical s^2 (J^T J)^-1 plus what the measured input's own
noise adds: the twin is driven by it (errors in variables), which colours the residuals
at the structure's wet mode, so the classical errors alone come out too small (by
1.6-1.9 times in repeated synthetic fits); ``input_noise_runs`` more runs at the
solution, each with another draw of that noise, measure it
(:func:`fishtail_twin.core.identify.input_noise_covariance`).

Before the first step the Jacobian is checked: a parameter with no effect on the outputs,
or parameters whose effects are linearly dependent, are named and refused
(:func:`fishtail_twin.core.identify.unidentifiable`, exit code 2).
"""

from __future__ import annotations

import contextlib
import dataclasses
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fishtail_twin.config import CONFIG_FILES, SensorsConfig, TwinConfig, to_params
from fishtail_twin.core.drive import prediction_spec, run_prediction_spec
from fishtail_twin.core.identify import (
    Channel,
    FitStatistics,
    input_noise_covariance,
    noise_std,
    residuals,
    rms,
    statistics,
    unidentifiable,
)
from fishtail_twin.core.sweep import case_key, config_from_spec
from fishtail_twin.errors import ConfigError, InputError, SimulationError
from fishtail_twin.robot.keys import FitParameter, apply_values, parse_keys
from fishtail_twin.robot.predict import Setup, channels, setup
from fishtail_twin.robot.recording import Recording

__all__ = ["FitOptions", "FitResult", "Runner", "fit"]

Prediction = dict[str, tuple[np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class FitOptions:
    """How to fit.

    Attributes:
        water: ``panel``, ``standin`` or ``none`` (default: ``hydro.yaml``'s model).
        input: ``auto``, ``pressure`` or ``command`` (:mod:`.predict`).
        free: the free-swimming fish (default: from the recording).
        skip_s: residuals only after this time (the start-up of a robot already moving).
        channels: ``group.channel`` names to fit (default: every compared channel).
        max_runs: the optimizer's limit on residual evaluations.
        diff_step: the relative step of the one-sided differences.
        input_noise_runs: runs at the solution, each with another draw of the measured
            input's noise, for the part of the standard errors the input's noise makes
            (:func:`fishtail_twin.core.identify.input_noise_covariance`); 0: none.
    """

    water: str | None = None
    input: str = "auto"
    free: bool | None = None
    skip_s: float = 0.0
    channels: Sequence[str] | None = None
    max_runs: int = 40
    diff_step: float = 1e-4
    input_noise_runs: int = 12


@dataclass
class FitResult:
    """What a fit found (SI; scaled keys as factors)."""

    params: list[FitParameter]
    start: np.ndarray
    values: np.ndarray
    stats: FitStatistics | None
    rms_before: dict[str, float]
    rms_after: dict[str, float]
    noise: dict[str, float]
    channels: list[Channel]
    setup: Setup
    before: Prediction
    after: Prediction
    config_after: dict[str, dict]
    jacobian: np.ndarray | None
    runs: int
    cached_runs: int
    evaluations: int
    jacobians: int
    wall_time_s: float
    message: str
    success: bool
    interrupted: bool = False
    notes: list[str] = field(default_factory=list)

    @property
    def keys(self) -> list[str]:
        return [p.key for p in self.params]


class Runner:
    """Runs prediction specs on an engine, lazily started, with a cache of finished runs.

    Args:
        engine: a :class:`~fishtail_twin.sweep_engine.SerialEngine` or
            :class:`~fishtail_twin.sweep_engine.DaskEngine`, not yet entered.
        cache: a :class:`~fishtail_twin.core.sweep_cache.ResultCache`, or None.
        on_run: called with each finished run's outcome (progress).
    """

    def __init__(
        self, engine: Any, cache: Any = None, on_run: Callable[[dict], None] | None = None
    ):
        self.engine, self.cache, self.on_run = engine, cache, on_run
        self._stack = contextlib.ExitStack()
        self._started = False
        self._memory: dict[str, dict[str, np.ndarray]] = {}
        self.runs = self.cached = 0

    def __enter__(self) -> Runner:
        return self

    def __exit__(self, *exc: Any) -> None:
        self._stack.__exit__(*exc)

    def run(self, specs: Sequence[dict]) -> list[dict[str, np.ndarray]]:
        """The records of every spec (cached ones not run again), in order.

        Raises:
            SimulationError: a run failed (its one-line error).
        """
        keys = [case_key(s) for s in specs]
        todo: dict[str, dict] = {}
        for key, spec in zip(keys, specs, strict=True):
            if key in self._memory or key in todo:
                continue
            entry = self.cache.get(key) if self.cache is not None else None
            if entry is not None:
                self._memory[key] = self.cache.arrays(key)[0]
                self.cached += 1
                continue
            todo[key] = spec
        if todo:
            if not self._started:
                self._stack.enter_context(self.engine)
                if hasattr(self.engine, "prepare"):
                    self.engine.prepare(list(todo.values()))
                self._started = True
            order = list(todo)
            for i, outcome in self.engine.run([todo[k] for k in order], run_prediction_spec):
                key = order[i]
                if outcome["status"] != "ok":
                    raise SimulationError(f"a twin run failed: {outcome['error']}")
                self._memory[key] = outcome["record"]
                self.runs += 1
                if self.cache is not None:
                    entry = {"status": "ok", "spec": todo[key], "worker": outcome.get("worker")}
                    entry["task_time_s"] = outcome.get("task_time_s")
                    self.cache.put(key, entry, outcome)
                if self.on_run is not None:
                    self.on_run(outcome)
        return [self._memory[k] for k in keys]


def _prediction(record: dict[str, np.ndarray], outputs: Sequence[str]) -> Prediction:
    return {g: (np.asarray(record[f"{g}/t"]), np.asarray(record[g])) for g in outputs}


class _Problem:
    """The least-squares problem: u (normalised parameters) -> weighted residuals."""

    def __init__(
        self,
        cfg: TwinConfig,
        sensors: SensorsConfig,
        params: list[FitParameter],
        su: Setup,
        chans: list[Channel],
        water: str,
        runner: Runner,
        diff_step: float,
        on_event: Callable[[dict], None] | None,
    ):
        self.sensors, self.params, self.su, self.chans = sensors, params, su, chans
        self.water, self.runner, self.diff_step, self.on_event = water, runner, diff_step, on_event
        self.base = {name: to_params(getattr(cfg, name)) for name in CONFIG_FILES}
        self.scale = np.array([p.scale for p in params])
        self.lower = np.array([p.lower for p in params]) / self.scale
        self.upper = np.array([p.upper for p in params]) / self.scale
        self.best: tuple[float, np.ndarray] | None = None
        self.last_jac: tuple[np.ndarray, np.ndarray] | None = None
        self.evaluations = self.jacobians = 0
        self.checked = False

    def theta(self, u: np.ndarray) -> np.ndarray:
        return np.asarray(u, dtype=float) * self.scale

    def config(self, u: np.ndarray) -> dict[str, dict]:
        return apply_values(self.base, self.params, self.theta(u))

    def spec(self, u: np.ndarray) -> dict:
        mapping = self.config(u)
        try:
            cfg = config_from_spec({"config": mapping})
        except ConfigError as exc:
            values = ", ".join(
                f"{p.key}={v:.6g}" for p, v in zip(self.params, self.theta(u), strict=True)
            )
            raise InputError(
                f"the fit reached a config the checks refuse ({values}): {exc}"
            ) from None
        su = self.su
        return prediction_spec(
            cfg, self.sensors, su.drive, su.duration_s, su.outputs, self.water, su.free, su.raw
        )

    def predictions(self, us: Sequence[np.ndarray]) -> list[Prediction]:
        records = self.runner.run([self.spec(u) for u in us])
        return [_prediction(r, self.su.outputs) for r in records]

    def residuals(self, u: np.ndarray) -> np.ndarray:
        (pred,) = self.predictions([u])
        r = residuals(self.chans, pred)
        if not np.all(np.isfinite(r)):
            raise SimulationError("the twin's prediction is not finite at " + self._text(u))
        cost = 0.5 * float(r @ r)
        self.evaluations += 1
        if self.best is None or cost < self.best[0]:
            self.best = (cost, np.array(u, dtype=float))
        if self.on_event:
            self.on_event(
                {"kind": "residual", "cost": cost, "values": self.theta(u), "best": self.best[0]}
            )
        return r

    def jacobian(self, u: np.ndarray) -> np.ndarray:
        u = np.asarray(u, dtype=float)
        steps = self.diff_step * np.maximum(1.0, np.abs(u))
        back = u + steps > self.upper
        steps[back] *= -1.0
        points = [u] + [u + np.eye(len(u))[j] * steps[j] for j in range(len(u))]
        preds = self.predictions(points)
        r0 = residuals(self.chans, preds[0])
        jac = np.column_stack(
            [(residuals(self.chans, p) - r0) / h for p, h in zip(preds[1:], steps, strict=True)]
        )
        self.jacobians += 1
        self.last_jac = (u.copy(), jac)
        if not self.checked:
            self.checked = True
            # one-sided differences carry relative errors of the order of their step: a
            # singular value below it is indistinguishable from zero
            found = unidentifiable(jac, [p.key for p in self.params], rcond=self.diff_step)
            if found is not None:
                names, why = found
                raise InputError(
                    f"the data cannot identify {', '.join(names)}: "
                    f"{'it ' if len(names) == 1 else ''}{why}{self._hint(names)}"
                )
        if self.on_event:
            self.on_event({"kind": "jacobian", "values": self.theta(u)})
        return jac

    def _hint(self, names: Sequence[str]) -> str:
        if any(n.startswith("pump.") for n in names) and self.su.drive.kind == "pressure":
            return (
                "; with the measured pressure as the input the pump model is bypassed: "
                "record the pump command and fit with --input command"
            )
        return ""

    def _text(self, u: np.ndarray) -> str:
        return ", ".join(
            f"{p.key}={v:.6g}" for p, v in zip(self.params, self.theta(u), strict=True)
        )


def _input_noise_shifts(
    problem: _Problem, u: np.ndarray, r_after: np.ndarray, runs: int
) -> list[np.ndarray]:
    """The residuals' changes at ``u`` when the twin is driven by the input plus ``runs``
    more draws of the input's own noise level (estimated from it, white; seeded, so the
    fit repeats); none for a clean input (a logged command)."""
    su = problem.su
    drive = su.drive
    sigma = noise_std(drive.values)
    if not sigma > 1e-9 * float(np.ptp(drive.values)):
        return []
    rng = np.random.default_rng(0)
    drives = [
        dataclasses.replace(drive, values=drive.values + sigma * rng.standard_normal(drive.t.size))
        for _ in range(runs)
    ]
    cfg = config_from_spec({"config": problem.config(u)})
    specs = [
        prediction_spec(
            cfg, problem.sensors, d, su.duration_s, su.outputs, problem.water, su.free, su.raw
        )
        for d in drives
    ]
    if problem.on_event:
        problem.on_event({"kind": "input_noise", "runs": runs, "sigma": sigma})
    records = problem.runner.run(specs)
    return [residuals(problem.chans, _prediction(r, su.outputs)) - r_after for r in records]


def fit(
    recording: Recording,
    cfg: TwinConfig,
    sensors: SensorsConfig,
    keys: str,
    options: FitOptions,
    runner: Runner,
    on_event: Callable[[dict], None] | None = None,
) -> FitResult:
    """Fit the ``keys`` (``--params`` text) of ``cfg`` to ``recording``.

    Ctrl-C (KeyboardInterrupt) after the first evaluation returns the best point so far
    with ``interrupted`` set; before it, it propagates.

    Raises:
        InputError: bad keys, a recording the twin cannot be driven by, no channel to
            fit, an unidentifiable parameter.
    """
    from scipy.optimize import least_squares

    t0 = time.perf_counter()
    base = {name: to_params(getattr(cfg, name)) for name in CONFIG_FILES}
    params = parse_keys(keys, base)
    prefer_command = any(p.axis.section == "pump" for p in params)
    su = setup(recording, cfg, sensors, options.input, options.free, prefer_command)
    chans = channels(su, options.skip_s, options.channels)
    if not chans:
        raise InputError(f"{recording.path}: no channel with samples to fit after --skip")
    water = options.water or cfg.hydro.model
    problem = _Problem(cfg, sensors, params, su, chans, water, runner, options.diff_step, on_event)
    u0 = np.array([p.start for p in params]) / problem.scale
    interrupted, message, success, res = False, "", False, None
    # The start and its Jacobian first, quietly: an unidentifiable parameter is refused
    # before any progress is shown (least_squares then finds both runs done).
    problem.on_event = None
    problem.residuals(u0)
    problem.jacobian(u0)
    problem.evaluations, problem.jacobians, problem.on_event = 0, 0, on_event
    try:
        res = least_squares(
            problem.residuals,
            u0,
            jac=problem.jacobian,
            bounds=(problem.lower, problem.upper),
            method="trf",
            x_scale="jac",
            xtol=1e-6,
            ftol=1e-6,
            gtol=1e-8,
            max_nfev=options.max_runs,
        )
        u, message, success = res.x, str(res.message), bool(res.success)
    except KeyboardInterrupt:
        if problem.best is None:
            raise
        u, interrupted, message = (
            problem.best[1],
            True,
            "interrupted (Ctrl-C): the best point so far",
        )
    before, after = problem.predictions([u0, u])
    stats = None
    jac = res.jac if res is not None else None
    if jac is None and problem.last_jac is not None and np.array_equal(problem.last_jac[0], u):
        jac = problem.last_jac[1]
    notes = list(su.notes)
    if res is not None and not res.success:
        notes.append(f"the optimizer stopped before converging ({message}); raise --max-runs")
    if res is not None and np.any(res.active_mask):
        at = [p.key for p, a in zip(params, res.active_mask, strict=True) if a]
        notes.append(f"at a bound of its range: {', '.join(at)} (its standard error is not one)")
    jac_theta = None
    if jac is not None:
        jac_theta = np.asarray(jac) / problem.scale
        r_after = residuals(chans, after)
        input_cov = None
        if not interrupted and options.input_noise_runs > 0:
            shifts = _input_noise_shifts(problem, u, r_after, options.input_noise_runs)
            input_cov = input_noise_covariance(jac_theta, shifts) if shifts else None
        stats = statistics(jac_theta, r_after, input_cov)
        for p, v, se in zip(params, problem.theta(u), stats.std_error, strict=True):
            if se > abs(v):
                notes.append(f"{p.key} is poorly determined: standard error {se:.3g} > |value|")
    return FitResult(
        params=params,
        start=problem.theta(u0),
        values=problem.theta(u),
        stats=stats,
        rms_before=rms(chans, before),
        rms_after=rms(chans, after),
        noise={c.name: c.sigma for c in chans},
        channels=chans,
        setup=su,
        before=before,
        after=after,
        config_after=problem.config(u),
        jacobian=jac_theta,
        runs=runner.runs,
        cached_runs=runner.cached,
        evaluations=problem.evaluations,
        jacobians=problem.jacobians,
        wall_time_s=time.perf_counter() - t0,
        message=message,
        success=success,
        interrupted=interrupted,
        notes=notes,
    )
