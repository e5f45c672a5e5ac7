"""The twin driven by a recorded input (core/drive.py)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fishtail_twin.config import load_config, load_named_section
from fishtail_twin.core.drive import Drive, predict, prediction_spec, run_prediction_spec
from fishtail_twin.core.scenario import make_water
from fishtail_twin.core.twin import Twin
from fishtail_twin.errors import InputError

DURATION = 2.0


@pytest.fixture(scope="module")
def cfg():
    return load_config()


@pytest.fixture(scope="module")
def sensors():
    return load_named_section("sensors")


@pytest.fixture(scope="module")
def own(cfg):
    """The twin on its own pump (stand-in water), and its pressure and command per step."""
    twin = Twin(cfg, make_water(cfg, "standin"))
    t, p, c, q = [], [], [], []
    for _ in range(int(round(DURATION / cfg.chain.dt_s))):
        s = twin.step()
        t.append(twin.t)
        p.append(s.pump.pressure_pa)
        c.append(s.pump.command_pa)
        q.append(s.chain.q.copy())
    return np.array(t), np.array(p), np.array(c), np.array(q)


@pytest.mark.parametrize("kind", ["pressure", "command"])
def test_the_twins_own_input_gives_the_twins_own_run(cfg, sensors, own, kind):
    """Driven by its own pressure, or by its own command through the pump's lag, the twin
    repeats its run bit for bit (the lag integrator takes the command linear over a step,
    as the harmonic pump does)."""
    t, p, c, q = own
    drive = Drive(kind, t, p if kind == "pressure" else c)
    raw = ("joint_states", "pressure")
    pred = predict(cfg, sensors, drive, DURATION, ["joint_states", "pressure"], "standin", raw=raw)
    tq, yq = pred.series["joint_states"]
    assert np.array_equal(yq[1:], q)
    assert np.array_equal(pred.series["pressure"][1][:, 0], p)
    assert tq[1:] == pytest.approx(t, abs=1e-12)


def test_the_lag_matters_only_with_a_command(cfg, sensors, own):
    t, p, c, _ = own
    slow = dataclasses.replace(cfg, pump=dataclasses.replace(cfg.pump, lag_time_constant_s=0.08))
    for kind, series, differs in (("pressure", p, False), ("command", c, True)):
        drive = Drive(kind, t, series)
        a = predict(cfg, sensors, drive, 1.0, ["joint_states"], "standin")
        b = predict(slow, sensors, drive, 1.0, ["joint_states"], "standin")
        same = np.array_equal(a.series["joint_states"][1], b.series["joint_states"][1])
        assert same is not differs


def test_a_spec_runs_as_predict_does(cfg, sensors, own):
    t, p, _, _ = own
    drive = Drive("pressure", t, p)
    spec = prediction_spec(cfg, sensors, drive, 1.0, ["joint_states", "wrench"], "standin")
    out = run_prediction_spec(spec)
    assert out["status"] == "ok"
    direct = predict(cfg, sensors, drive, 1.0, ["joint_states", "wrench"], "standin")
    for g in ("joint_states", "wrench"):
        assert np.array_equal(out["record"][g], direct.series[g][1])
    bad = {**spec, "code_version": "0+other"}
    failed = run_prediction_spec(bad)
    assert failed["status"] == "failed" and "install the same commit" in failed["error"]


def test_drive_and_output_checks(cfg, sensors):
    with pytest.raises(InputError, match="times must increase"):
        Drive("pressure", np.array([0.0, 0.0]), np.array([1.0, 2.0]))
    with pytest.raises(InputError, match="non-finite"):
        Drive("pressure", np.array([0.0, 1.0]), np.array([1.0, np.nan]))
    drive = Drive("pressure", np.array([0.0, 1.0]), np.array([0.0, 1.0]))
    with pytest.raises(InputError, match="clamped fish has no imu"):
        predict(cfg, sensors, drive, 1.0, ["imu"], "standin")
