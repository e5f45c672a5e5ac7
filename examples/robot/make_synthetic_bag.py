"""Make ``bags/robot_synthetic/``: a SYNTHETIC recording of a "robot", made by the twin.

There is no robot yet, so the twin plays one: its chain perturbed (stiffness x 1.15,
damping x 0.80, pressure torque x 1.12) and its pump slower (lag 40 ms against the twin's
20 ms), driven by a 250 kPa square wave at 1 Hz, its sensors noisy at 2 % of their
signals and delayed as ``msgs_config/sensors.yaml`` says, the stand-in water (fast, and
independent of the panel method's numbers). It is recorded with
``launch --sensors --record`` (20 s, lockstep); then only what a robot would record is
kept, under a robot's names: the chamber pressure, the pump command, the joint sensor
and the load cell on ``/robot/pressure``, ``/robot/pump_command``,
``/robot/joint_states`` and ``/robot/load_cell`` (the raw bytes, times and QoS as
recorded).

    python examples/robot/make_synthetic_bag.py [OUT]     # default bags/robot_synthetic
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from fishtail_twin.robot.synthetic import robot_config
from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.bag.writer import BagWriter
from fishtail_twin.ros.launch import launch_twin

#: The robot's parameters against the twin's defaults (factors on the lists).
TRUTH = {
    "chain.stiffness_nm_per_rad": 1.15,
    "chain.damping_nms_per_rad": 0.80,
    "chain.torque_poly_coeffs": 1.12,
}
PUMP = {"waveform": "square", "amplitude_pa": 250000.0, "lag_time_constant_s": 0.04}
DURATION_S = 20.0
RENAME = {
    "/fishtail/sensors/pressure": "/robot/pressure",
    "/fishtail/sensors/pump_command": "/robot/pump_command",
    "/fishtail/sensors/joint_states": "/robot/joint_states",
    "/fishtail/sensors/wrench": "/robot/load_cell",
}


def copy_topics(src: Path, dst: Path, rename: dict[str, str]) -> int:
    """Copy the topics of ``rename`` from bag ``src`` into a new bag ``dst`` under their
    new names; returns the messages copied."""
    reader = BagReader(src)
    topics = reader.topics()
    n = 0
    with BagWriter(dst) as w:
        for old, new in rename.items():
            w.add_topic(new, topics[old].type, topics[old].qos)
        for m in reader.messages(list(rename)):
            w.write(rename[m.topic], m.data, m.log_time_ns, m.publish_time_ns, m.sequence)
            n += 1
    return n


def main(out: str = "bags/robot_synthetic") -> int:
    with tempfile.TemporaryDirectory(prefix="fishtail_robot_") as tmp:
        config = robot_config(
            Path(tmp) / "config",
            scale=TRUTH,
            noise_fraction=0.02,
            duration_s=DURATION_S,
            hydro={"model": "standin"},
            pump=PUMP,
        )
        result = launch_twin(config, DURATION_S, record=str(Path(tmp) / "bag"), sensors=True)
        if not result.ok:
            print(f"the recording failed: {result.message}", file=sys.stderr)
            return 1
        n = copy_topics(Path(tmp) / "bag", Path(out), RENAME)
    print(f"wrote {out}: {n} messages on {len(RENAME)} topics (synthetic)")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
