"""The twin's nodes: the module that runs each one and the params files it reads.

Each module has ``main(args, cfg) -> int`` (``args``: ROS arguments; ``cfg``: the loaded
:class:`~fishtail_twin.config.TwinConfig`). The files are passed in this order with
``--params-file`` (later ones override earlier ones).
"""

from __future__ import annotations

from pathlib import Path

__all__ = [
    "NODES",
    "NODE_EXTRA_PARAMETERS",
    "TWIN_NODES",
    "FOLLOW_NODES",
    "TIME_MODES",
    "params_files",
]

#: How sim time runs (the dynamics node's ``time_mode``, ``launch --mode``): as fast as the
#: physics allows, or paced by the wall clock.
TIME_MODES = ("lockstep", "realtime")

#: node -> (module with main(args, cfg), params files it reads, in order)
NODES: dict[str, tuple[str, tuple[str, ...]]] = {
    "pump": ("fishtail_twin.ros.pump_node", ("topics.yaml", "pump.yaml")),
    "dynamics": (
        "fishtail_twin.ros.dynamics_node",
        ("topics.yaml", "robot.yaml", "chain.yaml", "swim.yaml"),
    ),
    "hydro": ("fishtail_twin.ros.hydro_node", ("topics.yaml", "robot.yaml", "hydro.yaml")),
    "recorder": ("fishtail_twin.ros.recorder", ("topics.yaml", "recorder.yaml")),
    "foxglove": (
        "fishtail_twin.ros.foxglove.node",
        ("topics.yaml", "robot.yaml", "foxglove.yaml"),
    ),
    # launch --follow: the pump's place taken by the robot's pressure (and residuals)
    "follow": ("fishtail_twin.ros.follow_node", ("topics.yaml",)),
}

#: Parameters a node declares beyond its params files' fields (name -> Python type);
#: "*": every node.
NODE_EXTRA_PARAMETERS: dict[str, dict[str, type]] = {
    "*": {"use_sim_time": bool},
    "pump": {"sensors": bool},
    "dynamics": {"time_mode": str, "run_until_s": float, "mode": str, "sensors": bool},
    "hydro": {"sensors": bool},
    "follow": {
        "input_topic": str,
        "residuals": tuple[str, ...],
        "delay_s": float,
        "hold_timeout_s": float,
        "mode": str,
    },
    "recorder": {"output": str, "topics": tuple[str, ...], "all": bool, "config_dir": str},
    "foxglove": {"topics": tuple[str, ...]},
}

#: The nodes of the twin itself (without the recorder), in start order.
TWIN_NODES = ("pump", "dynamics", "hydro")
#: The same following a robot (``launch --follow``): its pressure in the pump's place.
FOLLOW_NODES = ("follow", "dynamics", "hydro")


def params_files(names: tuple[str, ...] | list[str], config_dir: str | Path) -> list[str]:
    """The params files that the nodes ``names`` read, each once, in order."""
    out: list[str] = []
    for name in names:
        for f in NODES[name][1]:
            path = str(Path(config_dir) / f)
            if path not in out:
                out.append(path)
    return out
