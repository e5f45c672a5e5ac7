"""Config loading: the defaults load, and each kind of bad input gives a clear ConfigError
(naming file and key) and exit code 2 from the CLI, never a traceback."""

import shutil
from pathlib import Path

import pytest
import yaml

from fishtail_twin.cli import main
from fishtail_twin.config import (
    CONFIG_FILES,
    default_config_dir,
    load_config,
    load_section,
    write_params_file,
)
from fishtail_twin.errors import ConfigError


@pytest.fixture
def cfg_dir(tmp_path):
    d = tmp_path / "cfg"
    shutil.copytree(default_config_dir(), d)
    return d


def edit(path: Path, key: str, value):
    doc = yaml.safe_load(path.read_text())
    (node,) = doc
    params = doc[node]["ros__parameters"]
    if value is KeyError:
        del params[key]
    else:
        params[key] = value
    path.write_text(yaml.safe_dump(doc))


def test_defaults_load_in_si_units():
    cfg = load_config()
    assert cfg.robot.n_links == cfg.chain.n_joints == 4
    assert cfg.robot.tail_length_m == pytest.approx(0.12)
    assert cfg.pump.frequency_hz == 1.0 and cfg.pump.rated_pressure_pa == 300e3
    assert cfg.topics.joint_states.type == "sensor_msgs/msg/JointState"


def test_roundtrip_through_params_file(tmp_path):
    cfg = load_config()
    for name, (fname, node, cls) in CONFIG_FILES.items():
        out = write_params_file(getattr(cfg, name), tmp_path / fname, node)
        assert load_section(out, cls) == getattr(cfg, name)


BAD = [
    # (file, key, value, words the message must contain)
    ("robot.yaml", "fore_body_length_m", -0.1, "value > 0"),
    ("robot.yaml", "link_length_m", [0.03, -0.03, 0.03, 0.03], "value > 0"),
    ("chain.yaml", "stiffness_nm_per_rad", [1.0, 0.0, 1.0, 1.0], "value > 0"),
    ("pump.yaml", "frequency_hz", 0.0, "value > 0"),
    ("pump.yaml", "frequency_hz", -1.0, "value > 0"),
    ("pump.yaml", "amplitude_pa", 350000.0, "rated_pressure_pa"),
    ("pump.yaml", "frequency_hz", "fast", "expected a number"),
    ("robot.yaml", "n_links", 4.5, "expected an integer"),
    ("pump.yaml", "waveform", "sawtooth", "expected one of"),
    ("chain.yaml", "stiffness_nm_per_rad", [1.0, 1.0], "expected 4 values"),
    ("hydro.yaml", "free_wake", "yes", "true/false"),
    ("hydro.yaml", "free_stream_speed_m_s", -0.1, "value >= 0"),
    ("hydro.yaml", "model", "water", "expected one of"),
    ("topics.yaml", "markers_rate_hz", 0.0, "value > 0"),
    ("pump.yaml", "amplitude_pa", KeyError, "missing key"),
    ("pump.yaml", "gain_pa", 1.0, "unknown key"),
    # Rules the mesh builder, the solver and the dynamics node apply; `config` used to pass
    # them (simulate and launch then failed without naming the file).
    ("hydro.yaml", "shed_fraction", 0.0, "fraction of a step"),
    ("robot.yaml", "fin_root_fairing_length_m", 0.05, "less than fin_chord_m"),
    ("hydro.yaml", "body_panels_around", 12, "unknown key"),  # now 2 x fin_panels_spanwise + 4
    ("hydro.yaml", "wake_fade_rows", 30, "fewer than wake_max_rows"),
    ("hydro.yaml", "tail_panels_per_link", 0, "value >= 1"),
    ("chain.yaml", "dt_s", 1e-10, "at least 1 ns"),
]


@pytest.mark.parametrize("fname,key,value,words", BAD)
def test_bad_value_names_file_and_key(cfg_dir, fname, key, value, words):
    edit(cfg_dir / fname, key, value)
    with pytest.raises(ConfigError) as err:
        load_config(cfg_dir)
    msg = str(err.value)
    assert fname in msg and f"'{key}'" in msg and words in msg, msg


def test_a_config_that_passes_the_check_builds_every_model(cfg_dir):
    """The other direction: values at the edge of what the check accepts are usable by the
    panel method (mesh, solver) and the chain."""
    import dataclasses

    from fishtail_twin.core.chain import Chain
    from fishtail_twin.core.hydro.fish import FishHydro

    edit(cfg_dir / "hydro.yaml", "fin_panels_spanwise", 1)
    edit(cfg_dir / "hydro.yaml", "fin_root_panels", 1)
    edit(cfg_dir / "hydro.yaml", "wake_fade_rows", 29)
    for key in ("body_panels_axial", "tail_panels_per_link", "fin_panels_chordwise"):
        edit(cfg_dir / "hydro.yaml", key, 1)
    cfg = load_config(cfg_dir)
    chain = Chain(cfg.robot, cfg.chain)
    water = FishHydro(cfg.robot, dataclasses.replace(cfg.hydro))
    loads = water.step(chain.kinematics(chain.initial_state(0.0)))
    assert loads.added_mass.shape == (4, 4)


def test_bad_nested_topic_key(cfg_dir):
    path = cfg_dir / "topics.yaml"
    doc = yaml.safe_load(path.read_text())
    doc["/**"]["ros__parameters"]["pressure"]["depth"] = 0
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError, match=r"topics.yaml: key 'pressure.depth': expected a value"):
        load_config(cfg_dir)


def test_missing_file(cfg_dir):
    (cfg_dir / "pump.yaml").unlink()
    with pytest.raises(ConfigError, match=r"pump.yaml: file not found"):
        load_config(cfg_dir)


def test_missing_directory(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(tmp_path / "nope")


def test_yaml_syntax_error_gives_line(cfg_dir):
    (cfg_dir / "chain.yaml").write_text("/fishtail/dynamics:\n  ros__parameters: [1, 2\n")
    with pytest.raises(ConfigError, match=r"chain.yaml: YAML syntax error at line \d+"):
        load_config(cfg_dir)


def test_not_a_params_file(cfg_dir):
    (cfg_dir / "hydro.yaml").write_text("free_wake: true\n")
    with pytest.raises(ConfigError, match="ros__parameters"):
        load_config(cfg_dir)


def test_cross_file_mismatch(cfg_dir):
    edit(cfg_dir / "robot.yaml", "n_links", 3)
    edit(cfg_dir / "robot.yaml", "link_length_m", [0.04, 0.04, 0.04])
    with pytest.raises(ConfigError, match=r"chain.yaml: key 'n_joints'"):
        load_config(cfg_dir)


def test_cli_reports_bad_config_with_exit_2_and_no_traceback(cfg_dir, capsys):
    edit(cfg_dir / "pump.yaml", "frequency_hz", 0.0)
    assert main(["config", "--config", str(cfg_dir)]) == 2
    err = capsys.readouterr().err
    assert "pump.yaml" in err and "frequency_hz" in err and "Traceback" not in err


def test_cli_config_ok(capsys):
    assert main(["config", "--json"]) == 0
    assert '"amplitude_pa": 300000.0' in capsys.readouterr().out
