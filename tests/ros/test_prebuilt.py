"""The pre-built messages hold exactly what the :mod:`fishtail_twin.ros.convert`
functions build, step after step (no graph needed)."""

from __future__ import annotations

import numpy as np
import pytest

from fishtail_twin.ros import convert, prebuilt

pytestmark = pytest.mark.ros

RNG = np.random.default_rng(7)


@pytest.mark.parametrize("ns", [0, 20_000_000, 3_000_000_001])
def test_refilled_messages_equal_the_freshly_built_ones(ns):
    n = 4
    js, st, wr = (
        prebuilt.JointStateOut(n),
        prebuilt.StampedArrayOut((n + 1, n), ["row", "col"]),
        prebuilt.WrenchOut(),
    )
    for _ in range(3):  # refilled: nothing of the previous step may stay
        q, qd, e = RNG.normal(size=(3, n))
        assert js.fill(ns, q, qd, e) == convert.joint_state_msg(ns, q, qd, e)
        assert prebuilt.JointStateOut(n).fill(ns, effort=e) == convert.joint_state_msg(ns, effort=e)
        m_a, a = RNG.normal(size=(n, n)), RNG.normal(size=n)
        t = ns * 1e-9 + RNG.normal() * 1e-12
        assert st.fill(t, m_a, a) == convert.added_mass_msg(t, m_a, a)
        f, m = RNG.normal(size=(2, 3))
        assert wr.fill(ns, f, m) == convert.wrench_msg(ns, f, m)
        p = float(RNG.normal() * 1e5)
        assert prebuilt.PressureOut().fill(ns, p) == convert.pressure_msg(ns, p)
        assert prebuilt.ClockOut().fill(ns) == convert.clock_msg(ns)
    qdd = prebuilt.StampedArrayOut((n,), ["joint"])
    assert qdd.fill(0.25, q) == convert.stamped_array_msg(0.25, q, ["joint"])
    with pytest.raises(ValueError, match="expected 4 values"):
        qdd.fill(0.25, q[:3])


def test_poses_equal_convert_link_poses():
    n = 4
    out = prebuilt.PosesOut(n)
    for _ in range(3):
        xy, ang = RNG.normal(size=(n, 2)), RNG.normal(size=n)
        _, xy1, ang1 = convert.link_poses_arrays(out.fill(20_000_000, xy, ang))
        np.testing.assert_array_equal(xy1, xy)
        np.testing.assert_allclose(ang1, ang, rtol=1e-14, atol=1e-15)
