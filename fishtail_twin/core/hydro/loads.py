"""What a hydrodynamic model returns to the structure: :class:`HydroLoads`.

Any model of the water (the panel method, or a simpler stand-in) implements
``step(kin: LinkKinematics) -> HydroLoads`` and can then drive the coupled twin, offline or
through the ROS hydro node.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from fishtail_twin.core.kinematics import LinkKinematics

__all__ = ["HydroLoads", "HydroModel"]


@dataclass(frozen=True)
class HydroLoads:
    """Hydrodynamic loads on the fish at one instant, body frame (see core.kinematics).

    Attributes:
        t: time, s.
        joint_torques: generalized hydrodynamic forces Q_h on the joints, (N,), N*m. This is
            the *full* load, including the added-mass reaction -M_a a, where a is
            ``added_mass_acceleration``.
        added_mass: added-mass matrix M_a in joint coordinates, (N, N), kg*m^2, for the
            current pose; the coupling moves M_a qdd to the structure side.
        force: total force on the fish (fore body + tail + fin), (3,), N.
            force[0] is the thrust (+x forward), force[1] the side force (+y left).
        moment: total moment about the body-frame origin, (3,), N*m; moment[2] is yaw.
        link_forces: force on each link (the fin counted with the last link), (N, 3), N.
        link_moments: moment on each link about its own joint, (N, 3), N*m.
        power: power the fish delivers to the water, W (>= 0 on average when swimming).
        added_mass_acceleration: the joint acceleration a, (N,), rad/s^2, whose
            -M_a a is inside ``joint_torques``: it depends on how the model discretizes
            dphi/dt in time (the panel method: the same backward difference of qd as of
            mu). None means the kinematics' own qdd. The coupling removes exactly
            -M_a a from the lagged load (:func:`fishtail_twin.core.twin.structure_step`).
    """

    t: float
    joint_torques: np.ndarray
    added_mass: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    link_forces: np.ndarray
    link_moments: np.ndarray
    power: float
    added_mass_acceleration: np.ndarray | None = None


class HydroModel(Protocol):
    """A model of the water around the fish."""

    def step(self, kin: LinkKinematics) -> HydroLoads:
        """Advance the water to ``kin.t`` with the tail at ``kin`` and return the loads."""
        ...
