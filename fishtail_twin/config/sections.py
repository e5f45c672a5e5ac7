"""The config sections: one frozen dataclass per params file (SI, unit in each name).

Each field is declared once with :func:`~fishtail_twin.config.schema.param` (unit, doc,
range or choices); cross-field rules are in each section's ``rules``. Which file holds
which section, and under which node key, is :data:`fishtail_twin.config.files.SECTIONS`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from fishtail_twin.config.fe_sections import TailStructureConfig
from fishtail_twin.config.schema import Section, param, require

__all__ = [
    "RobotConfig",
    "PumpConfig",
    "ChainConfig",
    "HydroConfig",
    "TopicSpec",
    "TopicsConfig",
    "RecorderConfig",
    "FoxgloveConfig",
    "SwimConfig",
    "SWIM_DOFS",
    "SWIM_FRICTION_LAWS",
    "PUMP_WAVEFORMS",
    "PUMP_MODES",
    "CHAIN_INTEGRATORS",
    "HYDRO_MODELS",
    "RECORDER_COMPRESSIONS",
    "RECORDER_TIME_SOURCES",
]


@dataclass(frozen=True)
class RobotConfig(Section):
    """Geometry and materials of the fish (``robot.yaml``).

    Frame (fish body frame, used everywhere): origin at the first tail joint (fore body /
    tail junction), +x forward toward the nose (the thrust direction), +y to the fish's
    left, +z up. The fore body spans x in [0, fore_body_length_m]; the tail extends to -x.
    """

    fore_body_length_m: float = param("m", "length of the rigid, meshed fore body", gt=0)
    fore_body_width_m: float = param("m", "maximum width (y) of the elliptic sections", gt=0)
    fore_body_height_m: float = param("m", "maximum height (z) of the elliptic sections", gt=0)
    n_links: int = param("1", "number of rigid bars (= torsional joints) of the tail", ge=1)
    link_length_m: tuple[float, ...] = param("m", "length of each bar, root first", gt=0)
    tail_height_m: float = param("m", "height (z) of the elastic tail", gt=0)
    tail_thickness_root_m: float = param("m", "tail thickness (y) at the root", gt=0)
    tail_thickness_tip_m: float = param("m", "tail thickness (y) at the last joint's end", gt=0)
    fin_chord_m: float = param("m", "caudal fin chord (x), rigid on the last bar", gt=0)
    fin_span_m: float = param("m", "caudal fin span (z) at its trailing edge", gt=0)
    fin_thickness_m: float = param(
        "m", "caudal fin thickness (y); the panel method models the fin as a sheet", gt=0
    )
    fin_root_fairing_length_m: float = param(
        "m", "length over which the tail's tip section closes into the fin (< fin chord)", gt=0
    )
    silicone_density_kg_m3: float = param("kg/m^3", gt=0)
    silicone_youngs_modulus_pa: float = param("Pa", gt=0)
    water_density_kg_m3: float = param("kg/m^3", gt=0)
    water_kinematic_viscosity_m2_s: float = param("m^2/s", gt=0)
    # the rigid fore body as a free body (free swimming, fishtail_twin/core/swim/body.py)
    fore_body_mass_kg: float = param("kg", "mass of the rigid fore body", gt=0)
    fore_body_com_x_m: float = param("m", "x of its centre of mass (on the axis)")
    fore_body_inertia_kg_m2: float = param(
        "kg*m^2", "its moment of inertia about +z through its centre of mass", gt=0
    )
    tail_structure: TailStructureConfig = param("", "chambers and layers (FE stage)")

    def rules(self) -> None:
        require(
            len(self.link_length_m) == self.n_links,
            "link_length_m",
            f"expected {self.n_links} lengths (n_links), got {len(self.link_length_m)}",
        )
        require(
            self.tail_thickness_tip_m <= self.tail_thickness_root_m,
            "tail_thickness_tip_m",
            "expected the tail to taper (tip thickness <= root thickness)",
        )
        require(
            self.fin_root_fairing_length_m < self.fin_chord_m,
            "fin_root_fairing_length_m",
            f"expected less than fin_chord_m = {self.fin_chord_m} m (the fairing is the "
            f"fin's root), got {self.fin_root_fairing_length_m}",
        )
        require(
            0.0 <= self.fore_body_com_x_m <= self.fore_body_length_m,
            "fore_body_com_x_m",
            f"expected a point of the fore body, in [0, {self.fore_body_length_m}] m, "
            f"got {self.fore_body_com_x_m}",
        )

    @property
    def tail_length_m(self) -> float:
        """Length of the elastic tail (sum of the bars), m."""
        return float(sum(self.link_length_m))


PUMP_WAVEFORMS = ("sine", "square", "trapezoid")
PUMP_MODES = ("harmonic", "direct")


@dataclass(frozen=True)
class PumpConfig(Section):
    """Hydraulic pump (``pump.yaml``).

    Sign convention: p is the differential chamber pressure, Pa. p > 0 fills the chambers
    on the fish's left (+y) side, which gives positive joint torques (counter-clockwise about
    +z) and swings the tail tip toward -y. The rated range bounds |p| (0 to
    ``rated_pressure_pa``); the sign only says which side is filled.
    """

    mode: str = param(
        "", "harmonic: waveform generator; direct: follow commands", choices=PUMP_MODES
    )
    waveform: str = param("", "shape of the periodic command", choices=PUMP_WAVEFORMS)
    amplitude_pa: float = param("Pa", "peak of the periodic part", ge=0)
    frequency_hz: float = param("Hz", "pump cycle frequency", gt=0)
    phase_rad: float = param("rad", "phase offset phi of sin(2 pi f t + phi)")
    bias_pa: float = param("Pa", "constant added to the periodic part")
    ramp_cycles: float = param("cycles", "length of the smooth start-up ramp", ge=0)
    trapezoid_rise_fraction: float = param("1", "rise time / period, trapezoid only", ge=0, le=1)
    lag_time_constant_s: float = param("s", "first-order hydraulic lag; 0 = ideal", ge=0)
    rated_pressure_pa: float = param("Pa", "rated maximum |p|; commands are clamped to it", gt=0)

    def rules(self) -> None:
        require(
            self.trapezoid_rise_fraction <= 0.5,
            "trapezoid_rise_fraction",
            f"expected a value in [0, 0.5], got {self.trapezoid_rise_fraction!r}",
        )
        require(
            self.amplitude_pa + abs(self.bias_pa) <= self.rated_pressure_pa,
            "amplitude_pa",
            f"expected amplitude_pa + |bias_pa| <= rated_pressure_pa = {self.rated_pressure_pa:g}"
            f" Pa, got {self.amplitude_pa:g} + {abs(self.bias_pa):g} Pa",
        )


CHAIN_INTEGRATORS = ("midpoint", "generalized_alpha")


@dataclass(frozen=True)
class ChainConfig(Section):
    """Bar-spring chain (``chain.yaml``); see :mod:`fishtail_twin.core.chain`.

    The pressure torque on joint i is odd in p:
    tau_i(p) = sign(p) * sum_k c[i, k] |p|^(k+1), with ``torque_poly_coeffs`` the flat,
    row-major (n_joints x torque_poly_order) array of c in N*m/Pa^(k+1).

    ``rated_pressure_pa`` is the largest |p| the torque is valid to: for a chain calibrated
    from FE tables, the top of its pressure table (a polynomial fit is not extrapolated).
    A run whose pressure amplitude exceeds it is refused
    (:func:`fishtail_twin.core.scenario.configure`), and a pressure beyond it at run time
    (a controller's command) gets the torque at ``rated_pressure_pa``.
    """

    n_joints: int = param("1", ge=1)
    stiffness_nm_per_rad: tuple[float, ...] = param("N*m/rad", "torsional spring per joint", gt=0)
    damping_nms_per_rad: tuple[float, ...] = param("N*m*s/rad", "structural damper per joint", ge=0)
    torque_poly_order: int = param("1", "order of the pressure-torque polynomial", ge=1)
    torque_poly_coeffs: tuple[float, ...] = param("N*m/Pa^k", "flat n_joints x order")
    rated_pressure_pa: float = param(
        "Pa", "largest |p| the pressure torque is valid to (held there beyond it)", gt=0
    )
    dt_s: float = param("s", "fixed time step of the chain (and of the coupled twin)", gt=0)
    integrator: str = param("", "time integrator", choices=CHAIN_INTEGRATORS)
    rho_infinity: float = param("1", "spectral radius at infinity (generalized-alpha)", ge=0, le=1)

    def rules(self) -> None:
        require(
            self.dt_s >= 1e-9,
            "dt_s",
            f"expected a step of at least 1 ns (sim time is integer ns), got {self.dt_s!r}",
        )
        for key in ("stiffness_nm_per_rad", "damping_nms_per_rad"):
            n = len(getattr(self, key))
            require(n == self.n_joints, key, f"expected {self.n_joints} values, got {n}")
        n = len(self.torque_poly_coeffs)
        require(
            n == self.n_joints * self.torque_poly_order,
            "torque_poly_coeffs",
            f"expected n_joints * torque_poly_order = "
            f"{self.n_joints * self.torque_poly_order} values, got {n}",
        )

    @property
    def torque_coeffs(self) -> Any:
        """Pressure-torque coefficients as an (n_joints, order) NumPy array, N*m/Pa^(k+1)."""
        import numpy as np

        return np.asarray(self.torque_poly_coeffs, dtype=float).reshape(
            self.n_joints, self.torque_poly_order
        )


HYDRO_MODELS = ("panel", "standin")


@dataclass(frozen=True)
class HydroConfig(Section):
    """Panel method (``hydro.yaml``); see :mod:`fishtail_twin.core.hydro`."""

    model: str = param(
        "", "panel: 3D panel method; standin: strip-theory stand-in", choices=HYDRO_MODELS
    )
    free_stream_speed_m_s: float = param("m/s", "towing speed U; 0 = tethered, still water", ge=0)
    body_panels_axial: int = param("1", "fore-body panels along x", ge=1)
    tail_panels_per_link: int = param("1", "tail panels along each bar", ge=1)
    fin_root_panels: int = param("1", "panels along the fin's root fairing (closed body)", ge=1)
    fin_panels_chordwise: int = param("1", "lattice rings along the fin's chord", ge=1)
    fin_panels_spanwise: int = param(
        "1",
        "lattice rings across the fin's span; every body section then has "
        "2 x fin_panels_spanwise + 4 panels around (the fin joins the body's rings)",
        ge=1,
    )
    far_field_ratio: float = param("1", "point approximations beyond this x panel size", gt=0)
    free_wake: bool = param("", "wake vertices convect with the local velocity")
    wake_max_rows: int = param("1", "rows kept; older rows are dropped (cost bound)", ge=1)
    wake_fade_rows: int = param(
        "1", "oldest rows whose influence ramps to 0 before the drop (< wake_max_rows)", ge=0
    )
    vortex_core_alpha: float = param("1", "alpha_L of the core growth model", gt=0)
    vortex_core_a1: float = param("1", "a_1 (eddy-viscosity factor) of the core model", ge=0)
    vortex_core_initial_radius_m: float = param("m", "core radius of a just-shed row", gt=0)
    wake_body_smoothing_m: float = param(
        "m", "min. layer over which an old wake panel's potential jump is smoothed", ge=0
    )
    shed_fraction: float = param(
        "1",
        "age of the newest wake line in steps (older ones at their midpoint ages); "
        "0.24529 cancels the sqrt(dt) and dt near-wake errors (docs/shed_vortex_placement.md)",
        ge=0,
        le=1,
    )
    threads: int = param("1", "numba and BLAS threads of the panel solver", ge=1)

    def rules(self) -> None:
        # Every rule the mesh builder and the solver apply (core/hydro/fish_geometry.py,
        # solver.py), so that `fishtail-twin config` refuses what they would.
        require(
            self.shed_fraction > 0,
            "shed_fraction",
            f"expected a fraction of a step in (0, 1], got {self.shed_fraction}",
        )
        require(
            self.wake_fade_rows < self.wake_max_rows,
            "wake_fade_rows",
            f"expected fewer than wake_max_rows = {self.wake_max_rows}, got {self.wake_fade_rows}",
        )


@dataclass(frozen=True)
class TopicSpec(Section):
    """One topic: name, message type and QoS."""

    name: str = param("")
    type: str = param("", "pkg/msg/Type")
    reliability: str = param("", choices=("reliable", "best_effort"))
    durability: str = param("", choices=("volatile", "transient_local"))
    depth: int = param("1", "history depth (keep last)", ge=1)

    def rules(self) -> None:
        require(self.name.startswith("/"), "name", f"expected an absolute name, got {self.name!r}")
        require(self.type.count("/") == 2, "type", f"expected 'pkg/msg/Type', got {self.type!r}")


@dataclass(frozen=True)
class TopicsConfig(Section):
    """Topic names, types and QoS (``topics.yaml``)."""

    namespace: str = param("", "namespace of every twin node")
    pressure: TopicSpec = param("")
    pressure_command: TopicSpec = param("")
    joint_states: TopicSpec = param("")
    link_poses: TopicSpec = param("")
    clock: TopicSpec = param("")
    hydro_wrench: TopicSpec = param("")
    hydro_joint_torques: TopicSpec = param("")
    hydro_link_wrench: TopicSpec = param("", "name is a prefix; link i is '<name>/link_i'")
    hydro_markers: TopicSpec = param("")
    markers_rate_hz: float = param("Hz", "publication rate of the panel/wake markers", gt=0)
    markers_reference_speed_m_s: float = param(
        "m/s",
        "U_ref of the markers' pressure coefficient Cp = (p - p_inf) / (rho U_ref^2 / 2)",
        gt=0,
    )
    markers_cp_limit: float = param("1", "|Cp| at which the panel colours saturate", gt=0)
    markers_mu_limit_m2_s: float = param("m^2/s", "|mu| at which the wake colours saturate", gt=0)
    joint_accelerations: TopicSpec = param("", "lockstep extra: qdd (stamped array)")
    hydro_added_mass: TopicSpec = param("", "lockstep extra: M_a (stamped array)")
    run_until: TopicSpec = param("", "lockstep control: advance sim time to this (s)")
    odom: TopicSpec = param("", "free mode: pose and twist of fish_body in world (odometry)")
    body_state: TopicSpec = param("", "free mode, lockstep extra: body X, Y, psi and rates")
    robot_description: TopicSpec = param("", "the tail's URDF (std_msgs/String), from the launcher")

    def specs(self) -> list[TopicSpec]:
        """Every topic of the file, in the file's order."""
        values = (getattr(self, f.name) for f in dataclasses.fields(self))
        return [v for v in values if isinstance(v, TopicSpec)]


RECORDER_COMPRESSIONS = ("zstd", "lz4", "none")
RECORDER_TIME_SOURCES = ("sim", "receive")


@dataclass(frozen=True)
class RecorderConfig(Section):
    """MCAP recorder (``recorder.yaml``); see :mod:`fishtail_twin.ros.recorder`."""

    chunk_size_bytes: int = param("B", "uncompressed size at which a chunk is written", ge=1)
    compression: str = param("", "chunk compression", choices=RECORDER_COMPRESSIONS)
    max_bag_size_bytes: int = param("B", "split to a new file past this size; 0 = never", ge=0)
    max_bag_duration_s: float = param("s", "split past this log-time span; 0 = never", ge=0)
    time_source: str = param(
        "",
        "log time: sim = message stamp / sim clock; receive = wall clock",
        choices=RECORDER_TIME_SOURCES,
    )
    discovery_period_s: float = param("s", "how often the graph is scanned for new topics", gt=0)
    queue_depth: int = param("1", "history depth of the recorder's subscriptions", ge=1)


@dataclass(frozen=True)
class FoxgloveConfig(Section):
    """Foxglove WebSocket bridge (``foxglove.yaml``); see :mod:`fishtail_twin.ros.foxglove`.

    An optional section: only the bridge reads it, so a config directory made before the
    bridge existed still loads for everything else (the bridge then names the file).
    """

    host: str = param("", "interface to bind: 127.0.0.1 (default) keeps it local")
    port: int = param("1", "TCP port; 0 = any free port", ge=0)
    message_backlog_size: int = param("1", "per-client queue; the oldest are dropped", ge=1)
    time_period_s: float = param("s", "period of the sim-time broadcast, wall clock", gt=0)

    def rules(self) -> None:
        require(bool(self.host), "host", "expected an interface address, got ''")
        require(self.port <= 65535, "port", f"expected a port in 0..65535, got {self.port}")


# --------------------------------------------------------------------------- free swimming
SWIM_DOFS = ("surge", "sway", "yaw")
SWIM_FRICTION_LAWS = ("blasius", "ittc57")


@dataclass(frozen=True)
class SwimConfig(Section):
    """Free swimming (``swim.yaml``): the fish's rigid-body DOFs, viscous drag and the
    run's guards; see :mod:`fishtail_twin.core.swim` and docs/free_swimming.md.

    Drag, body frame: surge F_x = -1/2 rho S_wet (1 + k) C_F(Re) |u| u, Re = |u| L / nu
    (L the fish's length, S_wet its wetted area), C_F from ``friction_law``; sway and yaw
    by the cross-flow principle, f_y(x) = -1/2 rho C_D h(x) |v + r x| (v + r x) per length.
    The mass and inertia of the fore body are in ``robot.yaml`` (``fore_body_*``).
    """

    body_dofs: tuple[str, ...] = param(
        "", "free rigid-body DOFs (world x = surge, y = sway, heading = yaw)", choices=SWIM_DOFS
    )
    initial_speed_m_s: float = param("m/s", "surge speed at t = 0 (0 = from rest)", ge=0)
    release_time_s: float = param(
        "s", "surge held (towed at initial_speed_m_s) until this time, then free", ge=0
    )
    friction_law: str = param(
        "",
        "blasius: laminar 1.328/sqrt(Re); ittc57: 0.075/(log10 Re - 2)^2",
        choices=SWIM_FRICTION_LAWS,
    )
    friction_min_reynolds: float = param(
        "1", "C_F is held at its value at this Re below it (flat-plate laws' floor)", gt=0
    )
    form_factor: float = param("1", "1 + k: form drag as a factor on skin friction", ge=1)
    cross_flow_drag_coefficient: float = param(
        "1", "C_D of the sections in cross flow (sway, yaw), on the lateral area", ge=0
    )
    max_speed_m_s: float = param("m/s", "a run stops (diverged) beyond this body speed", gt=0)
    max_yaw_rate_rad_s: float = param("rad/s", "a run stops (diverged) beyond this yaw rate", gt=0)

    def rules(self) -> None:
        require(
            len(set(self.body_dofs)) == len(self.body_dofs),
            "body_dofs",
            f"expected each DOF once, got {list(self.body_dofs)}",
        )
