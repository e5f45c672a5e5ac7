"""The structure: a planar chain of rigid bars on torsional springs.

* :mod:`.model`: :class:`Chain` (mass matrix, loads, kinematics, statics) and its state;
* :mod:`.inertia`: the links' mass properties;
* :mod:`.integrators`: generalized-alpha and implicit-midpoint steps (Newton);
* :mod:`.defaults`: the derivation of the default springs, dampers and pressure torque;
* :mod:`.sizing`: rescaling the pressure torque with the coupled panel-method twin;
* :mod:`.calibration`: fitting the chain to FE tables (the paper's procedure).
"""

from __future__ import annotations

from fishtail_twin.core.chain.inertia import LinkInertia, bar_mid_thickness, link_inertia
from fishtail_twin.core.chain.model import Chain, ChainState

__all__ = ["Chain", "ChainState", "LinkInertia", "link_inertia", "bar_mid_thickness"]
