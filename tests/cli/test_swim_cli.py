"""``fishtail-twin swim``: its JSON, files and plots, and bad input refused with one line
and exit 2 (config values, arguments, a towed or non-neutral setup); ``sweep --swim``."""

import json
import shutil

import pytest
import yaml

from fishtail_twin.cli import main
from fishtail_twin.config import CONFIG_FILES, default_config_dir, load_config, write_params_file
from fishtail_twin.core.studies import scale_mesh

CHEAP = ["--water", "standin", "--cycles", "4"]

#: the issue's JSON keys
KEYS = (
    "mean_speed_mps",
    "body_lengths_per_s",
    "strouhal",
    "mean_yaw_rate_rad_s",
    "heading_change_rad",
    "lateral_drift_m",
    "cost_of_transport_J_per_kg_m",
    "steady",
    "speed_change_per_cycle",
    "wall_time_s",
)


def _run(argv, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own errors
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


def test_json_holds_the_issues_keys_and_a_speed(capsys):
    code, out, err = _run(["swim", *CHEAP, "--json"], capsys)
    assert code == 0, err
    stats = json.loads(out)
    for key in KEYS:
        assert key in stats, key
    assert stats["mean_speed_mps"] > 0 and isinstance(stats["steady"], bool)
    speeds = stats["cycle_mean_speeds_mps"]
    assert len(speeds) == 4 and speeds == sorted(speeds)  # from rest: accelerating


@pytest.fixture
def cfg_dir(tmp_path):
    d = tmp_path / "cfg"
    shutil.copytree(default_config_dir(), d)
    return d


def _edit(path, key, value):
    doc = yaml.safe_load(path.read_text())
    (node,) = doc
    doc[node]["ros__parameters"][key] = value
    path.write_text(yaml.safe_dump(doc))


@pytest.mark.parametrize(
    "fname,key,value,words",
    [
        ("swim.yaml", "cross_flow_drag_coefficient", -1.0, "'cross_flow_drag_coefficient'"),
        ("swim.yaml", "form_factor", 0.5, "key 'form_factor': expected a value >= 1"),
        ("swim.yaml", "friction_law", "prandtl", "key 'friction_law': expected one of"),
        ("swim.yaml", "body_dofs", ["surge", "heave"], "key 'body_dofs': expected one of"),
        ("robot.yaml", "fore_body_mass_kg", 0.0, "key 'fore_body_mass_kg': expected a value > 0"),
        ("robot.yaml", "fore_body_com_x_m", 0.5, "key 'fore_body_com_x_m'"),
        ("hydro.yaml", "free_stream_speed_m_s", 0.1, "free_stream_speed_m_s = 0"),
    ],
)
def test_bad_config_is_one_line_exit_2(cfg_dir, capsys, fname, key, value, words):
    _edit(cfg_dir / fname, key, value)
    code, _, err = _run(["swim", *CHEAP, "--config", str(cfg_dir)], capsys)
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("fishtail-twin swim: error: "), err
    assert words in err, err


@pytest.mark.parametrize(
    "argv,words",
    [
        (["--cycles", "2"], "--cycles must be at least 3"),
        (["--pressure", "-1"], "--pressure must be >= 0 Pa"),
        (["--dofs", "surge,fly"], "--dofs: expected distinct names"),
        (["--bias", "100000"], "exceeds the rated 300000 Pa"),
        (["--initial-speed", "-0.1"], "--initial-speed: expected a finite number >= 0"),
        (["--initial-speed", "fast"], "--initial-speed: expected a speed in m/s or 'auto'"),
        (["--release", "nan"], "--release: expected a finite number >= 0"),
    ],
)
def test_bad_arguments_are_one_line_exit_2(capsys, argv, words):
    code, _, err = _run(["swim", *CHEAP, *argv], capsys)
    assert code == 2, err
    assert err.count("\n") == 1, err
    assert words in err, err


def test_csv_and_plots_with_the_panel_method(tmp_path, capsys):
    """Coarse mesh (0.5 x every count), 3 cycles: the CSV, speed, path and wake figures."""
    cfg = scale_mesh(load_config(), 0.5)
    d = tmp_path / "coarse"
    shutil.copytree(default_config_dir(), d)
    fname, node, _ = CONFIG_FILES["hydro"]
    write_params_file(cfg.hydro, d / fname, node)
    out = tmp_path / "swim"
    code, stdout, err = _run(
        ["swim", "--cycles", "3", "--config", str(d), "--plot", "--out", str(out)], capsys
    )
    assert code == 0, err
    names = {p.name for p in out.iterdir()}
    assert names == {"swim_timeseries.csv", "swim_speed.png", "swim_path.png", "swim_wake.png"}
    header = (out / "swim_timeseries.csv").read_text().splitlines()[0].split(",")
    assert {"t_s", "x_m", "y_m", "psi_rad", "u_m_s", "q4_rad", "thrust_n"} <= set(header)
    assert "Strouhal number" in stdout


def test_sweep_swim_refuses_a_towing_speed_and_bad_drag(capsys):
    code, _, err = _run(["sweep", "--swim", *CHEAP, "--speed", "0.1"], capsys)
    assert code == 2 and "free swimming needs hydro.yaml free_stream_speed_m_s = 0" in err, err
    code, _, err = _run(
        ["sweep", "--swim", *CHEAP, "--set", "swim.cross_flow_drag_coefficient=1,-1"], capsys
    )
    assert code == 2 and "swim.yaml: key 'cross_flow_drag_coefficient'" in err, err


@pytest.mark.dask
def test_sweep_swim_runs_free_swimming_cases(tmp_path, capsys):
    out = tmp_path / "sweep"
    argv = ["sweep", "--swim", *CHEAP, "--pressures", "150000,300000", "--jobs", "1"]
    code, stdout, err = _run([*argv, "--no-cache", "--out", str(out), "--json"], capsys)
    assert code == 0, err
    rows = json.loads(stdout)["rows"]
    assert [r["status"] for r in rows] == ["ok", "ok"]
    assert rows[1]["mean_speed_mps"] > rows[0]["mean_speed_mps"] > 0
    assert (out / "sweep_pump.amplitude_pa.png").exists()
    assert not (out / "fig9_mean_thrust_vs_pressure.png").exists()  # clamped figures only
