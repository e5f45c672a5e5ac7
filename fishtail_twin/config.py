"""Configuration: ROS params-file YAML in ``msgs_config/`` loaded into frozen dataclasses.

Every file has the ROS 2 ``--params-file`` form::

    /fishtail/pump:
      ros__parameters:
        amplitude_pa: 300000.0
        ...

The keys under ``ros__parameters`` are exactly the fields of one dataclass here; a nested
mapping is a nested dataclass (ROS flattens it to dotted parameter names). All values are
SI; each field's unit is in its name or in its ``metadata["unit"]``. The YAML files are the
single source of default values: the dataclasses have no defaults of their own.

Every problem (missing file, YAML syntax, unknown or missing key, wrong type, value out of
physical range) raises :class:`~fishtail_twin.errors.ConfigError` naming the file and key.
"""

from __future__ import annotations

import dataclasses
import math
import os
import typing
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from fishtail_twin.errors import ConfigError

__all__ = [
    "TailStructureConfig",
    "RobotConfig",
    "PumpConfig",
    "ChainConfig",
    "HydroConfig",
    "TopicSpec",
    "TopicsConfig",
    "RecorderConfig",
    "TwinConfig",
    "CONFIG_FILES",
    "default_config_dir",
    "load_config",
    "load_section",
    "from_params",
    "to_params",
    "write_params_file",
    "type_name",
    "leaf_fields",
    "nest_dotted",
    "FeConfig",
    "FE_CONFIG_FILE",
    "load_fe_config",
]


# --------------------------------------------------------------------------- field helpers
def _f(unit: str, check: str | None = None, doc: str = "", choices: tuple = ()) -> Any:
    """A dataclass field with its unit and range check in ``metadata``.

    ``check`` is one of ``">0"``, ``">=0"``, ``"0..1"`` (closed), ``"int>=1"``; for tuples it
    applies to every element.
    """
    return field(metadata={"unit": unit, "check": check, "doc": doc, "choices": choices})


_CHECKS = {
    ">0": (lambda v: v > 0, "a value > 0"),
    ">=0": (lambda v: v >= 0, "a value >= 0"),
    "0..1": (lambda v: 0 <= v <= 1, "a value in [0, 1]"),
    ">=1": (lambda v: v >= 1, "a value >= 1"),
}


def _validate_fields(obj: Any) -> None:
    """Range- and choice-check every field of a config dataclass from its metadata."""
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        check = f.metadata.get("check")
        choices = f.metadata.get("choices") or ()
        values = value if isinstance(value, tuple) else (value,)
        for v in values:
            if isinstance(v, float) and not math.isfinite(v):
                raise ConfigError(f"expected a finite number, got {v!r}", key=f.name)
            if check:
                ok, what = _CHECKS[check]
                if not ok(v):
                    unit = f.metadata.get("unit", "")
                    raise ConfigError(
                        f"expected {what}{f' (in {unit})' if unit else ''}, got {v!r}", key=f.name
                    )
            if choices and v not in choices:
                raise ConfigError(f"expected one of {list(choices)}, got {v!r}", key=f.name)


def _require(cond: bool, key: str, message: str) -> None:
    if not cond:
        raise ConfigError(message, key=key)


