"""``fishtail-twin fe``: errors are one line with exit code 2; JSON records; fe.yaml."""

from __future__ import annotations

import json
import shutil

import pytest
import yaml

from fishtail_twin.cli import main
from fishtail_twin.config import default_config_dir, load_named_section
from fishtail_twin.errors import ConfigError


@pytest.fixture
def cfg_dir(tmp_path):
    d = tmp_path / "cfg"
    shutil.copytree(default_config_dir(), d)
    return d


def _edit(path, key, value):
    doc = yaml.safe_load(path.read_text())
    ((node, body),) = doc.items()
    target = body["ros__parameters"]
    *parents, leaf = key.split(".")
    for k in parents:
        target = target[k]
    target[leaf] = value
    path.write_text(yaml.safe_dump(doc))


def test_fe_yaml_loads():
    fe = load_named_section("fe")
    assert fe.element_order == 2 and fe.mesh_size_m > 0


@pytest.mark.parametrize(
    ("file", "key", "value", "words"),
    [
        ("fe.yaml", "element_order", 1, "order >= 2"),
        ("fe.yaml", "mesh_size_m", -1.0, "value > 0"),
        ("fe.yaml", "pressure_max_pa", 0.0, "value > 0"),
        ("robot.yaml", "tail_structure.silicone_poisson_ratio", 0.5, "< 0.5"),
        ("robot.yaml", "tail_structure.chamber_length_m", 0.05, "shorter than the pitch"),
        ("robot.yaml", "tail_structure.chamber_outer_wall_m", 0.005, "no depth"),
    ],
)
def test_bad_values_are_one_line_errors(cfg_dir, capsys, file, key, value, words):
    _edit(cfg_dir / file, key, value)
    code = main(["fe", "tables", "--config", str(cfg_dir), "--out", str(cfg_dir / "o")])
    err = capsys.readouterr().err
    assert code == 2 and words in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_a_table_that_stopped_early_says_how_to_end_it_below_the_limit():
    from fishtail_twin.cli.fe import limit_hint

    hint = limit_hint({"rated_pressure_pa": 131250.0, "pressure_max_pa": 3e5})
    assert "below the requested 300000 Pa" in hint and "--max-pressure 131250" in hint
    assert "no pressure row converged" in limit_hint(
        {"rated_pressure_pa": 0.0, "pressure_max_pa": 3e5}
    )


def test_missing_fe_yaml(cfg_dir):
    (cfg_dir / "fe.yaml").unlink()
    with pytest.raises(ConfigError, match="fe.yaml: file not found"):
        load_named_section("fe", cfg_dir)


def test_validate_uniaxial_json(capsys):
    pytest.importorskip("ngsolve")
    assert main(["fe", "validate", "uniaxial", "--json"]) == 0
    records = json.loads(capsys.readouterr().out)
    assert {r["case"] for r in records} == {"uniaxial"}
    assert all(set(r) >= {"case", "params", "computed", "reference", "rel_error"} for r in records)


@pytest.mark.parametrize(
    ("file", "key", "value", "words"),
    [
        ("fe.yaml", "element_order", 1, "fe.yaml"),
        ("robot.yaml", "tail_structure.silicone_poisson_ratio", 0.5, "robot.yaml"),
    ],
)
def test_config_command_checks_the_fe_settings(cfg_dir, capsys, file, key, value, words):
    """`fishtail-twin config` checks fe.yaml and robot.yaml's tail_structure too."""
    _edit(cfg_dir / file, key, value)
    code = main(["config", "--config", str(cfg_dir)])
    err = capsys.readouterr().err
    assert code == 2 and words in err and "Traceback" not in err
