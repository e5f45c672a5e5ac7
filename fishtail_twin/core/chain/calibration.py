"""Calibration of the bar-spring chain from finite-element tables (the paper's procedure).

Two tables, CSV with a header row (lines starting with ``#`` are comments):

* tip force: ``force_n, theta_1_rad, ..., theta_N_rad`` -- joint bending angles of the FE
  tail under a nodal force at the tail tip (end of the last bar) of fixed direction,
  normal to the undeformed tail axis. Sign convention (core.kinematics): force_n > 0
  points along -y of the body frame, the way a positive joint angle swings the tail.
* pressure: ``pressure_pa, theta_1_rad, ..., theta_N_rad`` -- joint angles under chamber
  pressure alone.

Both load columns must be strictly monotonic, every value finite.

Step 1, springs. Static equilibrium of the chain under the tip force F_r (row r) with
large-deflection geometry: K theta_r = Q(theta_r, F_r), Q_j = z . (r_end - r_j) x F_r at the
deformed positions (:meth:`Chain.tip_generalized_force`). Since Q depends only on the
measured pose, k_j = sum_r Q_rj theta_rj / sum_r theta_rj^2 (equation-error least squares)
is exact for consistent data; it starts an output-error least-squares refinement that
minimises sum_r |q_chain(k; F_r) - theta_r|^2 over every row with the chain statics solved
by Newton (scipy.optimize.least_squares on log k, trust-region reflective).

Step 2, pressure torques. Under pressure alone, K theta = tau(p), so each joint's
tau_j(p_r) = k_j theta_rj and tau_j(p) = sign(p) sum_{m=1..order} c_jm |p|^m (no constant
term) is a linear least-squares fit per joint (columns scaled by the largest |p|). In
angle units this is the same fit, since theta_j = tau_j / k_j with k_j fixed.

The result reports the largest |q_chain - theta_table| over both tables.

Rated pressure. The torque polynomial is valid over the pressure table only, so the
calibrated chain's ``rated_pressure_pa`` is the table's largest |p|: the twin refuses a
run above it and holds the torque there beyond it (:mod:`fishtail_twin.core.chain.model`).
The FE tables stop below the tail's ballooning limit (docs/fe_model.md), so this is the
tail's physical range, not the pump's.

Damping (optional, ``damping_ratio``): the dampers of the config used are kept, or are
rederived for the fitted springs by the default chain's rule, d_i = beta k_i with the
first in-air mode at ``damping_ratio`` of critical
(:func:`fishtail_twin.core.chain.defaults.rayleigh_damping`).
"""

from __future__ import annotations

import csv
import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fishtail_twin.config import ChainConfig, RobotConfig
from fishtail_twin.core.chain import Chain
from fishtail_twin.errors import CalibrationError, FishtailError

__all__ = [
    "FeTable",
    "CalibrationResult",
    "read_table",
    "fit_stiffness",
    "fit_pressure_torque",
    "calibrate",
    "bending_angle_curve",
    "MIN_ROWS",
]

MIN_ROWS = 3

#: Load columns as they were spelled before the lowercase SI suffixes (still read).
LEGACY_COLUMNS = {"force_N": "force_n", "pressure_Pa": "pressure_pa"}


@dataclass(frozen=True)
class FeTable:
    """One FE table.

    Attributes:
        path: the file it was read from.
        load_column: ``force_n`` or ``pressure_pa``.
        load: the load of each row, (R,), N or Pa.
        theta: joint angles, (R, N), rad.
    """

    path: str
    load_column: str
    load: np.ndarray
    theta: np.ndarray