# --------------------------------------------------------------------------- sections
@dataclass(frozen=True)
class TailStructureConfig:
    """Inside of the elastic tail for the finite-element stage (``robot.yaml``,
    ``tail_structure``); see :mod:`fishtail_twin.fe.geometry` and ``docs/fe_model.md``.

    The tail is split at y = 0 by the neutral layer. Each side holds
    ``chambers_per_side`` chambers spread evenly along the tail (chamber i centred at
    x = -(i + 1/2) L / n), joined by a channel along mid-height. Chamber walls: inner (to
    the neutral layer, y), outer (the skin, y, following the taper), caps (top and bottom,
    z). Wall and layer values are design choices of the default robot (no dimension
    drawing of the paper's tail is available); the material values cite their source in
    ``robot.yaml``.
    """

    chambers_per_side: int = _f("1", ">=1", "chambers on each side of the neutral layer")
    chamber_length_m: float = _f("m", ">0", "chamber length along the tail (x)")
    chamber_inner_wall_m: float = _f("m", ">0", "silicone between chamber and neutral layer")
    chamber_outer_wall_m: float = _f("m", ">0", "skin between chamber and tail side (y)")
    chamber_cap_m: float = _f("m", ">0", "top and bottom walls of a chamber (z)")
    channel_width_m: float = _f("m", ">0", "feed channel width (y), from the inner wall")
    channel_height_m: float = _f("m", ">0", "feed channel height (z), at mid-height")
    neutral_layer_thickness_m: float = _f("m", ">0", "stiff sheet at y = 0 (membrane)")
    neutral_layer_youngs_modulus_pa: float = _f("Pa", ">0")
    neutral_layer_poisson_ratio: float = _f("1", ">=0")
    silicone_poisson_ratio: float = _f("1", ">=0", "small-strain value; < 0.5")

    def __post_init__(self) -> None:
        _validate_fields(self)
        for key in ("neutral_layer_poisson_ratio", "silicone_poisson_ratio"):
            _require(
                getattr(self, key) < 0.5, key, f"expected a value < 0.5, got {getattr(self, key)!r}"
            )


@dataclass(frozen=True)
class RobotConfig:
    """Geometry and materials of the fish (``robot.yaml``).

    Frame (fish body frame, used everywhere): origin at the first tail joint (fore body /
    tail junction), +x forward toward the nose (the thrust direction), +y to the fish's
    left, +z up. The fore body spans x in [0, fore_body_length_m]; the tail extends to -x.
    """

    fore_body_length_m: float = _f("m", ">0", "length of the rigid, meshed fore body")
    fore_body_width_m: float = _f("m", ">0", "maximum width (y) of the elliptic sections")
    fore_body_height_m: float = _f("m", ">0", "maximum height (z) of the elliptic sections")
    n_links: int = _f("1", ">=1", "number of rigid bars (= torsional joints) of the tail")
    link_length_m: tuple[float, ...] = _f("m", ">0", "length of each bar, root first")
    tail_height_m: float = _f("m", ">0", "height (z) of the elastic tail")
    tail_thickness_root_m: float = _f("m", ">0", "tail thickness (y) at the root")
    tail_thickness_tip_m: float = _f("m", ">0", "tail thickness (y) at the last joint's end")
    fin_chord_m: float = _f("m", ">0", "caudal fin chord (x), rigid on the last bar")
    fin_span_m: float = _f("m", ">0", "caudal fin span (z) at its trailing edge")
    fin_thickness_m: float = _f(
        "m", ">0", "caudal fin thickness (y); the panel method models the fin as a sheet"
    )
    fin_root_fairing_length_m: float = _f(
        "m", ">0", "length over which the tail's tip section closes into the fin (< fin chord)"
    )
    silicone_density_kg_m3: float = _f("kg/m^3", ">0")
    silicone_youngs_modulus_pa: float = _f("Pa", ">0")
    water_density_kg_m3: float = _f("kg/m^3", ">0")
    water_kinematic_viscosity_m2_s: float = _f("m^2/s", ">0")
    tail_structure: TailStructureConfig = _f("", None, "chambers and layers (FE stage)")

    def __post_init__(self) -> None:
        _validate_fields(self)
        _require(
            len(self.link_length_m) == self.n_links,
            "link_length_m",
            f"expected {self.n_links} lengths (n_links), got {len(self.link_length_m)}",
        )
        _require(
            self.tail_thickness_tip_m <= self.tail_thickness_root_m,
            "tail_thickness_tip_m",
            "expected the tail to taper (tip thickness <= root thickness)",
        )
        _require(
            self.fin_root_fairing_length_m < self.fin_chord_m,
            "fin_root_fairing_length_m",
            f"expected less than fin_chord_m = {self.fin_chord_m} m (the fairing is the "
            f"fin's root), got {self.fin_root_fairing_length_m}",
        )

    @property
    def tail_length_m(self) -> float:
        """Length of the elastic tail (sum of the bars), m."""
        return float(sum(self.link_length_m))


