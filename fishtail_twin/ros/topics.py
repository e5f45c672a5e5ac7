"""Publishers and subscriptions made from the :class:`~fishtail_twin.config.TopicSpec`
entries of ``topics.yaml`` (name, ``pkg/msg/Type`` and QoS), so no node hard-codes any."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.subscription import Subscription

from fishtail_twin.config import TopicSpec

__all__ = ["message_class", "qos_profile", "publisher", "subscription", "wanted"]


def message_class(spec: TopicSpec) -> type:
    """The Python message class of ``spec.type`` (e.g. ``sensor_msgs/msg/JointState``)."""
    pkg, kind, name = spec.type.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


def qos_profile(spec: TopicSpec) -> QoSProfile:
    """Keep-last QoS with the spec's depth, reliability and durability."""
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=spec.depth,
        reliability=ReliabilityPolicy.RELIABLE
        if spec.reliability == "reliable"
        else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL
        if spec.durability == "transient_local"
        else DurabilityPolicy.VOLATILE,
    )


def publisher(node: Node, spec: TopicSpec, name: str | None = None) -> Publisher:
    """A publisher for ``spec`` (``name`` overrides the topic name, e.g. per-link topics).

    No QoS event handlers: rclpy's default ones (incompatible QoS / type warnings) add
    waitables that every executor spin rebuilds; the twin's QoS all come from one file.
    """
    return node.create_publisher(
        message_class(spec),
        name or spec.name,
        qos_profile(spec),
        event_callbacks=PublisherEventCallbacks(use_default_callbacks=False),
    )


def subscription(
    node: Node, spec: TopicSpec, callback: Callable[[Any], None], name: str | None = None
) -> Subscription:
    """A subscription for ``spec`` calling ``callback(msg)`` (no QoS event handlers)."""
    return node.create_subscription(
        message_class(spec),
        name or spec.name,
        callback,
        qos_profile(spec),
        event_callbacks=SubscriptionEventCallbacks(use_default_callbacks=False),
    )


def wanted(pub: Publisher) -> bool:
    """Whether a subscription is matched to ``pub``. The twin builds and publishes its
    outputs that are not part of the lockstep handshake (link poses, link wrenches,
    markers) only then; a subscriber that comes later gets them from its match on
    (transient_local keeps only what was published). The launcher starts sim time once
    the recorder subscribes to every topic, so a recording holds every step.
    """
    return bool(pub.get_subscription_count())
