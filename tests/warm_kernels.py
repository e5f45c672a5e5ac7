"""Load numba's kernels into its disk cache before the test session (run by conftest.py in a
child process).

A numba kernel with ``parallel=True`` that a process compiles itself gives results that
differ in the last bits (measured: 4e-14 relative in the coupled thrust from the first
step) from the same kernel loaded from numba's cache, which is what every other process
(the launched nodes, Dask workers) runs. Tests that compare a result of this process with
one of another process (lockstep == offline, cluster == in-process) therefore need the
kernels in the cache before this process first calls them. A warm cache costs ~2 s here.
"""

from __future__ import annotations

from fishtail_twin.config import load_config
from fishtail_twin.core.scenario import make_water
from fishtail_twin.core.swim.twin import SwimTwin
from fishtail_twin.core.swim.water import make_swim_water
from fishtail_twin.core.twin import Twin


def main() -> None:
    cfg = load_config()
    twin = Twin(cfg, water=make_water(cfg, "panel"))
    for _ in range(3):
        twin.step()
    swim = SwimTwin(cfg, water=make_swim_water(cfg.robot, cfg.hydro, "panel"))
    for _ in range(3):
        swim.step()


if __name__ == "__main__":
    main()