PUMP_WAVEFORMS = ("sine", "square", "trapezoid")
PUMP_MODES = ("harmonic", "direct")


@dataclass(frozen=True)
class PumpConfig:
    """Hydraulic pump (``pump.yaml``).

    Sign convention: p is the differential chamber pressure, Pa. p > 0 fills the chambers
    on the fish's left (+y) side, which gives positive joint torques (counter-clockwise about
    +z) and swings the tail tip toward -y. The rated range bounds |p| (0 to
    ``rated_pressure_pa``); the sign only says which side is filled.
    """

    mode: str = _f("", None, "harmonic: waveform generator; direct: follow commands", PUMP_MODES)
    waveform: str = _f("", None, "shape of the periodic command", PUMP_WAVEFORMS)
    amplitude_pa: float = _f("Pa", ">=0", "peak of the periodic part")
    frequency_hz: float = _f("Hz", ">0", "pump cycle frequency")
    phase_rad: float = _f("rad", None, "phase offset phi of sin(2 pi f t + phi)")
    bias_pa: float = _f("Pa", None, "constant added to the periodic part")
    ramp_cycles: float = _f("cycles", ">=0", "length of the smooth start-up ramp")
    trapezoid_rise_fraction: float = _f("1", "0..1", "rise time / period, trapezoid only")
    lag_time_constant_s: float = _f("s", ">=0", "first-order hydraulic lag; 0 = ideal")
    rated_pressure_pa: float = _f("Pa", ">0", "rated maximum |p|; commands are clamped to it")

    def __post_init__(self) -> None:
        _validate_fields(self)
        _require(
            self.trapezoid_rise_fraction <= 0.5,
            "trapezoid_rise_fraction",
            f"expected a value in [0, 0.5], got {self.trapezoid_rise_fraction!r}",
        )
        _require(
            self.amplitude_pa + abs(self.bias_pa) <= self.rated_pressure_pa,
            "amplitude_pa",
            f"expected amplitude_pa + |bias_pa| <= rated_pressure_pa = {self.rated_pressure_pa:g}"
            f" Pa, got {self.amplitude_pa:g} + {abs(self.bias_pa):g} Pa",
        )


CHAIN_INTEGRATORS = ("midpoint", "generalized_alpha")


