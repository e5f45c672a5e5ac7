"""Configuration: ROS params-file YAML in ``msgs_config/`` loaded into frozen dataclasses.

Every file has the ROS 2 ``--params-file`` form::

    /fishtail/pump:
      ros__parameters:
        amplitude_pa: 300000.0
        ...

The keys under ``ros__parameters`` are exactly the fields of one section dataclass; a
nested mapping is a nested dataclass (ROS flattens it to dotted parameter names). All
values are SI, each field's unit in its name and in its declaration. The YAML files are
the single source of default values: the dataclasses have no defaults of their own.
Every problem (missing file, YAML syntax, unknown or missing key, wrong type, value out of
range, a cross-field rule) raises :class:`~fishtail_twin.errors.ConfigError` naming the
file and key.

The package: :mod:`.schema` (field metadata and the one walker: checks, params <->
dataclass, the ROS view), :mod:`.sections` (the dataclasses), :mod:`.files` (which file
holds which section; load, write, variants).

**Adding a section** (say ``fe.yaml`` for a new stage):

1. In :mod:`.sections` (or the stage's own module), declare a frozen dataclass deriving
   from :class:`Section`, each field once with :func:`param` (unit, one-line doc, range
   or choices), cross-field rules in ``rules()`` with :func:`require`::

       @dataclass(frozen=True)
       class FeConfig(Section):
           mesh_size_m: float = param("m", "largest tetrahedron edge", gt=0)
           element_order: int = param("1", "displacement order", ge=2)

           def rules(self) -> None:
               require(self.element_order <= 4, "element_order", "expected at most 4")

2. Register it in :data:`SECTIONS` (:mod:`.files`):
   ``"fe": SectionFile("fe.yaml", "/fishtail/fe", FeConfig, in_twin=False)``, and add
   ``msgs_config/fe.yaml``. An optional section (``in_twin=False``) is read with
   ``load_named_section("fe", config_dir)``; one that every run needs (``in_twin=True``)
   is also a field of :class:`TwinConfig`. Nothing else changes: ``fishtail-twin config``,
   ``config --write``, the sweep's ``fe.KEY`` axes, the ROS parameters and descriptors of
   a node that reads the file (:mod:`fishtail_twin.ros.params`, add the file to the node
   in :mod:`fishtail_twin.ros.registry`) and their checks all follow from the dataclass.
3. A nested mapping inside a file (``robot.yaml: tail_structure: {...}``) is a field whose
   type is another :class:`Section` dataclass.
"""

from __future__ import annotations

from fishtail_twin.config import fe_sections, files, schema, sections, sensor_sections
from fishtail_twin.config.fe_sections import *  # noqa: F403
from fishtail_twin.config.files import *  # noqa: F403
from fishtail_twin.config.schema import *  # noqa: F403
from fishtail_twin.config.sections import *  # noqa: F403
from fishtail_twin.config.sensor_sections import *  # noqa: F403

# The package's API is its three modules' (each lists its own).
__all__ = [
    *sections.__all__,
    *fe_sections.__all__,
    *sensor_sections.__all__,
    *schema.__all__,
    *files.__all__,
]
