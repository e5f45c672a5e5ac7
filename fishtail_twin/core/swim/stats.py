"""What a free-swimming run says: speed, Strouhal number, heading, drift, cost of transport.

Definitions (SI; means over whole pump cycles; the *window* is the last two cycles, or the
last one when only one follows the start-up cycles):

* ``mean_speed_mps``: mean surge speed u of the body origin (joint 1) over the window;
  ``body_lengths_per_s`` = that / the fish's length (nose to the fin's trailing edge).
* ``strouhal``: St = f A / U, A the peak-to-peak lateral excursion of the fin's trailing
  edge over the last cycle, measured across the mean path (the line fitted to the body
  origin's positions over that cycle), U = ``mean_speed_mps`` (Triantafyllou, Triantafyllou
  & Grosenbaugh, J. Fluids Struct. 7 (1993) 205, use the same St = f A / U).
* ``mean_yaw_rate_rad_s`` over the window; ``heading_change_rad`` = psi(end) - psi(0);
  ``lateral_drift_m`` = world y at the end (sideways of the initial heading, +y = left).
* ``cost_of_transport_J_per_kg_m`` = mean actuator power / (mass x mean speed), the
  actuator power being the pressure torques' tau_p . qdot (the pump's mechanical output).
* ``lighthill_thrust_n`` and ``lighthill_speed_mps``, the outside anchor: Lighthill's
  elongated-body estimate of the mean thrust at the tail's own kinematics (Lighthill,
  "Aquatic animal propulsion of high hydromechanical efficiency", J. Fluid Mech. 44
  (1970) 265), Tbar_L = 1/2 m [<(dh/dt)^2> - U^2 <(dh/dx)^2>] at the trailing edge,
  m = pi rho s^2 / 4 the added mass per length of the fin's span s, h the trailing edge's
  excursion across the mean path and dh/dx the fin's slope to it, over the last cycle;
  at the twin's speed U, and the speed at which it equals the drag model's drag.
* ``speed_change_per_cycle``: |ubar_last - ubar_previous| / ubar_last of the last two
  cycle means; ``steady``: that below 1 %. With the fish's weak drag the speed settles
  slowly (time constant about 30 s at 300 kPa), and a speed that changes by less than 1 %
  per cycle can still be several per cent from the cruising speed. Two further numbers
  say how far: ``thrust_drag_imbalance`` = M (ubar_last - ubar_previous) f / Dbar, the net
  force that the fish's momentum change shows (M its mass, Dbar the mean drag along the
  mean path over the window) as a fraction of the drag, and
  ``cruise_speed_estimate_mps``, the speed at which the drag model alone would balance the
  thrust the fish felt, Dbar + M du/dt (exact if the thrust does not depend on the speed;
  a good start for another run with ``initial_speed_m_s`` and ``release_time_s``).
* ``mean_thrust_n`` and ``mean_drag_n``: the water's mean force and the drag's along the
  mean path (world frame; the recoil makes the heading oscillate, and the body-frame x
  force averages to something else by <psi F_y>, not small against the thrust). The
  water's force is the panel method's at each t_k, whose added-mass part uses the
  backward difference of the velocities while the coupling applies it with the next
  step's acceleration: at cruise (speed constant to 1e-5 per cycle) the recorded thrust
  exceeds the drag by 1-3 % at 50 steps per cycle, a time-discretization difference, not
  a force the fish feels (measured on the surge-only fish, coarse mesh: the part not
  explained by M du/dt is 0.86 % at 50 and 0.19 % at 100 steps per cycle).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from fishtail_twin.errors import SimulationError

__all__ = ["cycle_means", "summarize_swim", "STEADY_TOLERANCE", "SWIM_RESULT_KEYS"]

#: ``steady`` when the last two cycle means of the speed differ by less than this.
STEADY_TOLERANCE = 0.01

#: Outputs that are a pure function of the case (for sweeps and determinism checks).
SWIM_RESULT_KEYS = (
    "mean_speed_mps",
    "body_lengths_per_s",
    "strouhal",
    "mean_yaw_rate_rad_s",
    "heading_change_rad",
    "lateral_drift_m",
    "cost_of_transport_J_per_kg_m",
    "speed_change_per_cycle",
    "steady",
)


def cycle_means(t: np.ndarray, x: np.ndarray, frequency_hz: float) -> np.ndarray:
    """Mean of ``x`` over each whole pump cycle (k/f, (k+1)/f], k = 0, 1, ..."""
    period = 1.0 / frequency_hz
    n = int(math.floor(t[-1] / period + 1e-9)) if len(t) else 0
    out = [
        float(np.mean(x[(t > k * period + 1e-12) & (t <= (k + 1) * period + 1e-12)]))
        for k in range(n)
    ]
    return np.asarray(out)


def _window(t: np.ndarray, frequency_hz: float, cycles: int) -> np.ndarray:
    period = 1.0 / frequency_hz
    n = int(math.floor(t[-1] / period + 1e-9))
    return (t > (n - cycles) * period + 1e-12) & (t <= n * period + 1e-12)


def strouhal_amplitude(a: dict[str, np.ndarray], last: np.ndarray) -> float:
    """Peak-to-peak excursion of the trailing edge across the mean path over ``last``."""
    _, ref, _, normal = _path_frame(a, last)
    tip = np.stack([a["tip_x_m"][last], a["tip_y_m"][last]], axis=1)
    return float(np.ptp((tip - ref) @ normal))


def _path_frame(a: dict[str, np.ndarray], last: np.ndarray):
    """(t, reference points on the fitted mean path, its unit direction, its normal)."""
    t = a["t"][last]
    fx, fy = np.polyfit(t, a["x_m"][last], 1), np.polyfit(t, a["y_m"][last], 1)
    direction = np.array([fx[0], fy[0]])
    norm = float(np.hypot(*direction))
    if norm == 0.0:  # not moving: across the heading
        psi = float(np.mean(a["psi_rad"][last]))
        direction, norm = np.array([math.cos(psi), math.sin(psi)]), 1.0
    e = direction / norm
    ref = np.stack([np.polyval(fx, t), np.polyval(fy, t)], axis=1)
    return t, ref, e, np.array([-e[1], e[0]])


def lighthill_kinematics(a: dict[str, np.ndarray], last: np.ndarray) -> tuple[float, float]:
    """(<(dh/dt)^2> m^2/s^2, <(dh/dx)^2>) of the trailing edge over ``last`` (module
    docstring): h across the mean path, the slope of the fin (the last link's world angle)
    to the path."""
    t, ref, e, normal = _path_frame(a, last)
    tip = np.stack([a["tip_x_m"][last], a["tip_y_m"][last]], axis=1)
    h = (tip - ref) @ normal
    hdot = np.gradient(h, t)
    fin = a["psi_rad"][last] + np.sum(a["q"][last], axis=1)
    slope = np.tan(fin - math.atan2(e[1], e[0]))
    return float(np.mean(hdot * hdot)), float(np.mean(slope * slope))


def drag_free_limit(drag: Any) -> float:
    """An upper bracket for a speed: where the drag alone reaches 1 kN."""
    return drag.speed_for(1e3)


def _along_path(a: dict[str, np.ndarray], w: np.ndarray, fx: str, fy: str) -> float:
    """Mean over ``w`` of the body-frame force (fx, fy) turned to the world, along the
    mean path direction of ``w`` (the heading's circular mean if the fish does not move)."""
    psi = a["psi_rad"][w]
    c, s = np.cos(psi), np.sin(psi)
    world = np.stack([c * a[fx][w] - s * a[fy][w], s * a[fx][w] + c * a[fy][w]], axis=1)
    step = np.array([a["x_m"][w][-1] - a["x_m"][w][0], a["y_m"][w][-1] - a["y_m"][w][0]])
    norm = float(np.hypot(*step))
    e = step / norm if norm > 0 else np.array([np.mean(c), np.mean(s)])
    return float(world.mean(axis=0) @ (e / np.hypot(*e)))


def summarize_swim(
    rec: dict[str, np.ndarray],
    frequency_hz: float,
    transient_cycles: int,
    length_m: float,
    mass_kg: float,
    drag: Any = None,
    fin_span_m: float | None = None,
) -> dict[str, Any]:
    """The run's statistics (module docstring) from :class:`SwimRecord` arrays; ``drag``
    (:class:`~fishtail_twin.core.swim.drag.Drag`) gives the cruising-speed estimate and,
    with ``fin_span_m``, Lighthill's anchor.

    Raises:
        SimulationError: if fewer than one whole cycle follows the start-up cycles.
    """
    t = rec["t"]
    period = 1.0 / frequency_hz
    n_cycles = int(math.floor(t[-1] / period + 1e-9)) if len(t) else 0
    after = n_cycles - transient_cycles
    if after < 1:
        raise SimulationError(
            f"run too short for statistics: {t[-1] if len(t) else 0:.3g} s is not more than "
            f"{transient_cycles} start-up cycle(s) + 1 cycle at {frequency_hz:g} Hz"
        )
    used = min(2, after)
    w = _window(t, frequency_hz, used)
    last = _window(t, frequency_hz, 1)
    speed = float(np.mean(rec["u_m_s"][w]))
    means = cycle_means(t, rec["u_m_s"], frequency_hz)
    change = (
        abs(means[-1] - means[-2]) / abs(means[-1])
        if len(means) >= 2 and means[-1] != 0
        else float("nan")
    )
    amp = strouhal_amplitude(rec, last)
    power = float(np.mean(rec["actuator_power_w"][w]))
    thrust = _along_path(rec, w, "thrust_n", "side_force_n")
    resist = -_along_path(rec, w, "drag_x_n", "drag_y_n")
    # the net force the momentum change shows: M du/dt from the last two cycle means
    net = mass_kg * (means[-1] - means[-2]) * frequency_hz if len(means) >= 2 else 0.0
    t_l = u_l = None
    if drag is not None and fin_span_m is not None:
        hdot2, slope2 = lighthill_kinematics(rec, last)
        m = 0.25 * math.pi * drag.rho * fin_span_m**2

        def t_lighthill(u: float) -> float:
            return 0.5 * m * (hdot2 - u * u * slope2)

        t_l = t_lighthill(speed)
        lo, hi = 0.0, math.sqrt(hdot2 / slope2) if slope2 > 0 else drag_free_limit(drag)
        for _ in range(100):  # thrust falls and drag grows with u: one crossing
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if t_lighthill(mid) > -drag.surge(mid)[0] else (lo, mid)
        u_l = 0.5 * (lo + hi)
    return {
        "mean_speed_mps": speed,
        "body_lengths_per_s": speed / length_m,
        "strouhal": frequency_hz * amp / speed if speed > 0 else float("nan"),
        "tail_beat_amplitude_m": amp,
        "mean_yaw_rate_rad_s": float(np.mean(rec["r_rad_s"][w])),
        "heading_change_rad": float(rec["psi_rad"][-1]),
        "lateral_drift_m": float(rec["y_m"][-1]),
        "distance_m": float(np.hypot(rec["x_m"][-1], rec["y_m"][-1])),
        "cost_of_transport_J_per_kg_m": power / (mass_kg * speed) if speed > 0 else float("nan"),
        "mean_actuator_power_w": power,
        "mean_power_to_water_w": float(np.mean(rec["power_w"][w])),
        "mean_thrust_n": thrust,
        "mean_drag_n": resist,
        "thrust_drag_imbalance": net / resist if resist > 0 else float("nan"),
        "cruise_speed_estimate_mps": drag.speed_for(resist + net) if drag is not None else None,
        "lighthill_thrust_n": t_l,
        "lighthill_speed_mps": u_l,
        "tip_amplitude_m": 0.5 * float(np.ptp(rec["tip_body_y_m"][w])),
        "speed_change_per_cycle": change,
        "steady": bool(change < STEADY_TOLERANCE),
        "cycles_averaged": float(used),
        "cycles_dropped": float(transient_cycles),
    }
