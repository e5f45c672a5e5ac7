"""Calibration from FE tables: recover a known chain, reject bad tables."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fishtail_twin.core.chain import Chain
from fishtail_twin.core.chain.calibration import calibrate, read_table
from fishtail_twin.errors import CalibrationError
from fishtail_twin.plots import plot_bending_angle

K_TRUE = np.array([0.9, 0.55, 0.3, 0.12])
C_TRUE = np.array([[3e-7, 5e-13], [2.5e-7, 3e-13], [2e-7, 1e-13], [1.2e-7, 2e-13]])


def known_chain(cfg) -> Chain:
    return Chain(
        cfg.robot,
        dataclasses.replace(
            cfg.chain,
            stiffness_nm_per_rad=tuple(K_TRUE),
            torque_poly_order=2,
            torque_poly_coeffs=tuple(C_TRUE.ravel()),
        ),
    )


def write_table(path, column, loads, angles, header=None):
    header = header or [column] + [f"theta_{i}_rad" for i in range(1, angles.shape[1] + 1)]
    lines = [",".join(header)]
    lines += [",".join(repr(float(v)) for v in [p, *q]) for p, q in zip(loads, angles, strict=True)]
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture(scope="module")
def tables(cfg, tmp_path_factory):
    d = tmp_path_factory.mktemp("fe")
    chain = known_chain(cfg)
    forces = np.linspace(0.0, 4.0, 9)
    tip = np.array([chain.statics(0.0, tip_force=[0.0, -f]) for f in forces])
    pressures = np.linspace(-3e5, 3e5, 13)
    press = np.array([chain.statics(p) for p in pressures])
    return (
        write_table(d / "tip.csv", "force_n", forces, tip),
        write_table(d / "press.csv", "pressure_pa", pressures, press),
        tip,
        forces,
    )


def fit_files(cfg, tip_path, press_path, order):
    tip, press = read_table(tip_path, "force_n", 4), read_table(press_path, "pressure_pa", 4)
    return calibrate(cfg.robot, cfg.chain, tip, press, order=order)


def test_recovers_known_chain_at_large_angles(cfg, tables):
    tip_path, press_path, tip, forces = tables
    assert tip[-1].sum() > 1.2 and np.max(tip) > 0.3  # large deflection in the data
    # the small-angle formula k_j = F a_j / theta_j is visibly wrong on these rows
    arm = np.cumsum(np.asarray(cfg.robot.link_length_m)[::-1])[::-1]
    k_small = forces[-1] * arm / tip[-1]
    assert np.max(np.abs(k_small / K_TRUE - 1)) > 0.1
    result = fit_files(cfg, tip_path, press_path, order=2)
    # exact synthetic data (repr floats): recovered to the statics' Newton tolerance
    np.testing.assert_allclose(result.stiffness, K_TRUE, rtol=1e-9)
    np.testing.assert_allclose(result.torque_coeffs, C_TRUE, rtol=1e-8)
    assert result.max_abs_angle_error_rad < 1e-10
    # kept from the config: time step, damping, integrator
    assert result.chain_config.dt_s == cfg.chain.dt_s
    assert result.chain_config.damping_nms_per_rad == cfg.chain.damping_nms_per_rad
    assert result.chain_config.integrator == cfg.chain.integrator


def test_noisy_tables_fit_within_noise(cfg, tables, tmp_path):
    """1e-4 rad Gaussian noise on every angle: the fit's angle error stays at noise level
    (measured max 2.5e-4 rad, 2.5 sigma over 88 values; stiffness within 5e-4 relative)."""
    tip_path, press_path, *_ = tables
    rng = np.random.default_rng(5)
    noisy = []
    for path, col in ((tip_path, "force_n"), (press_path, "pressure_pa")):
        t = read_table(path, col, 4)
        th = t.theta + rng.normal(0, 1e-4, t.theta.shape)
        noisy.append(read_table(write_table(tmp_path / path.name, col, t.load, th), col, 4))
    result = calibrate(cfg.robot, cfg.chain, *noisy, order=2)
    assert result.max_abs_angle_error_rad < 5e-4
    np.testing.assert_allclose(result.stiffness, K_TRUE, rtol=5e-3)


def test_order_one_fit_of_quadratic_data_reports_its_error(cfg, tables):
    tip_path, press_path, *_ = tables
    result = fit_files(cfg, tip_path, press_path, order=1)
    assert result.torque_coeffs.shape == (4, 1)
    # a line cannot follow the p^2 part: measured 0.029 rad
    assert result.max_abs_angle_error_rad > 1e-2


def test_chain_is_rated_to_the_pressure_table_and_dampers_follow_the_springs(cfg, tables):
    from fishtail_twin.core.chain.defaults import rayleigh_damping

    tip, press = read_table(tables[0], "force_n", 4), read_table(tables[1], "pressure_pa", 4)
    kept = calibrate(cfg.robot, cfg.chain, tip, press, order=2)
    assert kept.chain_config.rated_pressure_pa == 3e5  # the table's largest |p|
    assert kept.chain_config.damping_nms_per_rad == cfg.chain.damping_nms_per_rad
    top = dataclasses.replace(press, load=press.load[:7], theta=press.theta[:7])  # -3e5..0
    assert calibrate(cfg.robot, cfg.chain, tip, top, 2).chain_config.rated_pressure_pa == 3e5
    fitted = calibrate(cfg.robot, cfg.chain, tip, press, order=2, damping_ratio=0.05)
    d = np.array(fitted.chain_config.damping_nms_per_rad)
    np.testing.assert_allclose(d, rayleigh_damping(Chain(cfg.robot, fitted.chain_config)))
    # stiffness-proportional on the fitted springs, not the config's
    np.testing.assert_allclose(d / fitted.stiffness, d[0] / fitted.stiffness[0], rtol=1e-12)
    assert fitted.to_json()["rated_pressure_pa"] == 3e5
    with pytest.raises(CalibrationError, match="damping ratio > 0"):
        calibrate(cfg.robot, cfg.chain, tip, press, order=2, damping_ratio=float("nan"))


def test_plot_writes_png(cfg, tables, tmp_path):
    tip_path, press_path, *_ = tables
    press = read_table(press_path, "pressure_pa", 4)
    result = calibrate(cfg.robot, cfg.chain, read_table(tip_path, "force_n", 4), press)
    out = plot_bending_angle(cfg.robot, result, press, tmp_path / "fig5.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


BAD = {
    "missing column": ("force_n,theta_1_rad,theta_2_rad,theta_3_rad\n0,0,0,0\n", "missing column"),
    "too few rows": (
        "force_n,theta_1_rad,theta_2_rad,theta_3_rad,theta_4_rad\n0,0,0,0,0\n1,0.1,0.1,0.1,0.1\n",
        "too few rows",
    ),
    "non-monotonic": (
        "force_n,theta_1_rad,theta_2_rad,theta_3_rad,theta_4_rad\n"
        "0,0,0,0,0\n1,.1,.1,.1,.1\n0.5,.05,.05,.05,.05\n2,.2,.2,.2,.2\n",
        "not strictly monotonic",
    ),
    "nan": (
        "force_n,theta_1_rad,theta_2_rad,theta_3_rad,theta_4_rad\n"
        "0,0,0,0,0\n1,.1,nan,.1,.1\n2,.2,.2,.2,.2\n",
        "finite",
    ),
    "not a number": (
        "force_n,theta_1_rad,theta_2_rad,theta_3_rad,theta_4_rad\n"
        "0,0,0,0,0\n1,.1,abc,.1,.1\n2,.2,.2,.2,.2\n",
        "not a number",
    ),
    "unexpected column": (
        "force_n,theta_1_rad,theta_2_rad,theta_3_rad,theta_4_rad,theta_5_rad\n0,0,0,0,0,0\n",
        "unexpected column 'theta_5_rad'",
    ),
    "short row": (
        "force_n,theta_1_rad,theta_2_rad,theta_3_rad,theta_4_rad\n0,0,0,0,0\n1,.1,.1\n",
        "has 3 values",
    ),
    "empty": ("# only a comment\n", "empty table"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_tables(tmp_path, case):
    text, message = BAD[case]
    path = tmp_path / "t.csv"
    path.write_text(text)
    with pytest.raises(CalibrationError, match=message):
        read_table(path, "force_n", 4)


def test_unreadable_files(tmp_path):
    with pytest.raises(CalibrationError, match="file not found"):
        read_table(tmp_path / "nope.csv", "force_n", 4)
    path = tmp_path / "bin.csv"
    path.write_bytes(b"\xff\xfe\x00\x81garbage")
    with pytest.raises(CalibrationError, match="cannot read"):
        read_table(path, "force_n", 4)


def test_wrong_sign_convention_is_reported(cfg, tables, tmp_path):
    tip_path, press_path, *_ = tables
    t = read_table(tip_path, "force_n", 4)
    flipped = read_table(write_table(tmp_path / "f.csv", "force_n", t.load, -t.theta), "force_n", 4)
    with pytest.raises(CalibrationError, match="opposite sign"):
        calibrate(cfg.robot, cfg.chain, flipped, read_table(press_path, "pressure_pa", 4))


def test_tables_with_the_old_column_spelling_still_read(cfg, tables, tmp_path):
    # Before the lowercase SI suffixes (force_n, pressure_pa) the headers were force_N and
    # pressure_Pa; users' FE tables with those headers must keep loading, to the same data.
    tip_path, press_path, *_ = tables
    for path, col, old in (
        (tip_path, "force_n", "force_N"),
        (press_path, "pressure_pa", "pressure_Pa"),
    ):
        legacy = tmp_path / f"legacy_{path.name}"
        legacy.write_text(path.read_text().replace(col, old))
        assert old in legacy.read_text()
        new, got = read_table(path, col, 4), read_table(legacy, col, 4)
        np.testing.assert_array_equal(got.load, new.load)
        np.testing.assert_array_equal(got.theta, new.theta)
