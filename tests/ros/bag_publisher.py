"""Test publisher for the recorder tests (run as a script in a subprocess).

Publishes ``--count`` messages on each of three twin topics at ``--rate`` Hz:
FluidPressure (fluid_pressure = 1000 i Pa), JointState (4 joints, non-empty position,
velocity and effort: position[j] = i + j/10) and WrenchStamped (force.x = i / 1000), all
stamped with the fake sim time i / rate s. It waits (with a deadline) until every topic
has a subscription (of the node ``--subscriber-node``, if given: another session sharing
the domain must not start it early), and at the end until every message is acknowledged,
then prints ``{"sent": N}`` as one JSON line.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import rclpy
from geometry_msgs.msg import WrenchStamped
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import FluidPressure, JointState

TOPICS = {
    "/fishtail/pump/pressure": FluidPressure,
    "/fishtail/joint_states": JointState,
    "/fishtail/hydro/wrench": WrenchStamped,
}


def make(i: int, rate: float) -> dict:
    """The three messages of step ``i`` (stamp = i / rate)."""
    ns = int(round(i * 1e9 / rate))
    p = FluidPressure()
    p.fluid_pressure = 1000.0 * i
    p.variance = 0.0
    j = JointState()
    j.name = [f"joint_{k + 1}" for k in range(4)]
    j.position = [i + k / 10 for k in range(4)]
    j.velocity = [-(i + k / 10) for k in range(4)]
    j.effort = [0.5 * i + k for k in range(4)]
    w = WrenchStamped()
    w.header.frame_id = "fish_body"
    w.wrench.force.x = i / 1000
    w.wrench.force.y = -i / 1000
    w.wrench.torque.z = 2.0 * i
    out = {}
    for topic, msg in zip(TOPICS, (p, j, w), strict=True):
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 1_000_000_000)
        out[topic] = msg
    return out


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--rate", type=float, default=200.0)
    ap.add_argument("--subscriber-node", default="", help="wait for this node's subscriptions")
    ap.add_argument("--timeout", type=float, default=15.0)
    args = ap.parse_args()
    rclpy.init()
    node = rclpy.create_node("bag_test_publisher")
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    pubs = {t: node.create_publisher(cls, t, qos) for t, cls in TOPICS.items()}
    deadline = time.monotonic() + args.timeout

    def matched(topic: str) -> bool:
        if not args.subscriber_node:
            return pubs[topic].get_subscription_count() > 0
        infos = node.get_subscriptions_info_by_topic(topic)
        return any(i.node_name == args.subscriber_node for i in infos)

    while not all(matched(t) for t in pubs):
        if time.monotonic() > deadline:
            print("publisher: no subscriber matched", file=sys.stderr)
            return 1
        time.sleep(0.01)
    period = 1.0 / args.rate
    t0 = time.monotonic()
    for i in range(args.count):
        for topic, msg in make(i, args.rate).items():
            pubs[topic].publish(msg)
        delay = t0 + (i + 1) * period - time.monotonic()
        if delay > 0:
            time.sleep(delay)
    for p in pubs.values():
        p.wait_for_all_acked(rclpy.duration.Duration(seconds=5))
    print(json.dumps({"sent": args.count}), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