def read_table(
    path: str | Path, load_column: str, n_joints: int, min_rows: int = MIN_ROWS
) -> FeTable:
    """Read and check a table ``load_column, theta_1_rad..theta_N_rad``.

    Raises:
        CalibrationError: unreadable file, missing or unknown column, fewer than
            ``min_rows`` rows, a value that is not a finite number, a non-monotonic load.
    """
    path = Path(path)
    expected = [load_column] + [f"theta_{i}_rad" for i in range(1, n_joints + 1)]
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise CalibrationError(f"{path}: file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        why = exc.strerror if isinstance(exc, OSError) else "not UTF-8 text"
        raise CalibrationError(f"{path}: cannot read: {why}") from None
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise CalibrationError(f"{path}: empty table; expected a header {','.join(expected)}")
    try:
        rows = list(csv.reader(lines))
    except csv.Error as exc:
        raise CalibrationError(f"{path}: not CSV: {exc}") from None
    header = [LEGACY_COLUMNS.get(h.strip(), h.strip()) for h in rows[0]]
    missing = [c for c in expected if c not in header]
    if missing:
        raise CalibrationError(
            f"{path}: missing column {missing[0]!r}; expected columns {', '.join(expected)}"
        )
    unknown = [c for c in header if c not in expected]
    if unknown:
        raise CalibrationError(
            f"{path}: unexpected column {unknown[0]!r}; expected columns {', '.join(expected)}"
            f" (the robot has {n_joints} joints)"
        )
    if len(set(header)) != len(header):
        raise CalibrationError(f"{path}: duplicate column in header {header}")
    data = np.empty((len(rows) - 1, len(expected)))
    order = [header.index(c) for c in expected]
    for r, row in enumerate(rows[1:]):
        line = r + 2
        if len(row) != len(header):
            raise CalibrationError(
                f"{path}: data row {line - 1} has {len(row)} values, expected {len(header)}"
            )
        for c, idx in enumerate(order):
            cell = row[idx].strip()
            try:
                value = float(cell)
            except ValueError:
                raise CalibrationError(
                    f"{path}: data row {line - 1}, column {expected[c]!r}: not a number: {cell!r}"
                ) from None
            if not math.isfinite(value):
                raise CalibrationError(
                    f"{path}: data row {line - 1}, column {expected[c]!r}: expected a finite "
                    f"number, got {cell!r}"
                )
            data[r, c] = value
    if data.shape[0] < min_rows:
        raise CalibrationError(
            f"{path}: too few rows: {data.shape[0]}; at least {min_rows} data rows needed"
        )
    steps = np.diff(data[:, 0])
    if not (np.all(steps > 0) or np.all(steps < 0)):
        bad = int(np.argmax(steps <= 0) if steps[0] > 0 else np.argmax(steps >= 0)) + 2
        raise CalibrationError(
            f"{path}: {load_column} is not strictly monotonic (data row {bad}: "
            f"{data[bad - 1, 0]:g} after {data[bad - 2, 0]:g})"
        )
    return FeTable(str(path), load_column, data[:, 0].copy(), data[:, 1:].copy())


def _with_stiffness(chain_cfg: ChainConfig, k: np.ndarray) -> ChainConfig:
    return dataclasses.replace(chain_cfg, stiffness_nm_per_rad=tuple(float(v) for v in k))


def _tip(force: float) -> np.ndarray:
    """Body-frame tip force of a table row: along -y (see the module docstring)."""
    return np.array([0.0, -force])


def _tip_statics(chain: Chain, table: FeTable) -> np.ndarray:
    return np.array([chain.statics(0.0, tip_force=_tip(f)) for f in table.load])


def fit_stiffness(robot: RobotConfig, chain_cfg: ChainConfig, table: FeTable) -> np.ndarray:
    """Joint stiffnesses (N,), N*m/rad, from the tip-force table (large deflection)."""
    from scipy.optimize import least_squares

    chain = Chain(robot, chain_cfg)
    moments = np.array(
        [
            chain.tip_generalized_force(th, _tip(f))
            for f, th in zip(table.load, table.theta, strict=True)
        ]
    )
    theta = table.theta
    denom = np.sum(theta * theta, axis=0)
    if np.any(denom == 0.0):
        j = int(np.argmax(denom == 0.0)) + 1
        raise CalibrationError(
            f"{table.path}: theta_{j}_rad is zero in every row; cannot fit k_{j}"
        )
    k0 = np.sum(moments * theta, axis=0) / denom
    if np.any(k0 <= 0.0):
        j = int(np.argmax(k0 <= 0.0)) + 1
        raise CalibrationError(
            f"{table.path}: theta_{j}_rad has the opposite sign of the tip-force moment; "
            "force_n > 0 must push the tip toward -y and give positive angles"
        )

    def residual(log_k):
        trial = Chain(robot, _with_stiffness(chain_cfg, np.exp(log_k)))
        return (_tip_statics(trial, table) - theta).ravel()

    try:
        sol = least_squares(residual, np.log(k0), method="trf", x_scale=1.0, xtol=1e-14, ftol=1e-14)
    except FishtailError as exc:
        raise CalibrationError(
            f"{table.path}: chain statics failed during the fit: {exc}"
        ) from None
    return np.exp(sol.x)


def fit_pressure_torque(stiffness: np.ndarray, table: FeTable, order: int) -> np.ndarray:
    """Coefficients c (N, order) of tau_j(p) = sign(p) sum_m c_jm |p|^m, N*m/Pa^m."""
    p = table.load
    scale = float(np.max(np.abs(p)))
    if scale == 0.0:
        raise CalibrationError(f"{table.path}: every pressure is zero; nothing to fit")
    distinct = np.unique(np.abs(p[p != 0.0])).size
    if distinct < order:
        raise CalibrationError(
            f"{table.path}: {distinct} distinct non-zero |pressure| values cannot fix a "
            f"polynomial of order {order}; add rows or lower --order"
        )
    x = np.abs(p) / scale
    a = np.sign(p)[:, None] * x[:, None] ** np.arange(1, order + 1)[None, :]
    tau = table.theta * stiffness[None, :]
    c_scaled, *_ = np.linalg.lstsq(a, tau, rcond=None)
    return (c_scaled / scale ** np.arange(1, order + 1)[:, None]).T


@dataclass(frozen=True)
class CalibrationResult:
    """Fitted chain and how well it reproduces the tables.

    Attributes:
        chain_config: the calibrated ChainConfig (dt, damping, integrator kept).
        stiffness: (N,), N*m/rad.
        torque_coeffs: (N, order), N*m/Pa^m.
        tip_angles: chain statics at each tip-force row, (R, N), rad.
        pressure_angles: chain statics at each pressure row, (R, N), rad.
        max_abs_angle_error_rad: largest |chain - table| joint angle over both tables.
    """

    chain_config: ChainConfig
    stiffness: np.ndarray
    torque_coeffs: np.ndarray
    tip_angles: np.ndarray
    pressure_angles: np.ndarray
    max_abs_angle_error_rad: float

    def to_json(self) -> dict:
        """The ``--json`` summary."""
        return {
            "stiffness_nm_per_rad": self.stiffness.tolist(),
            "torque_poly_coeffs": self.torque_coeffs.tolist(),
            "damping_nms_per_rad": list(self.chain_config.damping_nms_per_rad),
            "rated_pressure_pa": self.chain_config.rated_pressure_pa,
            "max_abs_angle_error_rad": self.max_abs_angle_error_rad,
        }


def calibrate(
    robot: RobotConfig,
    chain_cfg: ChainConfig,
    tip_table: FeTable,
    pressure_table: FeTable,
    order: int = 2,
    damping_ratio: float | None = None,
) -> CalibrationResult:
    """Fit springs (tip-force table) then pressure torques (pressure table); the chain is
    rated to the pressure table's largest |p|. With ``damping_ratio``, the dampers are
    rederived for the fitted springs (else kept from ``chain_cfg``)."""
    if order < 1:
        raise CalibrationError(f"expected a torque polynomial order >= 1, got {order}")
    for table in (tip_table, pressure_table):
        if table.theta.shape[1] != robot.n_links:
            raise CalibrationError(
                f"{table.path}: {table.theta.shape[1]} joint angles, the robot has {robot.n_links}"
            )
    k = fit_stiffness(robot, chain_cfg, tip_table)
    c = fit_pressure_torque(k, pressure_table, order)
    cfg = dataclasses.replace(
        _with_stiffness(chain_cfg, k),
        torque_poly_order=order,
        torque_poly_coeffs=tuple(float(v) for v in c.ravel()),
        rated_pressure_pa=float(np.max(np.abs(pressure_table.load))),
    )
    if damping_ratio is not None:
        from fishtail_twin.core.chain.defaults import rayleigh_damping

        if not (math.isfinite(damping_ratio) and damping_ratio > 0):
            raise CalibrationError(f"expected a damping ratio > 0, got {damping_ratio!r}")
        d = rayleigh_damping(Chain(robot, cfg), damping_ratio)
        cfg = dataclasses.replace(cfg, damping_nms_per_rad=tuple(float(v) for v in d))
    chain = Chain(robot, cfg)
    tip = _tip_statics(chain, tip_table)
    press = np.array([chain.statics(p) for p in pressure_table.load])
    err = max(
        float(np.max(np.abs(tip - tip_table.theta))),
        float(np.max(np.abs(press - pressure_table.theta))),
    )
    return CalibrationResult(cfg, k, c, tip, press, err)


def bending_angle_curve(
    robot: RobotConfig, result: CalibrationResult, pressure_table: FeTable, points: int = 121
) -> tuple[np.ndarray, np.ndarray]:
    """The calibrated chain's total bending angle theta = sum theta_i (rad) on a pressure
    grid (Pa) spanning the table and 0: the line of the paper's Fig. 5
    (:func:`fishtail_twin.plots.plot_bending_angle` draws it)."""
    chain = Chain(robot, result.chain_config)
    p = pressure_table.load
    grid = np.linspace(min(0.0, p.min()), max(0.0, p.max()), points)
    return grid, np.array([chain.statics(v).sum() for v in grid])
