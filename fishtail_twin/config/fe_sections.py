"""The finite-element stage's config sections (issue 11; :mod:`fishtail_twin.fe`).

:class:`TailStructureConfig` is the inside of the elastic tail, nested in ``robot.yaml``
as ``tail_structure``; :class:`FeConfig` is ``fe.yaml``, the FE stage's numerical
settings, an optional section (only ``fishtail-twin fe`` reads it:
``load_named_section("fe", config_dir)``).
"""

from __future__ import annotations

from dataclasses import dataclass

from fishtail_twin.config.schema import Section, param, require

__all__ = ["TailStructureConfig", "FeConfig"]


@dataclass(frozen=True)
class TailStructureConfig(Section):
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

    chambers_per_side: int = param("1", "chambers on each side of the neutral layer", ge=1)
    chamber_length_m: float = param("m", "chamber length along the tail (x)", gt=0)
    chamber_inner_wall_m: float = param("m", "silicone between chamber and neutral layer", gt=0)
    chamber_outer_wall_m: float = param("m", "skin between chamber and tail side (y)", gt=0)
    chamber_cap_m: float = param("m", "top and bottom walls of a chamber (z)", gt=0)
    channel_width_m: float = param("m", "feed channel width (y), from the inner wall", gt=0)
    channel_height_m: float = param("m", "feed channel height (z), at mid-height", gt=0)
    neutral_layer_thickness_m: float = param("m", "stiff sheet at y = 0 (membrane)", gt=0)
    neutral_layer_youngs_modulus_pa: float = param("Pa", gt=0)
    neutral_layer_poisson_ratio: float = param("1", ge=0)
    silicone_poisson_ratio: float = param("1", "small-strain value; < 0.5", ge=0)

    def rules(self) -> None:
        for key in ("neutral_layer_poisson_ratio", "silicone_poisson_ratio"):
            value = getattr(self, key)
            require(value < 0.5, key, f"expected a value < 0.5, got {value!r}")


@dataclass(frozen=True)
class FeConfig(Section):
    """Numerical settings of the finite-element stage (``fe.yaml``); see
    :mod:`fishtail_twin.fe`. Not part of :class:`~fishtail_twin.config.TwinConfig`. The
    geometry and materials are in ``robot.yaml``.

    ``pressure_max_pa`` is the top of the pressure table and so the rated pressure of the
    chain calibrated from it (``chain.yaml`` ``rated_pressure_pa``): the tail's, not the
    pump's. Keep it below the tail's ballooning limit (the level where Newton fails, e.g.
    near 131 kPa for the default tail at the default mesh, docs/fe_model.md).
    """

    mesh_size_m: float = param("m", "largest tetrahedron edge (netgen maxh)", gt=0)
    mesh_grading: float = param(
        "1", "netgen grading: growth of elements off thin walls", ge=0, le=1
    )
    element_order: int = param("1", "displacement order p (pressure p - 1, Taylor-Hood)", ge=1)
    tip_force_max_n: float = param("N", "largest tip force of the tip-force table", gt=0)
    tip_force_levels: int = param("1", "non-zero rows of the tip-force table", ge=1)
    pressure_max_pa: float = param(
        "Pa", "top of the pressure table: the tail's rated pressure, below its ballooning", gt=0
    )
    pressure_levels: int = param(
        "1", "non-zero rows of the pressure table, evenly up to pressure_max_pa", ge=1
    )
    load_increments_per_level: int = param("1", "Newton load steps between table rows", ge=1)
    max_step_halvings: int = param("1", "load-step bisections before Newton gives up", ge=0)
    newton_tolerance: float = param(
        "1", "last Newton update / first, energy norm (the state error is ~its square)", gt=0
    )
    newton_max_iterations: int = param("1", "iterations per load step", ge=1)
    rigid_fin_stiffness_factor: float = param("1", "E_fin / E_silicone (modes only)", gt=0)
    modes_count: int = param("1", "eigenpairs computed by fe modes", ge=1)
    threads: int = param("1", "NGSolve TaskManager threads", ge=1)

    def rules(self) -> None:
        require(
            self.element_order >= 2,
            "element_order",
            f"expected an order >= 2 (Taylor-Hood needs p - 1 >= 1), got {self.element_order}",
        )
