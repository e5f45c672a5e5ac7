"""``fishtail-twin sweep`` refuses bad input at once: a one-line error, exit 2, no
traceback, and nothing computed (the Dask runs are in tests/test_sweep_engine.py)."""

import socket
import subprocess
import sys

import pytest

from fishtail_twin.cli import main

CHEAP = ["--set", "hydro.model=standin", "--cycles", "3"]


@pytest.mark.parametrize(
    "argv,words",
    [
        (["--set", "chain.nope=1"], "chain has no key 'nope'"),
        (["--set", "nope.x=1"], "unknown section 'nope'"),
        (["--set", "chain.stiffness_nm_per_rad=0.8:1.2:0.1"], "is a list of 4 values"),
        (["--set", "chain.stiffness_nm_per_rad[9]=1"], "index 9 is out of range"),
        (["--set", "hydro.free_wake=maybe"], "expected true/false, got 'maybe'"),
        (["--set", "hydro.free_stream_speed_m_s=0,-1"], "value -1: hydro.yaml"),
        (["--set", "pump.frequency_hz=0"], "key 'frequency_hz': expected a value > 0"),
        (["--set", "chain.integrator=euler"], "expected one of"),
        (["--set", "hydro.wake_max_rows=1:2:0"], "step > 0"),
        (["--set", "junk"], "expected section.key=VALUES"),
        (["--pressures", "0:400000:100000"], "--pressures 0:400000:100000: value 400000.0"),
        (["--pressures", "a,b"], "--pressures: expected 'a,b,c'"),
        (["--frequencies", "1,2", "--pressures", "1,2,3", "--zip"], "--zip needs lists"),
        (["--cycles", "2"], "--cycles must be at least 3"),
        (["--jobs", "0"], "--jobs must be >= 1"),
        (["--scheduler", "foo"], "--scheduler foo: cannot connect: missing port number"),
        (["--scheduler", "http://127.0.0.1:1"], "unknown address scheme 'http'"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_nothing_runs(tmp_path, capsys, argv, words):
    cache = tmp_path / "cache"
    rc = main(["sweep", *CHEAP, *argv, "--cache", str(cache)])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert err.count("\n") == 1 and err.startswith("fishtail-twin sweep: error: "), err
    assert words in err, err
    assert not cache.exists() or not any(cache.iterdir())


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize(
    "argv,words",
    [
        (["--set", "hydro.free_wake=maybe"], "value 'maybe': hydro.yaml: key 'free_wake'"),
        # nothing listens there: the connection times out after --scheduler-timeout
        pytest.param(
            ["--scheduler", f"tcp://127.0.0.1:{_free_port()}", "--scheduler-timeout", "1"],
            "cannot connect: Timed out trying to connect",
            marks=pytest.mark.slow,
        ),
    ],
)
def test_as_a_process_no_traceback(tmp_path, argv, words):
    proc = subprocess.run(
        [sys.executable, "-m", "fishtail_twin", "sweep", *CHEAP, *argv, "--cache", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr and proc.stderr.count("\n") == 1, proc.stderr
    assert words in proc.stderr and proc.stdout == ""
