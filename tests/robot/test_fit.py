"""``fishtail-twin fit`` on a synthetic robot recording (tests/robot/conftest.py).

Targets: from 20 s with 2 % sensor noise, three scaled parameters perturbed by 12-20 %
come back within 3 %, their reported standard errors covering the truth (within two);
the pump's lag time constant within 5 ms. The fitted params directory runs with
``--config``; the twin fitted to the robot matches it at the noise level.
"""

from __future__ import annotations

import json

import pytest

from fishtail_twin.cli import main
from tests.robot.conftest import LAG_S, TRUTH

pytestmark = [pytest.mark.ros, pytest.mark.slow]

THREE = ",".join(TRUTH)


def fit(capsys, *args: str) -> tuple[int, dict | None, str]:
    code = main(["fit", *args, "--json"])
    out = capsys.readouterr()
    return code, (json.loads(out.out) if code in (0, 130) else None), out.err


@pytest.fixture(scope="module")
def fitted(robot_bag, twin_config, tmp_path_factory):
    """The three scaled parameters fitted (this process, the stand-in water)."""
    out = tmp_path_factory.mktemp("fit3")
    code = main(
        ["fit", str(robot_bag), "--config", str(twin_config), "--params", THREE,
         "--water", "standin", "--jobs", "1", "--out", str(out), "--json"]
    )  # fmt: skip
    assert code == 0
    return out, json.loads((out / "fit.json").read_text())


def test_three_scaled_parameters_are_recovered(fitted):
    out, s = fitted
    for key, truth in TRUTH.items():
        value, se = s["params"][key], s["std_error"][key]
        assert abs(value / truth - 1) < 0.03, (key, value, truth)
        assert abs(value - truth) <= 2 * se, (key, value, truth, se)  # the error covers it
        assert se / value < 0.03
    assert set(s) >= {"params", "std_error", "rms_before", "rms_after", "config_dir"}
    assert s["input"]["kind"] == "pressure"
    assert s["chi2_reduced"] == pytest.approx(1.0, abs=0.25)
    for channel, after in s["rms_after"].items():
        assert after < s["rms_before"][channel]
        assert after < 1.3 * s["noise"][channel]  # at the noise level once fitted
    assert (out / "fit.png").stat().st_size > 10_000
    corr = s["correlation"]["matrix"]
    assert all(abs(corr[i][i] - 1) < 1e-12 for i in range(3))


def test_the_fitted_params_directory_runs(fitted, capsys):
    out, s = fitted
    assert main(["simulate", "--config", s["config_dir"], "--water", "standin",
                 "--cycles", "3", "--json"]) == 0  # fmt: skip
    assert json.loads(capsys.readouterr().out)["steps"] == 150
    chain = (out / "params" / "chain.yaml").read_text()
    assert "fitted by fishtail-twin fit" in chain
    assert (out / "params" / "sensors.yaml").exists()  # the rest copied as they were


def test_compare_with_the_fitted_twin(fitted, robot_bag, twin_config, capsys):
    out, s = fitted
    metrics = {}
    for config in (twin_config, s["config_dir"]):
        assert main(["compare", str(robot_bag), "--twin", "--config", str(config),
                     "--water", "standin", "--json"]) == 0  # fmt: skip
        metrics[str(config)] = json.loads(capsys.readouterr().out)["channels"]
    before, after = metrics[str(twin_config)], metrics[s["config_dir"]]
    for ch in s["noise"]:
        assert after[ch]["rms_error"] < 1.3 * s["noise"][ch]
        assert after[ch]["rms_error"] < before[ch]["rms_error"]
        assert abs(after[ch]["phase_lag_s"]) < 0.005


