"""``fishtail-twin calibrate`` exit codes and outputs (in-process, via cli.main)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from fishtail_twin.cli import main
from fishtail_twin.config import ChainConfig, load_section

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "fe_tables"
TIP, PRESS = str(EXAMPLES / "tip_force.csv"), str(EXAMPLES / "pressure.csv")
HEADER = "force_n,theta_1_rad,theta_2_rad,theta_3_rad,theta_4_rad\n"


def calibrate_args(tip: str, out, *extra: str) -> list[str]:
    return ["calibrate", "--tip-force", tip, "--pressure", PRESS, "-o", str(out), *extra]


def test_calibrate_examples_json(tmp_path, capsys):
    out = tmp_path / "chain.yaml"
    fig = tmp_path / "fig5.png"
    rc = main(calibrate_args(TIP, out, "--plot", str(fig), "--json"))
    assert rc == 0
    result = json.loads(capsys.readouterr().out)
    # the known chain of examples/fe_tables/make_tables.py (tables written to 12 digits)
    np.testing.assert_allclose(result["stiffness_nm_per_rad"], [1.0, 0.6, 0.35, 0.15], rtol=1e-9)
    np.testing.assert_allclose(
        result["torque_poly_coeffs"],
        [[4e-7, 4e-13], [3e-7, 2e-13], [2e-7, 2e-13], [1e-7, 1.5e-13]],
        rtol=1e-8,
    )
    assert result["max_abs_angle_error_rad"] < 1e-10
    chain = load_section(out, ChainConfig)  # the written file loads directly
    np.testing.assert_allclose(
        chain.stiffness_nm_per_rad, result["stiffness_nm_per_rad"], rtol=1e-15
    )
    assert chain.torque_poly_order == 2
    assert fig.read_bytes()[:4] == b"\x89PNG"
    assert result["rated_pressure_pa"] == chain.rated_pressure_pa == 3e5  # the table's top
    assert "Rated to 300000 Pa, the pressure table's top" in out.read_text()


def test_calibrate_rederives_the_dampers_on_request(tmp_path, capsys):
    out = tmp_path / "chain.yaml"
    assert main(calibrate_args(TIP, out, "--damping-ratio", "0.05")) == 0
    assert "rated pressure: 300000 Pa" in capsys.readouterr().out
    chain = load_section(out, ChainConfig)
    ratio = np.array(chain.damping_nms_per_rad) / np.array(chain.stiffness_nm_per_rad)
    np.testing.assert_allclose(ratio, ratio[0], rtol=1e-6)  # stiffness-proportional
    assert "0.05 of critical in the first in-air mode" in out.read_text()
    with pytest.raises(SystemExit) as usage:  # argparse: a usage error, exit code 2
        main(calibrate_args(TIP, out, "--damping-ratio", "-1"))
    assert usage.value.code == 2


@pytest.mark.parametrize(
    "tip_text,message",
    [
        ("force_n,theta_1_rad\n0,0\n1,1\n2,2\n", "missing column 'theta_2_rad'"),
        (HEADER + "0,0,0,0,0\n", "too few rows"),
        (HEADER + "0,0,0,0,0\n2,.1,.1,.1,.1\n1,.2,.2,.2,.2\n", "not strictly monotonic"),
        (HEADER + "0,0,0,0,0\n1,.1,.1,NaN,.1\n2,.2,.2,.2,.2\n", "finite"),
    ],
)
def test_bad_table_exit_2(tmp_path, capsys, tip_text, message):
    tip = tmp_path / "tip.csv"
    tip.write_text(tip_text)
    rc = main(calibrate_args(str(tip), tmp_path / "o.yaml"))
    err = capsys.readouterr().err
    assert rc == 2
    assert message in err and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "o.yaml").exists()


def test_output_directory_is_created(tmp_path, capsys):
    """The README's `-o my_config/chain.yaml` used to fail on a fresh clone (exit 2)."""
    out = tmp_path / "my_config" / "chain.yaml"
    assert main(calibrate_args(TIP, out)) == 0
    assert out.is_file() and f"wrote {out}" in capsys.readouterr().out


def test_missing_file_and_bad_output_dir_exit_2(tmp_path, capsys):
    assert main(calibrate_args(str(tmp_path / "no.csv"), tmp_path / "o.yaml")) == 2
    assert "file not found" in capsys.readouterr().err
    (tmp_path / "file").write_text("")
    assert main(calibrate_args(TIP, tmp_path / "file" / "o.yaml")) == 2
    assert "cannot write" in capsys.readouterr().err
    assert main(calibrate_args(TIP, tmp_path / "o.yaml", "--order", "0")) == 2
    assert "--order" in capsys.readouterr().err
