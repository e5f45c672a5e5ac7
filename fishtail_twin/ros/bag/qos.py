"""QoS profiles in rosbag2's version-9 form (plain dicts), and conversion to/from rclpy.

rosbag2 (Jazzy, metadata version 9) stores the offered QoS of a topic as a YAML list of
mappings with string policy names and ``{sec, nsec}`` durations, both in the MCAP channel
metadata (``offered_qos_profiles``, as YAML text) and in ``metadata.yaml``. rclpy is
imported only by the two conversion functions.
"""

from __future__ import annotations

from typing import Any

import yaml

__all__ = ["INFINITE_NS", "qos_dict", "dump_qos", "parse_qos", "from_rclpy", "to_rclpy"]

#: rmw's "infinite" duration, ns (the value rosbag2 writes for unset deadlines etc.).
INFINITE_NS = 2**63 - 1


def _duration(ns: int) -> dict[str, int]:
    return {"sec": int(ns) // 1_000_000_000, "nsec": int(ns) % 1_000_000_000}


def qos_dict(
    *,
    reliability: str = "reliable",
    durability: str = "volatile",
    depth: int = 10,
    history: str = "keep_last",
    liveliness: str = "automatic",
    deadline_ns: int = INFINITE_NS,
    lifespan_ns: int = INFINITE_NS,
    liveliness_lease_ns: int = INFINITE_NS,
) -> dict[str, Any]:
    """One profile in rosbag2 v9 form (policy names lower case, durations ``{sec, nsec}``)."""
    return {
        "history": history,
        "depth": int(depth),
        "reliability": reliability,
        "durability": durability,
        "deadline": _duration(deadline_ns),
        "lifespan": _duration(lifespan_ns),
        "liveliness": liveliness,
        "liveliness_lease_duration": _duration(liveliness_lease_ns),
        "avoid_ros_namespace_conventions": False,
    }


def dump_qos(profiles: list[dict[str, Any]]) -> str:
    """YAML text of a profile list, as stored in the channel metadata."""
    return yaml.safe_dump(list(profiles), sort_keys=False).strip() if profiles else "[]"


def parse_qos(text: str) -> list[dict[str, Any]]:
    """Inverse of :func:`dump_qos`; an unreadable value gives an empty list."""
    try:
        value = yaml.safe_load(text) if text else []
    except yaml.YAMLError:
        return []
    return [p for p in value if isinstance(p, dict)] if isinstance(value, list) else []


def from_rclpy(profile: Any) -> dict[str, Any]:
    """An ``rclpy.qos.QoSProfile`` (e.g. a discovered publisher's) in v9 form."""

    def ns(d: Any) -> int:
        n = int(d.nanoseconds)
        return INFINITE_NS if n <= 0 or n >= INFINITE_NS else n

    return qos_dict(
        history=profile.history.name.lower(),
        depth=profile.depth,
        reliability=profile.reliability.name.lower(),
        durability=profile.durability.name.lower(),
        liveliness=profile.liveliness.name.lower(),
        deadline_ns=ns(profile.deadline),
        lifespan_ns=ns(profile.lifespan),
        liveliness_lease_ns=ns(profile.liveliness_lease_duration),
    )


def to_rclpy(
    profiles: list[dict[str, Any]], min_depth: int = 10, *, depth: int | None = None
) -> Any:
    """A profile that every offer is compatible with (rosbag2's rule): for the player's
    publishers from the recorded offers, for the recorder's subscriptions from the
    discovered ones.

    Reliable only if every offer was reliable, transient-local only if every offer was;
    keep-last with ``depth`` if given, else the largest offered depth, at least
    ``min_depth`` (the depth does not take part in QoS matching; a deeper history lets a
    slow reader catch up).
    """
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    reliable = all(p.get("reliability") == "reliable" for p in profiles)  # none known: reliable
    latched = bool(profiles) and all(p.get("durability") == "transient_local" for p in profiles)
    if depth is None:
        depth = max([min_depth, *(int(p.get("depth") or 0) for p in profiles)])
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
    )
