"""Process environment of the twin's ROS processes (no rclpy import).

Defaults, each kept if the user already set it:

* ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``: nothing leaves the machine. To run nodes on
  several machines, export ``ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET`` (and, if multicast is
  blocked, ``ROS_STATIC_PEERS=host1;host2``) before ``fishtail-twin launch`` / ``node``.
* ``FASTRTPS_DEFAULT_PROFILES_FILE`` (and the Fast DDS 3 name ``FASTDDS_...``): the
  profile in this package (``fastdds_discovery.xml``: faster initial and periodic
  announcements), so that a late joiner is discovered in ~0.1 s rather than up to ~3 s.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

__all__ = ["DISCOVERY_PROFILE", "ros_environment", "apply_ros_defaults"]

DISCOVERY_PROFILE = Path(__file__).with_name("fastdds_discovery.xml")


def ros_environment(
    domain_id: int | None = None, base: Mapping[str, str] | None = None
) -> dict[str, str]:
    """``base`` (default ``os.environ``) with the twin's defaults and ``ROS_DOMAIN_ID``."""
    env = dict(os.environ if base is None else base)
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    profile = env.get("FASTRTPS_DEFAULT_PROFILES_FILE") or env.get(
        "FASTDDS_DEFAULT_PROFILES_FILE", str(DISCOVERY_PROFILE)
    )
    env.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", profile)
    env.setdefault("FASTDDS_DEFAULT_PROFILES_FILE", profile)
    if domain_id is not None:
        env["ROS_DOMAIN_ID"] = str(int(domain_id))
    return env


def apply_ros_defaults(domain_id: int | None = None) -> None:
    """Apply :func:`ros_environment` to this process (call before ``rclpy.init``)."""
    os.environ.update(ros_environment(domain_id))
