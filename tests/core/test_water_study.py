"""The prescribed-kinematics study of the water alone (a short, coarse run)."""

from __future__ import annotations

import numpy as np

from fishtail_twin.cli.study import write_water_study
from fishtail_twin.core.studies import scale_mesh
from fishtail_twin.core.water_study import prescribed_loads


def test_prescribed_loads_summary(cfg, tmp_path):
    r = prescribed_loads(scale_mesh(cfg, 0.5), steps_per_cycle=12, cycles=2)
    assert r["panels"] < 120
    assert r["mean_thrust_n"] > 0  # a beating tail thrusts in still water
    assert r["side_force_half_ptp_n"] > r["mean_thrust_n"]
    assert np.all(np.array(r["added_mass_diag"]) > 0) and len(r["joint_torque_half_ptp_nm"]) == 4
    rows = [{"scale": s, "speed_m_s": 0.0, **r} for s in (1.0, 1.5)]
    text = write_water_study(tmp_path, rows).read_text()
    assert "| 0 | 1.5 |" in text and "+0.00 %" in text
