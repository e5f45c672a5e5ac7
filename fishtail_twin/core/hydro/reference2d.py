"""2-D unsteady source-doublet panel method: the project's converged reference for sections.

A closed symmetric NACA 4-digit section heaves and pitches in a uniform stream, with the 3-D
solver's formulation in 2-D, so that a thick wing's midspan section can be validated against
a converged thick-section solution rather than Theodorsen's flat plate (derivations,
convergence and measured numbers: ``docs/reference2d.md``). Katz & Plotkin, *Low-Speed
Aerodynamics*, 2nd ed. (2001):

* constant-strength source and doublet panels (§10.2), internal Dirichlet condition (zero
  perturbation potential inside, §11.5), sources sigma = n . (V_body - U e_x);
* Morino's Kutta condition (newest wake doublet = mu_upper - mu_lower of the trailing-edge
  panels) and a wake of constant doublet panels convected by the free stream (§13.8, §13.12);
  the newest shed vortex sits ``shed_fraction`` f of a step behind the trailing edge;
* the unsteady Bernoulli equation on the body (§13.12), integrated over the panels:
  Cp = |U e_x - V_b|^2 - q_t^2 + 2 d(mu)/dt, q_t = (U e_x - V_b) . t - d(mu)/ds (U = 1).

Frames and signs (chord c = 1, U = 1, rho = 1; coefficients per (1/2) rho U^2 c): body frame
with the leading edge at x = 0, the trailing edge at x = 1, y up, free stream +x.
Theodorsen's conventions (NACA Report 496, 1935): heave h positive *down*, pitch alpha nose
*up* (clockwise here) about the pivot x_p; lift up; moment nose-up about the pivot; thrust
C_T along -x; power C_P done by the section on the fluid. Complex amplitudes: x(t) =
Re(X e^{i omega t}), so h = h0 sin(omega t) has h_hat = -i h0.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy import linalg, optimize, special
from threadpoolctl import threadpool_limits

from fishtail_twin.core.harmonics import first_harmonic
from fishtail_twin.core.hydro.shapes import naca4_thickness
from fishtail_twin.errors import HydroError, InputError

__all__ = [
    "hurwitz_zeta",
    "optimal_shed_fraction",
    "trailing_edge_exponent",
    "SHED_FRACTION_OPTIMAL",
    "section_nodes",
    "SectionMotion",
    "Section2DRun",
    "simulate",
    "ConvergedReference",
    "converged_reference",
]

_TWO_PI = 2.0 * math.pi


# --------------------------------------------------------------------------- shed fraction
def hurwitz_zeta(s: float, a: float, n_direct: int = 10, n_bernoulli: int = 10) -> float:
    """Hurwitz zeta function zeta(s, a) = sum_{j>=0} (j + a)^-s, continued to s < 1.

    Euler-Maclaurin summation (Abramowitz & Stegun 23.1.30; DLMF §25.11(iii)) after
    ``n_direct`` terms: the tail sum_{j>=N} (j + a)^-s becomes (N + a)^(1-s)/(s - 1) +
    (N + a)^-s/2 + sum_k B_2k/(2k)! (s)_(2k-1) (N + a)^(-s-2k+1), (s)_m the rising
    factorial. Valid for a > 0, s != 1; about 1e-15 with the defaults.
    """
    if a <= 0.0 or s == 1.0:
        raise InputError(f"hurwitz_zeta needs a > 0 and s != 1, got s={s}, a={a}")
    x = n_direct + a
    total = sum((j + a) ** -s for j in range(n_direct)) + x ** (1 - s) / (s - 1) + x**-s / 2
    bern, rising = special.bernoulli(2 * n_bernoulli), s  # rising = (s)_(2k-1)
    for k in range(1, n_bernoulli + 1):
        total += bern[2 * k] / math.factorial(2 * k) * rising * x ** (-s - 2 * k + 1)
        rising *= (s + 2 * k - 1) * (s + 2 * k)
    return float(total)


@functools.lru_cache(maxsize=32)
def optimal_shed_fraction(exponent: float = 0.5) -> float:
    """The shed fraction f in (0, 1) with zeta(exponent, f) = 0 (0.3027 for exponent 1/2).

    The Kutta condition feels a wake vortex at distance x behind the trailing edge through a
    kernel ~ x^-s, s = pi / (2 pi - tau) for a trailing-edge angle tau (s = 1/2 for a cusp or
    a plate), so the near-wake error of the circulation goes like zeta(s, f) (U dt)^(1 - s)
    (``docs/reference2d.md``). zeta(s, f) -> +inf as f -> 0 and zeta(s, 1) = zeta(s) < 0.
    """
    if not 0.0 < exponent < 1.0:
        raise InputError(f"exponent must be in (0, 1), got {exponent}")
    return float(optimize.brentq(lambda f: hurwitz_zeta(exponent, f), 0.05, 0.95, xtol=1e-14))


def trailing_edge_exponent(thickness_ratio: float) -> float:
    """Kernel exponent s = pi / (2 pi - tau) at the closed trailing edge of a NACA 00xx.

    tau is the trailing-edge angle (about 16.5 deg for NACA 0012: s = 0.524); near a wedge of
    exterior angle 2 pi - tau the conformal map goes like z^(pi / (2 pi - tau)).
    """
    eps = 1e-7
    slope = (naca4_thickness(np.array([1.0 - eps]), thickness_ratio)[0]) / eps
    return math.pi / (2.0 * math.pi - 2.0 * math.atan(slope))


SHED_FRACTION_OPTIMAL: float = optimal_shed_fraction()


# --------------------------------------------------------------------------- geometry
def section_nodes(thickness_ratio: float, n_side: int) -> np.ndarray:
    """Panel vertices of a closed NACA 00xx section, (2 n_side + 1, 2), chord 1.

    Cosine spacing x = (1 + cos beta)/2 with beta uniform, ``n_side`` panels per side,
    ordered trailing edge -> lower side -> leading edge -> upper side -> trailing edge
    (clockwise, so the outward normal is the left normal of each panel). Half-thickness from
    :func:`~fishtail_twin.core.hydro.shapes.naca4_thickness` (closed trailing edge).
    """
    if not 0.0 < thickness_ratio <= 0.5:
        raise InputError(f"thickness_ratio must be in (0, 0.5], got {thickness_ratio}")
    if n_side < 4:
        raise InputError(f"n_side must be >= 4 panels per side, got {n_side}")
    beta = _TWO_PI * np.arange(2 * n_side + 1) / (2 * n_side)
    x = 0.5 * (1.0 + np.cos(beta))
    y = naca4_thickness(x, thickness_ratio)
    y[: n_side + 1] *= -1.0
    y[0] = y[-1] = 0.0
    return np.stack([x, y], axis=1)


def _panel_potentials(z: np.ndarray, za: np.ndarray, zb: np.ndarray) -> tuple[np.ndarray, ...]:
    """(P, N) potentials at z (P,) of unit source and doublet panels za -> zb (N,), complex.

    K&P §10.2.1-10.2.2 in panel coordinates x + iy = (z - za) conj(t), t the unit tangent, y
    along the left normal n: source (1/2pi) int ln r ds, doublet (1/2pi) int d(ln r)/dn_Q ds =
    -theta/(2pi), theta = arg((zb - z)/(za - z)) the angle the panel subtends (> 0 on the +n
    side), so that the potential jumps by phi(+n) - phi(-n) = -mu across it.
    """
    length = np.abs(zb - za)
    local = (z[:, None] - za) * np.conj(zb - za) / length
    x, y = local.real, local.imag
    theta = np.angle((zb - z[:, None]) / (za - z[:, None]))
    logs = (length - x) * np.log(np.abs(z[:, None] - zb) ** 2) + x * np.log(np.abs(local) ** 2)
    return (logs - 2.0 * length) / (4.0 * math.pi) + y * theta / _TWO_PI, -theta / _TWO_PI


def _doublet_chain(z: np.ndarray, w: np.ndarray) -> np.ndarray:
    """(P, K-1) potentials at z (P,) of unit doublet panels w[j] -> w[j+1], w (K,), complex."""
    return np.angle((w[None, 1:] - z[:, None]) / (w[None, :-1] - z[:, None])) / -_TWO_PI


# --------------------------------------------------------------------------- time marching
_FAR_RADIUS = 1.5  # wake vertices farther than this from the mid-chord use the expansion
_FAR_TERMS = 24  # terms of the local expansion; error ~ (0.51 / 1.5)^24 ~ 1e-11


@dataclass(frozen=True)
class SectionMotion:
    """A NACA 00xx section heaving and pitching in a uniform stream (module conventions).

    Attributes:
        thickness_ratio: t/c of the section.
        k: reduced frequency omega b / U, b = c/2.
        heave: h0/c, h(t) = h0 sin(omega t), positive down.
        pitch: alpha0 (rad), alpha(t) = alpha0 sin(omega t + pitch_phase), nose up.
        pivot: x_p/c, the pitch axis.
        pitch_phase: rad; pitch leads heave by it.
    """

    thickness_ratio: float = 0.12
    k: float = 0.5
    heave: float = 0.0
    pitch: float = 0.0
    pivot: float = 0.25
    pitch_phase: float = 0.0

    def __post_init__(self) -> None:
        if not 0.0 < self.thickness_ratio <= 0.5:
            raise InputError(f"thickness_ratio must be in (0, 0.5], got {self.thickness_ratio}")
        if not self.k > 0.0:
            raise InputError(f"k must be > 0 (reduced frequency), got {self.k}")
        if self.heave == 0.0 and self.pitch == 0.0:
            raise InputError("SectionMotion needs a heave or a pitch amplitude")


@dataclass(frozen=True)
class _SectionLoads:
    """Harmonics and means shared by a run and a converged reference."""

    params: dict
    cl_hat: complex
    cm_hat: complex
    ct_mean: float
    cp_mean: float

    @property
    def efficiency(self) -> float:
        """Propulsive efficiency C_T / C_P (nan if C_P = 0)."""
        return self.ct_mean / self.cp_mean if self.cp_mean != 0.0 else math.nan


@dataclass(frozen=True)
class Section2DRun(_SectionLoads):
    """One run of :func:`simulate` (signs and units: module docstring).

    Attributes:
        params: the arguments of the run (``motion``, ``n_side``, ...).
        cl_hat, cm_hat: last-cycle first harmonics of C_L and C_M (C_L ~ Re(cl_hat e^{iwt})).
        ct_mean, cp_mean: last-cycle means of C_T and of C_P = P / (rho U^3 c / 2).
        t: (Nt,) time (c/U); cl, cm, ct, cpow: (Nt,) the coefficients against time;
        circulation: (Nt,) bound circulation Gamma/(U c), clockwise (= -mu_wake).
    """

    t: np.ndarray
    cl: np.ndarray
    cm: np.ndarray
    ct: np.ndarray
    cpow: np.ndarray
    circulation: np.ndarray


@dataclass(frozen=True)
class _Body:
    """Fixed panel data of a section in its body frame (complex x + iy)."""

    zmid: np.ndarray  # (M,) collocation points (panel midpoints)
    nrm: np.ndarray  # (M,) outward unit normals, complex
    length: np.ndarray  # (M,) panel lengths
    arc: np.ndarray  # (M,) arc length of the midpoints from the lower trailing edge
    lu: tuple  # LU factors of the doublet matrix D (self-influence = +1/2, inner limit)
    kutta_row: np.ndarray  # (M,) r = D^-T v, v = e_upper - e_lower: v . D^-1 b = r . b
    src_modes: np.ndarray  # (3, M) S n_x, S n_y, S g0, g0 = -Im(conj(n) z): -S sigma modes
    zeta_pow: np.ndarray  # (M, P) (z - 1/2)^p / p, p = 1..P: far-wake expansion


@functools.lru_cache(maxsize=6)  # 20 MB each at 800 panels per side
def _section_body(thickness_ratio: float, n_side: int) -> _Body:
    nodes = section_nodes(thickness_ratio, n_side) @ np.array([1.0, 1j])
    a, b = nodes[:-1], nodes[1:]
    m, length, zmid = a.size, np.abs(b - a), 0.5 * (a + b)
    nrm = 1j * (b - a) / length  # outward = left normal (clockwise order)
    src, dbl = _panel_potentials(zmid, a, b)
    dbl[np.arange(m), np.arange(m)] = 0.5  # inner limit of the self-influence (K&P §11.5)
    lu = linalg.lu_factor(dbl)
    v = np.zeros(m)
    v[-1], v[0] = 1.0, -1.0
    powers = np.arange(1, _FAR_TERMS + 1)
    return _Body(
        zmid=zmid,
        nrm=nrm,
        length=length,
        arc=np.concatenate([[0.0], np.cumsum(0.5 * (length[:-1] + length[1:]))]),
        lu=lu,
        kutta_row=linalg.lu_solve(lu, v, trans=1),
        src_modes=np.stack([src @ nrm.real, src @ nrm.imag, src @ -(np.conj(nrm) * zmid).imag]),
        zeta_pow=(zmid - 0.5)[:, None] ** powers / powers,
    )


def _known_wake_potential(body: _Body, wz: np.ndarray, strengths: np.ndarray) -> np.ndarray:
    """(M,) potential at the collocation points of the known wake panels wz[j-1] -> wz[j].

    ``wz`` (n+1,) complex body-frame vertices 1..n+1, ``strengths`` (n,) doublets of panels
    1..n. Near vertices: the principal arguments of (w - z) summed by parts (all vertices lie
    downstream of the trailing edge, so Re(w - z) > 0 and no branch is crossed). Vertices
    beyond ``_FAR_RADIUS`` of the mid-chord: the local expansion of log(w - z) about z = 1/2
    (arg(w - z) = arg(w - 1/2) - Im sum_p (z - 1/2)^p / (p (w - 1/2)^p)).
    """
    n = strengths.size
    phi = np.zeros(body.zmid.size)
    if n == 0:
        return phi
    far = np.abs(wz - 0.5) > _FAR_RADIUS
    nn = min(n, wz.size - (far.size if far.all() else int(np.argmin(far[::-1]))))
    if nn > 0:  # near panels 1..nn, vertices wz[0..nn]
        w = np.zeros(nn + 1)
        w[1:] += strengths[:nn]
        w[:-1] -= strengths[:nn]
        if wz[: nn + 1].real.min() > 1.0:
            phi -= np.angle(wz[None, : nn + 1] - body.zmid[:, None]) @ w / _TWO_PI
        else:  # a vertex beside the body (large pitch): per-panel angles
            phi += _doublet_chain(body.zmid, wz[: nn + 1]) @ strengths[:nn]
    if nn < n:  # far panels nn+1..n, vertices wz[nn..n]
        dz = wz[nn:] - 0.5
        g = np.cumprod(np.broadcast_to((1.0 / dz)[:, None], (dz.size, _FAR_TERMS)), axis=1)
        s_far = strengths[nn:]
        theta = np.sum(s_far * np.angle(dz[1:] / dz[:-1]))
        phi -= (theta - (body.zeta_pow @ (s_far @ (g[1:] - g[:-1]))).imag) / _TWO_PI
    return phi


@threadpool_limits.wrap(limits=1, user_api="blas")  # small solves; 2 cores shared
def simulate(
    motion: SectionMotion,
    n_side: int = 100,
    steps_per_cycle: int = 128,
    cycles: float = 3.0,
    shed_fraction: float = SHED_FRACTION_OPTIMAL,
) -> Section2DRun:
    """Time-march a heaving and pitching NACA 00xx section from rest (prescribed wake).

    The Kutta condition is a rank-one update of the body matrix, factorized once
    (body-on-body influences do not change under rigid motion). Wake vertex j >= 1 has age
    (j - 1 + f) dt and sits where the trailing edge was at t - age, convected by U since:
    the wake is the trailing edge's path through the still fluid.

    Args:
        motion: the section and its kinematics.
        n_side: panels per side (cosine spaced). steps_per_cycle: time steps per period.
        cycles: periods simulated; the last one is analysed.
        shed_fraction: f, the newest shed vortex sits f U dt behind the trailing edge.

    Returns:
        The run: last-cycle harmonics and means, and the time series.
    """
    if not 0.0 < shed_fraction <= 1.0:
        raise InputError(f"shed_fraction must be in (0, 1], got {shed_fraction}")
    if steps_per_cycle < 8 or cycles < 1.0:
        raise InputError("need steps_per_cycle >= 8 and cycles >= 1")
    params = dict(locals())
    heave, pitch, pivot, pitch_phase = motion.heave, motion.pitch, motion.pivot, motion.pitch_phase
    body = _section_body(motion.thickness_ratio, n_side)
    zmid, nrm = body.zmid, body.nrm
    omega = 2.0 * motion.k
    dt = _TWO_PI / omega / steps_per_cycle
    n_steps = int(round(steps_per_cycle * cycles))
    t = np.arange(n_steps + 2) * dt  # one step more, so that d(mu)/dt is central at the end

    def pose(tt):  # h, alpha, dh/dt, dalpha/dt
        e = np.exp(1j * omega * tt)
        eh, ea = heave * e, pitch * np.exp(1j * pitch_phase) * e
        return eh.imag, ea.imag, omega * eh.real, omega * ea.real

    h, al, hd, ald = pose(t)
    rot = np.exp(1j * al)  # body-from-world rotation (nose up = clockwise in the world)
    # U e_x - V_body at the collocation points, body axes: (Nt, M)
    drift = rot * (1.0 + 1j * hd)
    rel = drift[:, None] + 1j * ald[:, None] * (zmid - pivot)[None]
    # -S sigma with sigma = -n.rel = -(n_x Re(drift) + n_y Im(drift) + alpha_dot g),
    # g = -Im(conj(n) (z - x_p)) = g0 - x_p n_y
    rhs = np.stack([drift.real, drift.imag - ald * pivot, ald], axis=1) @ body.src_modes
    # wake vertices in the fluid frame (moving with U), one released per step
    tr = t - shed_fraction * dt
    hr, alr, _, _ = pose(tr)
    release = pivot + np.exp(-1j * alr) * (1.0 - pivot) - 1j * hr - tr
    mu_wake = np.zeros(n_steps + 2)
    for n in range(n_steps + 2):
        wz = pivot + rot[n] * (release[n::-1] + t[n] + 1j * h[n] - pivot)  # body frame
        rhs[n] -= _known_wake_potential(body, wz, mu_wake[n - 1 :: -1] if n else mu_wake[:0])
        # Kutta panel TE -> wz[0], strength v.mu = mu_upper - mu_lower: rank-one update
        u = _doublet_chain(zmid, np.array([1.0, wz[0]]))[:, 0]
        mu_wake[n] = (body.kutta_row @ rhs[n]) / (1.0 + body.kutta_row @ u)
        rhs[n] -= u * mu_wake[n]
    mu = linalg.lu_solve(body.lu, rhs.T).T  # D mu = rhs - u mu_wake, all steps at once
    if not np.all(np.isfinite(mu)):
        raise HydroError(f"non-finite doublet strengths in the 2-D run {params}")

    # unsteady Bernoulli on the body (K&P §13.12), central differences in s and t
    tang = -1j * nrm
    dmu_ds = np.gradient(mu, body.arc, axis=1, edge_order=2)
    qt = tang.real * rel.real + tang.imag * rel.imag - dmu_ds
    cp = np.abs(rel) ** 2 - qt**2 + 2.0 * np.gradient(mu, dt, axis=0, edge_order=2)
    f_panel = -(cp * body.length) * nrm  # force on each panel / (rho U^2 c / 2), body axes
    f_world = np.conj(rot) * f_panel.sum(axis=1)
    series = {
        "cl": f_world.imag,
        "cm": -np.sum((np.conj(zmid - pivot) * f_panel).imag, axis=1),
        "ct": -f_world.real,
        "cpow": -np.sum((np.conj(rot[:, None] - rel) * f_panel).real, axis=1),  # -F . V_b
        "circulation": -mu_wake,
    }
    last = slice(n_steps + 1 - steps_per_cycle, n_steps + 1)
    return Section2DRun(
        params=params,
        cl_hat=first_harmonic(t[last], series["cl"][last], omega, trend=True, overtones=2),
        cm_hat=first_harmonic(t[last], series["cm"][last], omega, trend=True, overtones=2),
        ct_mean=float(np.mean(series["ct"][last])),
        cp_mean=float(np.mean(series["cpow"][last])),
        t=t[:-1],
        **{key: value[:-1] for key, value in series.items()},
    )


# --------------------------------------------------------------------------- convergence
def _extrapolate(v: np.ndarray) -> tuple[float, float, float]:
    """Richardson limit, error estimate and observed order of v at refinement ratio 2.

    ``v`` (3,) on levels refined by 2 in both panels and steps: the leading error is of
    first order along this diagonal (``docs/reference2d.md``). The observed order p =
    log2(d1/d2) (d1, d2 the changes between the levels) is used clipped to [1, 2]; the error
    estimate is the spread to the first-order limit (or, for p < 1, to the limit at the
    observed p), plus 10 % of the last change. Not monotone: v[2] and the larger change.
    """
    d1, d2 = v[1] - v[0], v[2] - v[1]
    if d1 * d2 <= 0.0 or d1 == d2:  # not monotone: no extrapolation, the larger change
        return float(v[2]), float(max(abs(d1), abs(d2))), math.nan
    p_obs = math.log2(d1 / d2)
    p_obs = min(max(p_obs, 0.5), 3.0)
    p = min(max(p_obs, 1.0), 2.0)
    value = v[2] + d2 / (2.0**p - 1.0)
    spread = abs(value - (v[2] + d2 / (2.0**p_obs - 1.0))) + abs(value - (v[2] + d2))
    return float(value), float(spread + 0.1 * abs(d2)), float(p_obs)


@dataclass(frozen=True)
class ConvergedReference(_SectionLoads):
    """A converged 2-D section solution with its estimated discretization error.

    Attributes:
        params: the arguments of :func:`converged_reference` (shed_fraction resolved).
        cl_hat, cm_hat: extrapolated complex first harmonics of C_L and C_M (pivot, nose-up).
        ct_mean, cp_mean: extrapolated mean thrust and power coefficients.
        errors: estimated errors: ``cl_amplitude``, ``cm_amplitude`` (relative, of |cl_hat|
            and |cm_hat|), ``cl_phase_deg`` (degrees), ``ct``, ``cp`` (absolute).
        order: observed convergence order of |C_L| along the refinement.
        runs: the three refined runs, coarse to fine (with their time series).
    """

    errors: dict
    order: float
    runs: tuple[Section2DRun, ...]


def _extrapolate_complex(z: list[complex]) -> tuple[complex, float, float]:
    """(limit, relative amplitude error, phase error in degrees) of complex amplitudes."""
    amp, amp_err, _ = _extrapolate(np.abs(z))
    phase, phase_err, _ = _extrapolate(np.unwrap(np.angle(z)))
    return amp * complex(math.cos(phase), math.sin(phase)), amp_err / amp, math.degrees(phase_err)


@functools.lru_cache(maxsize=64)
def converged_reference(
    motion: SectionMotion,
    n_side: int = 100,
    steps_per_cycle: int = 50,
    cycles: float = 3.0,
    shed_fraction: float | None = None,
) -> ConvergedReference:
    """Converged loads of a heaving/pitching section: three refinements and Richardson.

    Runs :func:`simulate` at (n_side, steps_per_cycle) x 1, 2, 4 (panels and steps refined
    together, so that the newest wake vortex stays well outside the trailing-edge panels,
    where the near-wake analysis holds) and extrapolates each output with
    :func:`_extrapolate`. The default shed fraction is :func:`optimal_shed_fraction` of the
    section's :func:`trailing_edge_exponent`, which removes the (U dt)^(1-s) term (the
    limit does not depend on it). Results are cached (same arguments: same object).

    Args:
        motion: the section and its kinematics.
        n_side, steps_per_cycle: the coarsest level (finest: 4x each). cycles: simulated.
        shed_fraction: f, or None for the trailing-edge optimum.

    Returns:
        The extrapolated values with their estimated errors and the three runs.
    """
    params = dict(locals())
    if shed_fraction is None:
        exponent = trailing_edge_exponent(motion.thickness_ratio)
        params["shed_fraction"] = optimal_shed_fraction(exponent)
    runs = tuple(
        simulate(**{**params, "n_side": n_side * r, "steps_per_cycle": steps_per_cycle * r})
        for r in (1, 2, 4)
    )
    cl, cl_err, cl_ph_err = _extrapolate_complex([r.cl_hat for r in runs])
    cm, cm_err, _ = _extrapolate_complex([r.cm_hat for r in runs])
    ct, ct_err, _ = _extrapolate(np.array([r.ct_mean for r in runs]))
    cpw, cp_err, _ = _extrapolate(np.array([r.cp_mean for r in runs]))
    errors = dict(cl_amplitude=cl_err, cl_phase_deg=cl_ph_err, cm_amplitude=cm_err)
    errors.update(ct=ct_err, cp=cp_err)
    order = _extrapolate(np.abs([r.cl_hat for r in runs]))[2]
    return ConvergedReference(params, cl, cm, ct, cpw, errors, order, runs)
