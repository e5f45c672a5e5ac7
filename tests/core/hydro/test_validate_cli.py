"""``fishtail-twin validate``: JSON records, plots, option errors (exit code 2)."""

from __future__ import annotations

import json

import pytest

from fishtail_twin.cli import main


def test_json_records(capsys):
    assert main(["validate", "spheroid", "--aspect-ratio", "3", "--panels", "12", "--json"]) == 0
    (rec,) = json.loads(capsys.readouterr().out)
    assert set(rec) >= {"case", "params", "computed", "reference", "rel_error"}
    assert rec["case"] == "spheroid" and rec["params"]["aspect_ratio"] == 3.0
    # Lamb §373 at a/b = 3: k2 = beta0/(2 - beta0) = 0.8
    assert abs(rec["reference"] - 0.8) < 0.01


def test_theodorsen_options_and_plot(tmp_path, capsys):
    fig = tmp_path / "theo.png"
    argv = [
        "validate",
        "theodorsen",
        "--k",
        "0.7",
        "--motion",
        "pitch",
        "--pivot",
        "0.4",
        "--amplitude",
        "0.02",
        "--aspect-ratio",
        "10",
        "--panels",
        "6",
        "--dt-per-cycle",
        "20",
        "--json",
        "--plot",
        str(fig),
    ]
    assert main(argv) == 0
    (rec,) = json.loads(capsys.readouterr().out)
    assert rec["params"]["k"] == 0.7 and rec["params"]["motion"] == "pitch"
    assert rec["params"]["pivot"] == 0.4 and rec["params"]["n_chord"] == 6
    assert "phase_deg" in rec and "moment_amplitude" in rec
    assert fig.stat().st_size > 1000


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["validate", "wing", "--pivot", "2"], "--pivot"),
        (["validate", "spheroid", "--aspect-ratio", "0.5"], "--aspect-ratio"),
        (["validate", "wing", "--plot", "x.png"], "no curves"),
    ],
)
def test_bad_options_exit_2(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    assert message in capsys.readouterr().err


def test_argparse_rejects_bad_numbers(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["validate", "theodorsen", "--k", "-1"])
    assert exc.value.code == 2


def test_plate_and_thick_section_records(capsys):
    assert main(["validate", "plate", "--panels", "4", "--json"]) == 0
    recs = json.loads(capsys.readouterr().out)
    assert [r["params"]["rings"] for r in recs] == ["4x4", "16x16", "16x32"]
    assert all(abs(r["rel_error"]) < 0.01 for r in recs)
    argv = ["validate", "theodorsen", "--thickness", "0.12", "--panels", "6"]
    assert main([*argv, "--dt-per-cycle", "20", "--json"]) == 0
    (rec,) = json.loads(capsys.readouterr().out)
    assert rec["params"]["section"] == "NACA t/c 0.12"
    assert rec["reference_source"] == "2-D panel, converged" and rec["theodorsen_flat_plate"] > 0
    assert main(["validate", "theodorsen", "--thickness", "0.6"]) == 2
    assert "--thickness" in capsys.readouterr().err
