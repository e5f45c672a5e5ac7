"""Both FE tables on the coarse mesh: signs, format, and the calibration they feed."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

pytest.importorskip("ngsolve")

from benchmarks.fe import (  # noqa: E402
    COARSE_LEVELS,
    COARSE_MESH_M,
    COARSE_PRESSURE_PA,
)
from fishtail_twin.config import load_config, load_named_section  # noqa: E402
from fishtail_twin.core.chain.calibration import calibrate, read_table  # noqa: E402
from fishtail_twin.fe.tables import run_tables  # noqa: E402


@pytest.fixture(scope="module")
def coarse(tmp_path_factory):
    cfg = load_config()
    fe = dataclasses.replace(
        load_named_section("fe"), tip_force_levels=COARSE_LEVELS, pressure_levels=COARSE_LEVELS
    )
    out = tmp_path_factory.mktemp("fe")
    # 3 rows to 90 kPa: below the ballooning limit (~110-125 kPa on this mesh)
    summary, results = run_tables(
        cfg.robot, fe, COARSE_PRESSURE_PA, out, COARSE_MESH_M, 2, "pytest", vtu=False
    )
    return cfg, summary, results


@pytest.mark.slow
def test_tables_have_the_calibration_format_and_signs(coarse):
    cfg, summary, results = coarse
    assert summary["errors"] == []
    n = cfg.robot.n_links
    tip = read_table(summary["tip_force_csv"], "force_n", n)
    press = read_table(summary["pressure_csv"], "pressure_pa", n)
    assert tip.load.tolist() == pytest.approx([0, 0.5 / 3, 1.0 / 3, 0.5])
    assert press.load[-1] == pytest.approx(9.0e4)
    assert summary["rated_pressure_pa"] == summary["pressure_max_pa"] == pytest.approx(9.0e4)
    for table in (tip, press):
        np.testing.assert_allclose(table.theta[0], 0.0, atol=1e-12)  # unloaded row
        assert np.all(np.diff(table.theta.sum(axis=1)) > 0)  # the tail bends toward -y
    assert np.all(tip.theta[1:] > 0)  # -y tip force: every joint
    # left chambers: joints 1-3 bend toward -y; the thin tip bar bends back below
    # ~100 kPa (measured, docs/fe_model.md), so theta_4 is not checked
    assert np.all(press.theta[1:, :3] > 0)
    assert 1.0 < summary["max_principal_stretch"] < 3.0
    assert summary["dofs"] > 0 and summary["newton_steps"] >= 6


@pytest.mark.slow
def test_chain_fitted_to_them_reproduces_the_angles(coarse):
    """The paper's Fig. 5 claim on these tables: within 5 % of the FE bending angle."""
    cfg, summary, _ = coarse
    n = cfg.robot.n_links
    tip = read_table(summary["tip_force_csv"], "force_n", n)
    press = read_table(summary["pressure_csv"], "pressure_pa", n)
    result = calibrate(cfg.robot, cfg.chain, tip, press, order=3)
    fe_total = press.theta[1:].sum(axis=1)
    chain_total = result.pressure_angles[1:].sum(axis=1)
    np.testing.assert_allclose(chain_total, fe_total, rtol=0.05)