def test_the_lag_from_the_pump_command(robot_bag, twin_config, tmp_path, capsys):
    keys = f"pump.lag_time_constant_s,{THREE}"
    code, s, err = fit(capsys, str(robot_bag), "--config", str(twin_config), "--params", keys,
                       "--water", "standin", "--jobs", "1", "--out", str(tmp_path))  # fmt: skip
    assert code == 0, err
    assert s["input"]["kind"] == "command"  # a pump key: the command drives, the pressure is fitted
    assert "pressure" in s["rms_after"]
    lag, se = s["params"]["pump.lag_time_constant_s"], s["std_error"]["pump.lag_time_constant_s"]
    assert abs(lag - LAG_S) < 0.005
    assert abs(lag - LAG_S) <= 2 * se + 1e-4


def test_ctrl_c_keeps_what_is_done(robot_bag, twin_config, tmp_path):
    """SIGINT after the first evaluations: exit 130, the best point written, the runs kept
    and reused by the same command."""
    import signal
    import subprocess
    import sys

    cmd = [sys.executable, "-m", "fishtail_twin", "fit", str(robot_bag), "--config",
           str(twin_config), "--params", THREE, "--water", "standin", "--jobs", "1",
           "--out", str(tmp_path)]  # fmt: skip
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    assert proc.stderr is not None
    for line in proc.stderr:
        if "evaluation 2:" in line:
            proc.send_signal(signal.SIGINT)
            break
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    s = json.loads((tmp_path / "fit.json").read_text())
    assert s["interrupted"] is True and s["evaluations"] >= 2
    assert (tmp_path / "params" / "chain.yaml").exists()
    runs = len(list((tmp_path / "runs").glob("*.npz")))
    assert runs >= 2
    # the same command again (stopped early: what counts is that it reuses the runs)
    again = subprocess.run(
        [*cmd, "--json", "--max-runs", "3", "--input-noise-runs", "0"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert again.returncode == 0, again.stderr
    assert json.loads(again.stdout)["cached_runs"] >= runs


@pytest.mark.dask
def test_the_dask_engine_gives_the_same_fit(robot_bag, twin_config, tmp_path, capsys):
    """Two local Dask workers (the sweep's engine) and this process agree bit for bit."""
    keys = "chain.stiffness_nm_per_rad*,chain.torque_poly_coeffs*"
    results = []
    for jobs in ("1", "2"):  # a few steps suffice to compare the two
        code, s, err = fit(capsys, str(robot_bag), "--config", str(twin_config), "--params",
                           keys, "--water", "standin", "--jobs", jobs, "--no-cache",
                           "--max-runs", "4", "--input-noise-runs", "2",
                           "--out", str(tmp_path / jobs))  # fmt: skip
        assert code == 0, err
        results.append(s)
    assert results[0]["params"] == results[1]["params"]
    assert results[0]["std_error"] == results[1]["std_error"]


@pytest.mark.parametrize(
    "args, message",
    [
        (["--params", "chain.stiffnes*"], "chain has no key 'stiffnes'"),
        (["--params", "pump.waveform"], "fit takes real numbers"),
        (["--params", THREE, "--map", "joint_states=/robot/joints"], "no topic /robot/joints"),
        (["--params", "pump.lag_time_constant_s", "--input", "pressure"],
         "cannot identify pump.lag_time_constant_s: it changes none of the recorded outputs"),
        (["--params", "chain.torque_poly_coeffs*,chain.torque_poly_coeffs[0]"],
         "chain.torque_poly_coeffs[0]: overlaps chain.torque_poly_coeffs*"),
        # every force of the joints' balance scaled alike leaves the angles as they were
        # (the load cell would tell them apart: it weighs the forces themselves)
        (["--params", f"{THREE},robot.silicone_density_kg_m3,robot.water_density_kg_m3",
          "--channels", *(f"joint_states.joint_{i}" for i in range(1, 5))],
         "linearly dependent"),
    ],
)  # fmt: skip
def test_bad_input_is_one_line_and_exit_2(robot_bag, twin_config, tmp_path, capsys, args, message):
    code = main(["fit", str(robot_bag), "--config", str(twin_config), "--water", "standin",
                 "--jobs", "1", "--out", str(tmp_path), *args])  # fmt: skip
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(err) == 1 and err[0].startswith("fishtail-twin fit: error: ")
    assert message in err[0]
