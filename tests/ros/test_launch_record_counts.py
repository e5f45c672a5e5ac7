"""Repeated lockstep recordings hold the same messages, exactly those the handshake defines.

Before the fix, eight identical 3 s runs gave 1813 / 1814 / 1817 (x4) / 1818 (x2) messages:
the last step's link wrenches and markers (published after the wrench the launcher waits
for) and sometimes its hydro answer (still in flight to the recorder when the node exited)
were missing. Now the wrench is the hydro node's last message of a step, and each node
waits for its messages to be acknowledged before it exits.
"""

from __future__ import annotations

import pytest

from fishtail_twin.config import config_variant, load_config
from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.expected import expected_counts
from fishtail_twin.ros.launch import launch_twin

pytestmark = pytest.mark.ros

RUNS = 4
DURATION_S = 2.0


@pytest.fixture(scope="module")
def standin(tmp_path_factory):
    """Stand-in water: the counts do not depend on the water model, the run time does."""
    return config_variant(tmp_path_factory.mktemp("standin"), hydro={"model": "standin"})


def test_repeated_lockstep_recordings_have_identical_counts(standin, tmp_path):
    cfg = load_config(standin)
    expected = expected_counts(cfg, round(DURATION_S / cfg.chain.dt_s))
    # 101 states x 10 topics + 100 clocks + 100 pressures + 5 markers + 1 run_until, and
    # the recorder's 101 /tf (one per joint state), 1 /tf_static and 1 /robot_description
    assert sum(expected.values()) == 1216 + 101 + 1 + 1
    runs = []
    for i in range(RUNS):
        bag = tmp_path / f"run{i}"
        result = launch_twin(standin, DURATION_S, record=str(bag))
        assert result.ok, result.message
        runs.append({name: t.count for name, t in BagReader(bag).topics().items()})
    assert all(counts == expected for counts in runs), [sum(c.values()) for c in runs]
