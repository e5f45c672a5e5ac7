"""Derivation of the default chain parameters, and a provisional strip-theory water model.

The numbers are in ``docs/chain_defaults.md`` (written from :func:`report`). All SI.

Springs (Euler-Bernoulli beam, bending about z). Bar i is a beam segment of length L_i,
height h and thickness t_i (mid-length thickness of the linear taper), second moment of
area I_i = h t_i^3 / 12; its bending stiffness as a joint spring is k_i = E I_i / L_i
(:func:`beam_stiffness`). With the joint at the segment's root this chain is softer than
the continuous beam: for a uniform cantilever under a tip force, N = 4 gives a tip
deflection of sum_m m^2 / N^3 = 30/64 = 0.469 F L^3 / (E I) instead of 1/3 (+41 %); the
calibration from FE tables (:mod:`fishtail_twin.core.chain.calibration`) replaces these values.

Pressure torque (:func:`chamber_torque_per_pressure`). The chambers of one side fill the
half-section between the neutral layer (y = 0) and the skin, height h, depth t_i / 2. The
pressure p on a chamber end wall of area h t_i / 2, with its centroid t_i / 4 from the
neutral layer, gives a moment about the neutral layer of p h t_i^2 / 8 on joint i. Walls,
the part of the section that is not chamber, and the work that goes into ballooning the
chamber walls instead of bending take a share of that; an effectiveness factor
``e`` (our assumption, sized below) multiplies it: c_i = e h t_i^2 / 8 N*m/Pa.

Structural damping: stiffness-proportional (Rayleigh) d_i = beta k_i with beta set so that
the first in-air mode has a damping ratio ``ZETA_AIR`` = 5 % (our assumption for silicone
rubber, loss factor ~0.1). The configured dampers are structural only; the water's damping
comes from the hydro model when it runs.

PROVISIONAL water model (until the panel method exists; used only to size ``e`` and to
estimate the in-water frequencies here, never by the twin itself):

* Added mass by strip (slender-body) theory, Lighthill, J. Fluid Mech. 9 (1960) 305, and
  Newman, *Marine Hydrodynamics* (1977) ch. 4 (2-D flat plate): a section of height b
  moving normal to its plane carries rho pi (b/2)^2 per unit length; b = h on the bars,
  b = s (fin span) over the fin chord. In joint coordinates
  M_a = sum_P w_P m_a(P) J_P J_P^T, with J_P the Jacobian of the normal velocity of
  station P (:func:`strip_jacobian`).
* Damping by cross-flow (Morison) drag, force per length 1/2 rho C_D b |v_n| v_n with
  C_D = ``DRAG_COEFF`` = 2.0 (flat plate normal to a stream, Hoerner, *Fluid-Dynamic Drag*
  (1965) ch. 3). Oscillating plates at Keulegan-Carpenter numbers ~2 show larger C_D
  (Keulegan & Carpenter, J. Res. NBS 60 (1958) 423), so this is likely low. For the
  frequency-domain estimate it is linearised by equal dissipation per cycle,
  c = (8 / 3 pi) 1/2 rho C_D b omega |y_P| per length (the describing function), iterated to
  the amplitude it produces; the time-domain check uses the quadratic drag, lagged a step.

``e`` is chosen so that the frequency-domain fin-tip amplitude at 300 kPa and 1 Hz in water
is ``TARGET_TIP_AMPLITUDE_M`` = 2.5 cm (our target for the default robot,
docs/chain_defaults.md) under this strip model first. The
3D panel method gives less added mass than the strip model (first wet mode 1.56 Hz against
1.24 Hz, so less resonant gain at 1 Hz), and the coupled twin gave 1.871 cm with that
torque; :func:`fishtail_twin.core.chain.sizing.size_torque_in_water` rescaled it by
``PANEL_TORQUE_FACTOR`` = 1.3148 (three coupled runs,
default mesh, 6 cycles: 18.71 -> 25.43 -> 25.00 mm), so the shipped effectiveness is
e = 0.0198 x 1.3148 = 0.0260. ``default_chain_config`` applies that factor.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from fishtail_twin.config import ChainConfig, RobotConfig
from fishtail_twin.core.chain import Chain, bar_mid_thickness

__all__ = [
    "ZETA_AIR",
    "DRAG_COEFF",
    "TARGET_TIP_AMPLITUDE_M",
    "PANEL_TORQUE_FACTOR",
    "beam_stiffness",
    "chamber_torque_per_pressure",
    "rayleigh_damping",
    "StripModel",
    "strip_model",
    "strip_jacobian",
    "strip_added_mass",
    "strip_drag_forces",
    "harmonic_tip_amplitude",
    "simulated_tip_amplitude",
    "size_effectiveness",
    "default_chain_config",
    "report",
]

ZETA_AIR = 0.05
DRAG_COEFF = 2.0
TARGET_TIP_AMPLITUDE_M = 0.025
#: Torque scale that brings the coupled panel-method twin to the target (see module doc).
PANEL_TORQUE_FACTOR = 1.3148
_GAUSS_POINTS = 6


def beam_stiffness(robot: RobotConfig) -> np.ndarray:
    """k_i = E h t_i^3 / (12 L_i), (N,), N*m/rad."""
    t = bar_mid_thickness(robot)
    lengths = np.asarray(robot.link_length_m, dtype=float)
    return robot.silicone_youngs_modulus_pa * robot.tail_height_m * t**3 / (12.0 * lengths)


def chamber_torque_per_pressure(robot: RobotConfig, effectiveness: float) -> np.ndarray:
    """c_i = e h t_i^2 / 8, (N,), N*m/Pa (end-wall force p h t_i/2 at lever t_i/4)."""
    t = bar_mid_thickness(robot)
    return effectiveness * robot.tail_height_m * t**2 / 8.0


def rayleigh_damping(chain: Chain, zeta: float = ZETA_AIR) -> np.ndarray:
    """d_i = beta k_i with the first in-air mode at damping ratio ``zeta``, (N,), N*m*s/rad."""
    omega1 = 2.0 * np.pi * chain.natural_frequencies()[0]
    return 2.0 * zeta / omega1 * np.diag(chain.stiffness)


@dataclasses.dataclass(frozen=True)
class StripModel:
    """Gauss stations along the tail and fin for strip theory.

    Attributes:
        link: index of the link carrying each station, (P,).
        x_local: station position in that link's frame, (P,), m.
        weight: length the station stands for, (P,), m.
        height: section height b (z), (P,), m.
        rho: water density, kg/m^3.
    """

    link: np.ndarray
    x_local: np.ndarray
    weight: np.ndarray
    height: np.ndarray
    rho: float

    @property
    def added_mass_per_length(self) -> np.ndarray:
        """rho pi (b/2)^2, (P,), kg/m."""
        return self.rho * np.pi * (0.5 * self.height) ** 2


def strip_model(robot: RobotConfig) -> StripModel:
    """Stations: ``_GAUSS_POINTS`` Gauss-Legendre points on each bar and on the fin."""
    g, gw = np.polynomial.legendre.leggauss(_GAUSS_POINTS)
    lengths = np.asarray(robot.link_length_m, dtype=float)
    n = robot.n_links
    spans = [(i, -lengths[i], 0.0, robot.tail_height_m) for i in range(n)]
    c = robot.fin_chord_m
    spans.append((n - 1, -lengths[-1] - c, -lengths[-1], robot.fin_span_m))
    link, x, w, b = [], [], [], []
    for i, a, bnd, height in spans:
        half = 0.5 * (bnd - a)
        link.append(np.full(g.size, i))
        x.append(a + half * (g + 1.0))
        w.append(half * gw)
        b.append(np.full(g.size, height))
    return StripModel(
        np.concatenate(link),
        np.concatenate(x),
        np.concatenate(w),
        np.concatenate(b),
        robot.water_density_kg_m3,
    )


def strip_jacobian(chain: Chain, strips: StripModel, q: np.ndarray) -> np.ndarray:
    """J[P, j] = d v_n(P) / d qd_j = u_i . (r_P - r_j) for j <= i (link i of P), (P, N).

    v_n is the velocity of station P along its link's normal n_i = (-sin phi_i, cos phi_i);
    a rate qd_j turns P about joint j, v = qd_j z x (r_P - r_j), and n_i . (z x d) = u_i . d.
    """
    phi, r = chain.joint_positions(np.asarray(q, dtype=float))
    u = np.stack([np.cos(phi), np.sin(phi)], axis=-1)[strips.link]
    r_p = r[strips.link] + strips.x_local[:, None] * u
    d = r_p[:, None, :] - r[None, :-1, :]
    jac = np.einsum("pk,pjk->pj", u, d)
    jac[np.arange(chain.n)[None, :] > strips.link[:, None]] = 0.0
    return jac


def strip_added_mass(chain: Chain, strips: StripModel, q: np.ndarray | None = None) -> np.ndarray:
    """Strip-theory added-mass matrix in joint coordinates at pose q (default 0), kg*m^2."""
    jac = strip_jacobian(chain, strips, np.zeros(chain.n) if q is None else q)
    return jac.T @ ((strips.weight * strips.added_mass_per_length)[:, None] * jac)


def strip_drag_forces(
    chain: Chain, strips: StripModel, q: np.ndarray, qd: np.ndarray
) -> np.ndarray:
    """Generalized forces of the quadratic cross-flow drag at (q, qd), (N,), N*m."""
    jac = strip_jacobian(chain, strips, q)
    v_n = jac @ qd
    f_n = -0.5 * strips.rho * DRAG_COEFF * strips.height * strips.weight * np.abs(v_n) * v_n
    return jac.T @ f_n


def _tip_jacobian(chain: Chain) -> np.ndarray:
    """d y_tip / d q_j at q = 0 (fin trailing edge), (N,), m/rad."""
    arm = np.cumsum(chain.lengths[::-1])[::-1] + chain.robot.fin_chord_m
    return -arm


def harmonic_tip_amplitude(
    chain: Chain,
    pressure_amplitude_pa: float,
    frequency_hz: float,
    water: bool = True,
    iterations: int = 60,
) -> tuple[float, np.ndarray]:
    """Linear steady-state fin-tip amplitude under p = p0 sin(omega t), m.

    Uses the first-order part of tau_p (the linear coefficients), the structure linearised
    about q = 0 and, if ``water``, the provisional strip added mass and the describing-
    function drag damping iterated to convergence.

    Returns:
        (tip amplitude m, complex joint amplitudes (N,) rad).
    """
    omega = 2.0 * np.pi * frequency_hz
    m = chain.mass_matrix(np.zeros(chain.n))
    tau = chain.torque_coeffs[:, 0] * pressure_amplitude_pa
    strips = strip_model(chain.robot)
    jac = strip_jacobian(chain, strips, np.zeros(chain.n))
    if water:
        m = m + strip_added_mass(chain, strips)
    d_w = np.zeros((chain.n, chain.n))
    amp = np.zeros(chain.n, dtype=complex)
    for _ in range(iterations if water else 1):
        z = chain.stiffness - omega**2 * m + 1j * omega * (chain.damping + d_w)
        new = np.linalg.solve(z, tau)
        amp = new if not np.any(amp) else 0.5 * (amp + new)
        if water:
            y = np.abs(jac @ amp)
            c = (8.0 / (3.0 * np.pi)) * 0.5 * strips.rho * DRAG_COEFF * strips.height * omega * y
            d_w = jac.T @ ((strips.weight * c)[:, None] * jac)
    return float(abs(_tip_jacobian(chain) @ amp)), amp


def simulated_tip_amplitude(
    chain: Chain,
    pressure_amplitude_pa: float,
    frequency_hz: float,
    cycles: int = 8,
    dt: float = 0.002,
) -> float:
    """Time-domain check: half the peak-to-peak fin-tip y over the last 2 cycles, m.

    The chain runs with the constant strip added mass (q = 0) and the quadratic strip drag
    as q_ext, evaluated at the previous state (lagged one step); the pressure is
    p0 sin(omega t) with a (1 - cos) ramp over the first cycle.
    """
    strips = strip_model(chain.robot)
    m_a = strip_added_mass(chain, strips)
    s = chain.state(0.0, np.zeros(chain.n), np.zeros(chain.n), added_mass=m_a)
    steps = int(round(cycles / frequency_hz / dt))
    keep = int(round(2.0 / frequency_hz / dt))
    tip_y = []
    for k in range(1, steps + 1):
        t = k * dt
        ramp = 0.5 * (1.0 - math.cos(math.pi * min(t * frequency_hz, 1.0)))
        p = pressure_amplitude_pa * ramp * math.sin(2.0 * math.pi * frequency_hz * t)
        q_ext = strip_drag_forces(chain, strips, s.q, s.qd)
        s = chain.step(s, p, q_ext=q_ext, added_mass=m_a, dt=dt)
        if k > steps - keep:
            tip_y.append(chain.kinematics(s).tip_xy[1])
    return 0.5 * (max(tip_y) - min(tip_y))


def _with(chain_cfg: ChainConfig, **changes) -> ChainConfig:
    return dataclasses.replace(chain_cfg, **changes)


def size_effectiveness(
    robot: RobotConfig,
    chain_cfg: ChainConfig,
    pressure_amplitude_pa: float = 3.0e5,
    frequency_hz: float = 1.0,
    target_m: float = TARGET_TIP_AMPLITUDE_M,
) -> float:
    """The effectiveness e that gives the target in-water tip amplitude (bisection)."""
    from scipy.optimize import brentq

    def amplitude(e: float) -> float:
        c = chamber_torque_per_pressure(robot, e)
        cfg = _with(chain_cfg, torque_poly_order=1, torque_poly_coeffs=tuple(float(v) for v in c))
        return harmonic_tip_amplitude(Chain(robot, cfg), pressure_amplitude_pa, frequency_hz)[0]

    return float(brentq(lambda e: amplitude(e) - target_m, 1e-4, 1.0, xtol=1e-6))


def default_chain_config(robot: RobotConfig, chain_cfg: ChainConfig) -> tuple[ChainConfig, float]:
    """Derived defaults (stiffness, damping, linear torque) on top of ``chain_cfg``.

    The torque is the strip-model sizing times ``PANEL_TORQUE_FACTOR`` (module doc).

    Returns:
        (the new ChainConfig, the effectiveness e used).
    """
    k = beam_stiffness(robot)
    cfg = _with(chain_cfg, stiffness_nm_per_rad=tuple(float(v) for v in k))
    d = rayleigh_damping(Chain(robot, cfg))
    cfg = _with(cfg, damping_nms_per_rad=tuple(float(v) for v in d))
    e = size_effectiveness(robot, cfg) * PANEL_TORQUE_FACTOR
    c = chamber_torque_per_pressure(robot, e)
    cfg = _with(cfg, torque_poly_order=1, torque_poly_coeffs=tuple(float(v) for v in c))
    return cfg, e


def report(
    robot: RobotConfig,
    chain_cfg: ChainConfig,
    pressure_amplitude_pa: float = 3.0e5,
    frequency_hz: float = 1.0,
) -> dict:
    """Natural frequencies in air and (provisional strip theory) in water, and the fin-tip
    amplitude at ``pressure_amplitude_pa``, ``frequency_hz`` of the chain ``chain_cfg``.

    Returns:
        a JSON-ready dict: ``natural_frequencies_air_hz``, ``natural_frequencies_water_hz``,
        ``tip_amplitude_water_harmonic_m`` (linear, describing-function drag),
        ``tip_amplitude_water_simulated_m`` (time domain, quadratic drag),
        ``tip_amplitude_air_harmonic_m``, ``link_mass_kg``, ``water_added_mass_diag``.
    """
    chain = Chain(robot, chain_cfg)
    strips = strip_model(robot)
    m_a = strip_added_mass(chain, strips)
    water_amp, _ = harmonic_tip_amplitude(chain, pressure_amplitude_pa, frequency_hz)
    air_amp, _ = harmonic_tip_amplitude(chain, pressure_amplitude_pa, frequency_hz, water=False)
    return {
        "pressure_amplitude_pa": pressure_amplitude_pa,
        "frequency_hz": frequency_hz,
        "natural_frequencies_air_hz": chain.natural_frequencies().tolist(),
        "natural_frequencies_water_hz": chain.natural_frequencies(m_a).tolist(),
        "tip_amplitude_water_harmonic_m": water_amp,
        "tip_amplitude_water_simulated_m": simulated_tip_amplitude(
            chain, pressure_amplitude_pa, frequency_hz
        ),
        "tip_amplitude_air_harmonic_m": air_amp,
        "link_mass_kg": chain.inertia.mass.tolist(),
        "structural_mass_diag_kg_m2": np.diag(chain.mass_matrix(np.zeros(chain.n))).tolist(),
        "water_added_mass_diag_kg_m2": np.diag(m_a).tolist(),
    }
