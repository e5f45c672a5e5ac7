"""Bad input of every kind: each is refused with its exit code and a one-line message
(argparse's own errors add their usage line), never a traceback.

Commands that do not start ROS run in-process (``cli.main``: fast); the ones that do run
as subprocesses. Exit codes: 2 bad input, 3 a truncated recording used up to its damage.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest
import yaml
from campaign import CLI, assert_one_line_error

from fishtail_twin.cli import main
from fishtail_twin.config import default_config_dir
from fishtail_twin.ros.bag.writer import BagWriter

pytestmark = pytest.mark.reliability

ROOT = Path(__file__).resolve().parents[2]
TIP = str(ROOT / "examples" / "fe_tables" / "tip_force.csv")
PRESS = str(ROOT / "examples" / "fe_tables" / "pressure.csv")
SAMPLE = ROOT / "bags" / "sample"


def run_in_process(args: list[str], capsys) -> tuple[int, str]:
    """``fishtail-twin ARGS`` in this process: (exit code, stderr). argparse's own errors
    exit through SystemExit, as they do on the command line."""
    try:
        code = main(args)
    except SystemExit as exc:
        code = exc.code
    return code, capsys.readouterr().err


# ------------------------------------------------------------------ config values
CONFIG_CASES = [
    # (file, key, value, words); None value: delete the file
    ("pump.yaml", "frequency_hz", -1.0, "key 'frequency_hz': expected a value > 0"),
    ("pump.yaml", "amplitude_pa", 4.0e5, "rated_pressure_pa"),
    ("robot.yaml", "n_links", 4.5, "key 'n_links': expected an integer"),
    ("hydro.yaml", "fin_panels_spanwise", 0, "key 'fin_panels_spanwise'"),
    ("hydro.yaml", "wake_fade_rows", 40, "key 'wake_fade_rows'"),
    ("hydro.yaml", "model", "vortex", "key 'model': expected one of"),
    ("chain.yaml", "dt_s", 0.0, "key 'dt_s'"),
    ("topics.yaml", "namespace", 3, "key 'namespace': expected a string"),
    ("recorder.yaml", "compression", "brotli", "key 'compression'"),
    ("swim.yaml", "cross_flow_drag_coefficient", -1.2, "key 'cross_flow_drag_coefficient'"),
    ("robot.yaml", "fore_body_mass_kg", 0.0, "key 'fore_body_mass_kg': expected a value > 0"),
    ("pump.yaml", None, None, "pump.yaml: file not found"),
]


@pytest.mark.parametrize("fname,key,value,words", CONFIG_CASES, ids=lambda v: str(v))
@pytest.mark.parametrize("command", ["config", "simulate", "swim"])
def test_bad_config_values(tmp_path, capsys, command, fname, key, value, words):
    cfg = tmp_path / "cfg"
    shutil.copytree(default_config_dir(), cfg)
    path = cfg / fname
    if key is None:
        path.unlink()
    else:
        doc = yaml.safe_load(path.read_text())
        (node,) = doc
        doc[node]["ros__parameters"][key] = value
        path.write_text(yaml.safe_dump(doc))
    code, err = run_in_process([command, "--config", str(cfg)], capsys)
    assert code == 2
    assert_one_line_error(err, words)
    assert fname in err  # every message names the file


def test_yaml_syntax_error_names_line(tmp_path, capsys):
    cfg = tmp_path / "cfg"
    shutil.copytree(default_config_dir(), cfg)
    (cfg / "hydro.yaml").write_text("/fishtail/hydro:\n  ros__parameters: {model: [panel\n")
    code, err = run_in_process(["config", "--config", str(cfg)], capsys)
    assert code == 2
    assert_one_line_error(err, "hydro.yaml: YAML syntax error at line")


# ------------------------------------------------------------------ CLI values
CLI_CASES = [
    (["simulate", "--pressure", "-1e5"], "--pressure must be >= 0 Pa"),
    (["simulate", "--pressure", "-inf"], "--pressure must be >= 0 Pa"),
    (["simulate", "--pressure", "4e5"], "above the rated"),
    (["simulate", "--frequency", "-2"], "--frequency must be > 0"),
    (["simulate", "--speed", "-0.1"], "--speed must be >= 0"),
    (["simulate", "--cycles", "1e9"], "at most 1000000 steps"),
    (["simulate", "--cycles", "nan"], "--cycles must be a finite number"),
    (["simulate", "--cycles", "-3"], "--cycles must be at least"),
    (["simulate", "--water", "mud"], "invalid choice"),
    (["sweep", "--pressures", "abc"], "--pressures: expected"),
    (["sweep", "--pressures", "-1e5,0"], "key 'amplitude_pa': expected a value >= 0"),
    (["sweep", "--pressures", "0:1:0"], "step > 0"),
    (["sweep", "--pressures", "1e5", "--jobs", "0"], "--jobs must be >= 1"),
    (["sweep", "--pressures", "1e5", "--cycles", "1e12"], "at most 1000000 steps"),
    (["chain-info", "--pressure", "-1e5"], "--pressure"),
    (["validate", "wing", "--panels", "1"], "--panels"),
    (["validate", "theodorsen", "--k", "-0.5"], "--k"),
    (["calibrate", "--tip-force", TIP, "--pressure", PRESS, "-o", "x", "--order", "0"], "--order"),
    (["config", "--config", "/nonexistent/dir"], "does not exist"),
    (["launch", "--duration", "-1e3"], "--duration must be a finite time > 0"),
    (["launch", "--duration", "inf"], "--duration must be a finite time > 0"),
    (["launch", "--domain-id", "500"], "--domain-id must be in 0..101"),
    (["launch", "--mode", "fast"], "invalid choice"),
    (["record", "-o", "out/never"], "nothing to record"),
]  # fmt: skip


@pytest.mark.parametrize(
    "args,words", CLI_CASES, ids=lambda v: " ".join(v) if isinstance(v, list) else ""
)
def test_bad_cli_values(tmp_path, capsys, monkeypatch, args, words):
    monkeypatch.chdir(tmp_path)  # nothing may be written; if it were, not into the repo
    code, err = run_in_process(args, capsys)
    assert code == 2
    assert_one_line_error(err, words)
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------ CSV tables
HEADER = "force_n,theta_1_rad,theta_2_rad,theta_3_rad,theta_4_rad\n"
CSV_CASES = [
    ("", "empty table"),
    ("force_n,theta_1_rad\n0.1,0.0\n", "missing column 'theta_2_rad'"),
    (HEADER + "0.1,a,0,0,0\n", "not a number: 'a'"),
    (HEADER + "0.1,nan,0,0,0\n", "expected a finite number"),
    (HEADER + "0.1,0,0,0\n", "has 4 values, expected 5"),
    (HEADER, "too few rows"),
]


@pytest.mark.parametrize("text,words", CSV_CASES, ids=[w for _, w in CSV_CASES])
def test_bad_csv_tables(tmp_path, capsys, text, words):
    table = tmp_path / "tip.csv"
    table.write_text(text)
    out = tmp_path / "out" / "chain.yaml"
    code, err = run_in_process(
        ["calibrate", "--tip-force", str(table), "--pressure", PRESS, "-o", str(out)], capsys
    )
    assert code == 2
    assert_one_line_error(err, words)
    assert "tip.csv" in err and not out.exists()


def test_missing_csv_table(tmp_path, capsys):
    code, err = run_in_process(
        ["calibrate", "--tip-force", str(tmp_path / "no.csv"), "--pressure", PRESS, "-o", "x"],
        capsys,
    )
    assert code == 2
    assert_one_line_error(err, "file not found")


# ------------------------------------------------------------------ bag paths
@pytest.fixture(scope="module")
def bags(tmp_path_factory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("bags")
    (d / "empty_dir").mkdir()
    (d / "empty.mcap").write_bytes(b"")
    (d / "text.mcap").write_text("not an mcap file\n")
    cut = d / "cut"
    shutil.copytree(SAMPLE, cut)
    (mcap,) = cut.glob("*.mcap")
    mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])
    with BagWriter(d / "tiny", chunk_size=4096):  # a valid bag without messages
        pass
    return {
        "missing": d / "missing",
        "empty_dir": d / "empty_dir",
        "empty_file": d / "empty.mcap",
        "not_mcap": d / "text.mcap",
        "truncated": cut,
    }


BAG_CASES = [
    ("missing", 2, "no such bag"),
    ("empty_dir", 2, "holds no .mcap file"),
    ("empty_file", 2, "not an MCAP file"),
    ("not_mcap", 2, "not an MCAP file"),
]


@pytest.mark.parametrize("action", ["info", "export", "recover", "plot"])
@pytest.mark.parametrize("kind,code,words", BAG_CASES, ids=[k for k, _, _ in BAG_CASES])
def test_bad_bag_paths(bags, tmp_path, capsys, action, kind, code, words):
    extra = {"export": ["--csv", str(tmp_path / "csv")], "plot": ["-o", str(tmp_path / "p.png")]}
    got, err = run_in_process(["bag", action, str(bags[kind]), *extra.get(action, [])], capsys)
    assert got == code
    assert_one_line_error(err, words)
    assert list(tmp_path.iterdir()) == []


def test_truncated_bag(bags, tmp_path, capsys):
    """Cut in half inside its only chunk: info reports the damage (exit 0), export and
    recover say nothing is readable (exit 3) and change nothing."""
    bag = bags["truncated"]
    before = {p.name: p.read_bytes() for p in bag.iterdir()}
    assert main(["bag", "info", str(bag)]) == 0
    assert "Damaged:" in capsys.readouterr().out
    for args in (["export", "--csv", str(tmp_path / "csv")], ["recover"]):
        code, err = run_in_process(["bag", args[0], str(bag), *args[1:]], capsys)
        assert code == 3
        assert_one_line_error(err, "stopped at byte")
    assert {p.name: p.read_bytes() for p in bag.iterdir()} == before
    assert not (bag.parent / "cut_recovered").exists()


@pytest.mark.parametrize(
    "kind,code,words",
    [
        ("missing", 2, "no such bag"),
        ("not_mcap", 2, "not an MCAP file"),
        ("truncated", 3, "stopped at byte"),
    ],
)
def test_replay_bad_bags(bags, kind, code, words):
    out = subprocess.run(
        [*CLI, "replay", str(bags[kind]), "-r", "20", "--wait-for-subscribers", "0"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == code
    assert_one_line_error(out.stderr, words)


@pytest.mark.parametrize(
    "args,words",
    [(["-r", "0"], "rate > 0"), (["--start-offset", "-1"], "start offset >= 0"),
     (["--remap", "nonsense"], "FROM:=TO"), (["--topics", "/nope"], "not in the recording")],
)  # fmt: skip
def test_replay_bad_options(args, words):
    out = subprocess.run(
        [*CLI, "replay", str(SAMPLE), *args, "--wait-for-subscribers", "0"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2
    assert_one_line_error(out.stderr, words)


# ------------------------------------------------------------------ node parameters
def _yaml(tmp_path: Path, text: str) -> str:
    path = tmp_path / "p.yaml"
    path.write_text(text)
    return str(path)


NODE_CASES = [
    ("pump", ["-p", "amplitude_pa:=abc"], "expected a number, got 'abc'"),
    ("pump", ["-p", "amplitud_pa:=1.0"], "did you mean 'amplitude_pa'"),
    ("pump", ["-p", "frequency_hz:=0.0"], "key 'frequency_hz'"),
    ("pump", ["--params-file", "/nonexistent.yaml"], "params file not found"),
    ("pump", ["--params-file", "{bad_yaml}"], "YAML syntax error"),
    ("pump", ["--params-file", "{int_float}"], "the integer 200000"),
    ("dynamics", ["-p", "time_mode:=fast"], "key 'time_mode'"),
    ("dynamics", ["-p", "mode:=floating"], "key 'mode'"),
    ("dynamics", ["-p", "cross_flow_drag_coefficient:=-1.0"], "key 'cross_flow_drag_coefficient'"),
    ("dynamics", ["-p", "dt_s:=-0.01"], "key 'dt_s'"),
    ("hydro", ["-p", "shed_fraction:=0.0"], "key 'shed_fraction'"),
    ("hydro", ["-p", "threads:=0"], "key 'threads'"),
    ("recorder", ["-p", "compression:=brotli"], "key 'compression'"),
]


@pytest.mark.parametrize("node,args,words", NODE_CASES, ids=lambda v: str(v))
def test_bad_node_parameters(tmp_path, node, args, words):
    files = {
        "{bad_yaml}": _yaml(tmp_path, "/fishtail/pump: {ros__parameters: {a: [1\n"),
        "{int_float}": None,
    }
    int_float = tmp_path / "i.yaml"
    int_float.write_text("/fishtail/pump:\n  ros__parameters:\n    amplitude_pa: 200000\n")
    files["{int_float}"] = str(int_float)
    args = [files.get(a, a) for a in args]
    extra = ["-o", str(tmp_path / "bag")] if node == "recorder" else []
    out = subprocess.run(
        [*CLI, "node", node, *extra, "--ros-args", *args],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2, out.stderr
    assert_one_line_error(out.stderr, words)
    assert not (tmp_path / "bag").exists()