@dataclass(frozen=True)
class ChainConfig:
    """Bar-spring chain (``chain.yaml``); see :mod:`fishtail_twin.core.chain`.

    The pressure torque on joint i is odd in p:
    tau_i(p) = sign(p) * sum_k c[i, k] |p|^(k+1), with ``torque_poly_coeffs`` the flat,
    row-major (n_joints x torque_poly_order) array of c in N*m/Pa^(k+1).
    """

    n_joints: int = _f("1", ">=1")
    stiffness_nm_per_rad: tuple[float, ...] = _f("N*m/rad", ">0", "torsional spring per joint")
    damping_nms_per_rad: tuple[float, ...] = _f("N*m*s/rad", ">=0", "structural damper per joint")
    torque_poly_order: int = _f("1", ">=1", "order of the pressure-torque polynomial")
    torque_poly_coeffs: tuple[float, ...] = _f("N*m/Pa^k", None, "flat n_joints x order")
    dt_s: float = _f("s", ">0", "fixed time step of the chain (and of the coupled twin)")
    integrator: str = _f("", None, "time integrator", CHAIN_INTEGRATORS)
    rho_infinity: float = _f("1", "0..1", "spectral radius at infinity (generalized-alpha)")

    def __post_init__(self) -> None:
        _validate_fields(self)
        _require(
            self.dt_s >= 1e-9,
            "dt_s",
            f"expected a step of at least 1 ns (sim time is integer ns), got {self.dt_s!r}",
        )
        for key in ("stiffness_nm_per_rad", "damping_nms_per_rad"):
            n = len(getattr(self, key))
            _require(n == self.n_joints, key, f"expected {self.n_joints} values, got {n}")
        n = len(self.torque_poly_coeffs)
        _require(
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
class HydroConfig:
    """Panel method (``hydro.yaml``); see :mod:`fishtail_twin.core.hydro`."""

    model: str = _f(
        "", None, "panel: 3D panel method; standin: strip-theory stand-in", HYDRO_MODELS
    )
    free_stream_speed_m_s: float = _f("m/s", ">=0", "towing speed U; 0 = tethered, still water")
    body_panels_axial: int = _f("1", ">=1", "fore-body panels along x")
    tail_panels_per_link: int = _f("1", ">=1", "tail panels along each bar")
    fin_root_panels: int = _f("1", ">=1", "panels along the fin's root fairing (closed body)")
    fin_panels_chordwise: int = _f("1", ">=1", "lattice rings along the fin's chord")
    fin_panels_spanwise: int = _f(
        "1",
        ">=1",
        "lattice rings across the fin's span; every body section then has "
        "2 x fin_panels_spanwise + 4 panels around (the fin joins the body's rings)",
    )
    far_field_ratio: float = _f("1", ">0", "point approximations beyond this x panel size")
    free_wake: bool = _f("", None, "wake vertices convect with the local velocity")
    wake_max_rows: int = _f("1", ">=1", "rows kept; older rows are dropped (cost bound)")
    wake_fade_rows: int = _f(
        "1", ">=0", "oldest rows whose influence ramps to 0 before the drop (< wake_max_rows)"
    )
    vortex_core_alpha: float = _f("1", ">0", "alpha_L of the core growth model")
    vortex_core_a1: float = _f("1", ">=0", "a_1 (eddy-viscosity factor) of the core model")
    vortex_core_initial_radius_m: float = _f("m", ">0", "core radius of a just-shed row")
    wake_body_smoothing_m: float = _f(
        "m", ">=0", "min. layer over which an old wake panel's potential jump is smoothed"
    )
    shed_fraction: float = _f(
        "1",
        "0..1",
        "age of the newest wake line in steps (older ones at their midpoint ages); "
        "0.24529 cancels the sqrt(dt) and dt near-wake errors (docs/shed_vortex_placement.md)",
    )
    threads: int = _f("1", ">=1", "numba and BLAS threads of the panel solver")

    def __post_init__(self) -> None:
        # Every rule the mesh builder and the solver apply (core/hydro/fish_geometry.py,
        # solver.py), so that `fishtail-twin config` refuses what they would.
        _validate_fields(self)
        _require(
            self.shed_fraction > 0,
            "shed_fraction",
            f"expected a fraction of a step in (0, 1], got {self.shed_fraction}",
        )
        _require(
            self.wake_fade_rows < self.wake_max_rows,
            "wake_fade_rows",
            f"expected fewer than wake_max_rows = {self.wake_max_rows}, got {self.wake_fade_rows}",
        )


@dataclass(frozen=True)
class TopicSpec:
    """One topic: name, message type and QoS."""

    name: str = _f("")
    type: str = _f("", None, "pkg/msg/Type")
    reliability: str = _f("", None, "", ("reliable", "best_effort"))
    durability: str = _f("", None, "", ("volatile", "transient_local"))
    depth: int = _f("1", ">=1", "history depth (keep last)")

    def __post_init__(self) -> None:
        _validate_fields(self)
        _require(self.name.startswith("/"), "name", f"expected an absolute name, got {self.name!r}")
        _require(self.type.count("/") == 2, "type", f"expected 'pkg/msg/Type', got {self.type!r}")


@dataclass(frozen=True)
class TopicsConfig:
    """Topic names, types and QoS (``topics.yaml``)."""

    namespace: str = _f("", None, "namespace of every twin node")
    pressure: TopicSpec = _f("")
    pressure_command: TopicSpec = _f("")
    joint_states: TopicSpec = _f("")
    link_poses: TopicSpec = _f("")
    clock: TopicSpec = _f("")
    hydro_wrench: TopicSpec = _f("")
    hydro_joint_torques: TopicSpec = _f("")
    hydro_link_wrench: TopicSpec = _f("", None, "name is a prefix; link i is '<name>/link_i'")
    hydro_markers: TopicSpec = _f("")
    markers_rate_hz: float = _f("Hz", ">0", "publication rate of the panel/wake markers")
    markers_reference_speed_m_s: float = _f(
        "m/s",
        ">0",
        "U_ref of the markers' pressure coefficient Cp = (p - p_inf) / (rho U_ref^2 / 2)",
    )
    markers_cp_limit: float = _f("1", ">0", "|Cp| at which the panel colours saturate")
    markers_mu_limit_m2_s: float = _f("m^2/s", ">0", "|mu| at which the wake colours saturate")
    joint_accelerations: TopicSpec = _f("", None, "lockstep extra: qdd (stamped array)")
    hydro_added_mass: TopicSpec = _f("", None, "lockstep extra: M_a (stamped array)")
    run_until: TopicSpec = _f("", None, "lockstep control: advance sim time to this (s)")

    def __post_init__(self) -> None:
        _validate_fields(self)


RECORDER_COMPRESSIONS = ("zstd", "lz4", "none")
RECORDER_TIME_SOURCES = ("sim", "receive")


@dataclass(frozen=True)
class RecorderConfig:
    """MCAP recorder (``recorder.yaml``); see :mod:`fishtail_twin.ros.recorder`."""

    chunk_size_bytes: int = _f("B", ">=1", "uncompressed size at which a chunk is written")
    compression: str = _f("", None, "chunk compression", RECORDER_COMPRESSIONS)
    max_bag_size_bytes: int = _f("B", ">=0", "split to a new file past this size; 0 = never")
    max_bag_duration_s: float = _f("s", ">=0", "split past this log-time span; 0 = never")
    time_source: str = _f(
        "",
        None,
        "log time: sim = message stamp / sim clock; receive = wall clock",
        RECORDER_TIME_SOURCES,
    )
    discovery_period_s: float = _f("s", ">0", "how often the graph is scanned for new topics")
    queue_depth: int = _f("1", ">=1", "history depth of the recorder's subscriptions")

    def __post_init__(self) -> None:
        _validate_fields(self)


# --------------------------------------------------------------------------- FE stage
@dataclass(frozen=True)
class FeConfig:
    """Numerical settings of the finite-element stage (``fe.yaml``); see
    :mod:`fishtail_twin.fe`. Not part of :class:`TwinConfig`: only ``fishtail-twin fe``
    reads it (:func:`load_fe_config`). The geometry and materials are in ``robot.yaml``.
    """

    mesh_size_m: float = _f("m", ">0", "largest tetrahedron edge (netgen maxh)")
    mesh_grading: float = _f("1", "0..1", "netgen grading: growth of elements off thin walls")
    element_order: int = _f("1", ">=1", "displacement order p (pressure p - 1, Taylor-Hood)")
    tip_force_max_n: float = _f("N", ">0", "largest tip force of the tip-force table")
    tip_force_levels: int = _f("1", ">=1", "non-zero rows of the tip-force table")
    pressure_levels: int = _f(
        "1", ">=1", "non-zero rows of the pressure table, evenly up to the rated pressure"
    )
    load_increments_per_level: int = _f("1", ">=1", "Newton load steps between table rows")
    max_step_halvings: int = _f("1", ">=0", "load-step bisections before Newton gives up")
    newton_tolerance: float = _f(
        "1", ">0", "last Newton update / first, energy norm (the state error is ~its square)"
    )
    newton_max_iterations: int = _f("1", ">=1", "iterations per load step")
    rigid_fin_stiffness_factor: float = _f("1", ">0", "E_fin / E_silicone (modes only)")
    modes_count: int = _f("1", ">=1", "eigenpairs computed by fe modes")
    threads: int = _f("1", ">=1", "NGSolve TaskManager threads")

    def __post_init__(self) -> None:
        _validate_fields(self)
        _require(
            self.element_order >= 2,
            "element_order",
            f"expected an order >= 2 (Taylor-Hood needs p - 1 >= 1), got {self.element_order}",
        )


#: (file name, node key, dataclass) of the FE settings.
FE_CONFIG_FILE: tuple[str, str, type] = ("fe.yaml", "/fishtail/fe", FeConfig)


def load_fe_config(config_dir: str | os.PathLike | None = None) -> FeConfig:
    """Load ``fe.yaml`` from ``config_dir`` (default :func:`default_config_dir`).

    Raises:
        ConfigError: naming the file and key of the problem.
    """
    directory = Path(config_dir) if config_dir is not None else default_config_dir()
    return load_section(directory / FE_CONFIG_FILE[0], FE_CONFIG_FILE[2])


# --------------------------------------------------------------------------- whole twin
#: section name -> (file name, node key in the params file, dataclass)
CONFIG_FILES: dict[str, tuple[str, str, type]] = {
    "robot": ("robot.yaml", "/**", RobotConfig),
    "pump": ("pump.yaml", "/fishtail/pump", PumpConfig),
    "chain": ("chain.yaml", "/fishtail/dynamics", ChainConfig),
    "hydro": ("hydro.yaml", "/fishtail/hydro", HydroConfig),
    "topics": ("topics.yaml", "/**", TopicsConfig),
    "recorder": ("recorder.yaml", "/fishtail/recorder", RecorderConfig),
}


@dataclass(frozen=True)
class TwinConfig:
    """All of the twin's configuration, one section per file."""

    robot: RobotConfig
    pump: PumpConfig
    chain: ChainConfig
    hydro: HydroConfig
    topics: TopicsConfig
    recorder: RecorderConfig
    directory: str = ""

    def __post_init__(self) -> None:
        if self.chain.n_joints != self.robot.n_links:
            raise ConfigError(
                f"expected n_joints = robot n_links = {self.robot.n_links}, "
                f"got {self.chain.n_joints}",
                file=str(Path(self.directory) / "chain.yaml"),
                key="n_joints",
            )


def default_config_dir() -> Path:
    """``$FISHTAIL_CONFIG`` if set, else the default params files shipped with the package.

    They are the repository's ``msgs_config/``; an installed wheel has them as package data
    in ``fishtail_twin/msgs_config/`` (see setup.py), a source checkout or editable install
    reads them in place. Either way there is one copy.
    """
    env = os.environ.get("FISHTAIL_CONFIG")
    if env:
        return Path(env)
    here = Path(__file__).resolve().parent
    shipped = here / "msgs_config"
    return shipped if shipped.is_dir() else here.parent / "msgs_config"


def load_config(config_dir: str | os.PathLike | None = None) -> TwinConfig:
    """Load and check every section from ``config_dir`` (default :func:`default_config_dir`).

    Raises:
        ConfigError: naming the file and key of the first problem found.
    """
    directory = Path(config_dir) if config_dir is not None else default_config_dir()
    if not directory.is_dir():
        raise ConfigError(
            "expected a directory of params files; it does not exist", file=str(directory)
        )
    sections = {
        name: load_section(directory / fname, cls) for name, (fname, _, cls) in CONFIG_FILES.items()
    }
    return TwinConfig(**sections, directory=str(directory))


T = typing.TypeVar("T")


def load_section(path: str | os.PathLike, cls: type[T]) -> T:
    """Load one params file into ``cls``.

    The file must hold one node key whose value has a ``ros__parameters`` mapping.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ConfigError("file not found", file=str(path)) from None
    except OSError as exc:
        raise ConfigError(f"cannot read: {exc.strerror}", file=str(path)) from None
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError(f"YAML syntax error{where}: {problem}", file=str(path)) from None
    if not isinstance(doc, dict) or len(doc) != 1:
        raise ConfigError(
            "expected exactly one '<node>: {ros__parameters: {...}}' entry", file=str(path)
        )
    ((node, body),) = doc.items()
    if not isinstance(body, dict) or not isinstance(body.get("ros__parameters"), dict):
        raise ConfigError("expected a 'ros__parameters' mapping", file=str(path), key=str(node))
    try:
        return from_params(cls, body["ros__parameters"])
    except ConfigError as exc:
        raise exc.in_file(str(path)) from None


def type_name(tp: Any) -> str:
    """How an error message names the type of a config field (``a number``, ...)."""
    origin = typing.get_origin(tp)
    if origin is tuple:
        return f"a list of {type_name(typing.get_args(tp)[0])}"
    return {float: "a number", int: "an integer", str: "a string", bool: "true/false"}.get(
        tp, getattr(tp, "__name__", str(tp))
    )


def _coerce(value: Any, tp: Any, key: str) -> Any:
    """Check ``value`` against the annotation ``tp`` and convert it (lists -> tuples)."""
    origin = typing.get_origin(tp)
    bad = ConfigError(f"expected {type_name(tp)}, got {value!r}", key=key)
    if origin is tuple:
        if not isinstance(value, (list, tuple)) or not value:
            raise bad
        (elem,) = typing.get_args(tp)[:1]
        return tuple(_coerce(v, elem, key) for v in value)
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, Mapping):
            raise ConfigError(f"expected a mapping of {tp.__name__} fields", key=key)
        return from_params(tp, value, prefix=f"{key}.")
    if tp is bool:
        if not isinstance(value, bool):
            raise bad
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise bad
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise bad
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise bad
        return value
    raise TypeError(f"unsupported config field type {tp!r}")  # programming error


def from_params(cls: type[T], params: Mapping[str, Any], prefix: str = "") -> T:
    """Build the dataclass ``cls`` from a ``ros__parameters`` mapping, checking every key."""
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init and f.name != "directory"}
    unknown = sorted(set(params) - set(fields))
    if unknown:
        raise ConfigError(
            f"unknown key; expected one of: {', '.join(sorted(fields))}",
            key=prefix + str(unknown[0]),
        )
    missing = [name for name in fields if name not in params]
    if missing:
        raise ConfigError(
            f"missing key ({type_name(hints[missing[0]])} expected)", key=prefix + missing[0]
        )
    values = {name: _coerce(params[name], hints[name], prefix + name) for name in fields}
    try:
        return cls(**values)
    except ConfigError as exc:
        if exc.key and prefix and not exc.key.startswith(prefix):
            raise ConfigError(exc.message, file=exc.file, key=prefix + exc.key) from None
        raise


def leaf_fields(cls: type, prefix: str = "") -> Iterator[tuple[str, Any, dataclasses.Field]]:
    """``(dotted name, annotation, field)`` of every scalar/array field of a config
    dataclass, nested dataclasses flattened as ROS flattens them (``pressure.depth``)."""
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        if not f.init or f.name == "directory":
            continue
        tp = hints[f.name]
        if dataclasses.is_dataclass(tp):
            yield from leaf_fields(tp, f"{prefix}{f.name}.")
        else:
            yield f"{prefix}{f.name}", tp, f


def nest_dotted(flat: Mapping[str, Any]) -> dict[str, Any]:
    """``{"a.b": 1}`` -> ``{"a": {"b": 1}}`` (the inverse of ROS's flattening)."""
    out: dict[str, Any] = {}
    for name, value in flat.items():
        *parents, leaf = name.split(".")
        d = out
        for p in parents:
            d = d.setdefault(p, {})
        d[leaf] = value
    return out


def to_params(obj: Any) -> dict[str, Any]:
    """The inverse of :func:`from_params`: a plain, YAML-ready ``ros__parameters`` mapping."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(obj):
        if f.name == "directory":
            continue
        v = getattr(obj, f.name)
        if dataclasses.is_dataclass(v):
            out[f.name] = to_params(v)
        elif isinstance(v, tuple):
            out[f.name] = list(v)
        else:
            out[f.name] = v
    return out


def write_params_file(obj: Any, path: str | os.PathLike, node: str, header: str = "") -> Path:
    """Write one config dataclass as a ROS params file ``{node: {ros__parameters: ...}}``."""
    path = Path(path)
    body = yaml.safe_dump({node: {"ros__parameters": to_params(obj)}}, sort_keys=False)
    comment = "".join(f"# {line}\n" for line in header.splitlines())
    path.write_text(comment + body)
    return path
