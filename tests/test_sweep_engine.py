"""Sweeps on Dask: a real ``dask scheduler`` and ``dask worker`` processes on localhost,
started here (the OS picks free ports), and ``fishtail-twin sweep`` run as a user would.

Determinism (the same numbers, bit for bit, through ``--scheduler``, ``--jobs 1`` and this
process), resumption (a deleted half of the cache is all that is computed again), a worker
killed mid-sweep, and a failing case. The plumbing cases use the cheap stand-in water and
a few cycles; one small panel-method sweep checks the real solver the same way. No thrust
number is pinned here: the physics tests own those.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from fishtail_twin.config import load_config
from fishtail_twin.core.scenario import Case
from fishtail_twin.core.sweep import RESULT_KEYS, Axis, expand_cases, parse_set, run_spec
from fishtail_twin.core.sweep_cache import ResultCache
from fishtail_twin.sweep_engine import DaskEngine, warm_up_report

# Real Dask clusters (scheduler and worker processes): seconds to a minute per test.
pytestmark = [pytest.mark.dask, pytest.mark.slow]

DASK = Path(sys.executable).with_name("dask")
GRID = [
    "--pressures",
    "100000,200000,300000",
    "--set",
    "chain.stiffness_nm_per_rad*=0.9,1.1",
    "--set",
    "hydro.model=standin",
]
GRID_AXES = [
    parse_set("chain.stiffness_nm_per_rad*=0.9,1.1"),
    parse_set("hydro.model=standin"),
    Axis("pump.amplitude_pa", (1e5, 2e5, 3e5)),
]


def _wait_for(condition, timeout_s: float, what: str):
    """Poll ``condition`` until it returns something truthy (never a fixed sleep)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.02)
    pytest.fail(f"timed out after {timeout_s:g} s waiting for {what}")


def _stop(proc: subprocess.Popen) -> None:
    """SIGTERM the process group, SIGKILL it if it lingers."""
    for sig, wait in ((signal.SIGTERM, 15), (signal.SIGKILL, 15)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            break
        try:
            proc.wait(timeout=wait)
            break
        except subprocess.TimeoutExpired:
            continue
    proc.wait(timeout=15)


class LocalDask:
    """A scheduler and workers as real CLI processes, each in its own process group."""

    def __init__(self, directory: Path):
        self.dir = directory
        self.procs: list[subprocess.Popen] = []
        sched_file = directory / "scheduler.json"
        self._spawn(
            "scheduler",
            [DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard"]
            + ["--scheduler-file", sched_file, "--idle-timeout", "900"],
        )
        _wait_for(sched_file.exists, 60, "the scheduler file")
        self.address = _wait_for(lambda: _read_address(sched_file), 60, "the scheduler address")
        from distributed import Client

        self.client = Client(self.address, timeout=30)

    def _spawn(self, name: str, argv: list) -> subprocess.Popen:
        log = (self.dir / f"{name}.log").open("w")
        proc = subprocess.Popen(
            [str(a) for a in argv], stdout=log, stderr=subprocess.STDOUT, start_new_session=True
        )
        self.procs.append(proc)
        return proc

    def start_worker(self, name: str) -> tuple[subprocess.Popen, str]:
        """Start ``dask worker NAME`` (nanny + 1 process, 1 thread); (process, its address)."""
        proc = self._spawn(
            name,
            [DASK, "worker", self.address, "--name", name, "--nthreads", "1", "--nworkers", "1"]
            + ["--host", "127.0.0.1", "--no-dashboard", "--death-timeout", "60"]
            + ["--local-directory", self.dir / name],
        )
        address = _wait_for(lambda: self.worker_address(name), 120, f"worker {name}")
        return proc, address

    def worker_address(self, name: str) -> str | None:
        workers = self.client.scheduler_info(n_workers=-1)["workers"]
        return next((a for a, w in workers.items() if w["name"] == name), None)

    def close(self) -> None:
        self.client.close()
        for proc in reversed(self.procs):
            _stop(proc)


def _read_address(path: Path) -> str | None:
    try:
        return json.loads(path.read_text())["address"]
    except (OSError, ValueError, KeyError):
        return None


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    c = LocalDask(tmp_path_factory.mktemp("dask"))
    try:
        c.start_worker("w0")
        c.start_worker("w1")
        yield c
    finally:
        c.close()


def _sweep_cmd(*argv, cache: Path, out: Path | None = None) -> list[str]:
    extra = ["--out", str(out)] if out else []
    return [
        sys.executable,
        "-m",
        "fishtail_twin",
        "sweep",
        *argv,
        "--cache",
        str(cache),
        "--json",
    ] + extra


def sweep(*argv, cache: Path, out: Path | None = None) -> tuple[int, dict | None, str]:
    proc = subprocess.run(
        _sweep_cmd(*argv, cache=cache, out=out), capture_output=True, text=True, timeout=600
    )
    return proc.returncode, (json.loads(proc.stdout) if proc.stdout else None), proc.stderr


def physics(rows: list[dict]) -> dict[str, dict]:
    """Case key -> the outputs that must not depend on where or when the case ran."""
    return {r["case_key"]: {k: r[k] for k in RESULT_KEYS} for r in rows}


def assert_same_series(cache_a: Path, cache_b: Path, keys) -> None:
    for key in keys:
        (ra, wa), (rb, wb) = ResultCache(cache_a).arrays(key), ResultCache(cache_b).arrays(key)
        assert ra.keys() == rb.keys() and (wa is None) == (wb is None)
        for name in ra:
            np.testing.assert_array_equal(ra[name], rb[name], err_msg=name)
        for a, b in zip(wa or (), wb or (), strict=True):
            np.testing.assert_array_equal(a, b)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The 6-case stand-in sweep through ``--jobs 1`` (a LocalCluster of one worker)."""
    d = tmp_path_factory.mktemp("reference")
    rc, doc, err = sweep(*GRID, "--cycles", "3", "--jobs", "1", cache=d / "cache", out=d / "out")
    assert rc == 0, err
    return doc, d / "cache", d / "out"


def test_local_sweep_writes_a_tidy_table_and_a_plot_per_swept_parameter(reference):
    doc, cache, out = reference
    assert doc["counts"] == {"cases": 6, "cached": 0, "computed": 6, "failed": 0}
    rows = doc["rows"]
    assert [r["status"] for r in rows] == ["ok"] * 6 and not any(r["cached"] for r in rows)
    assert [r["pump.amplitude_pa"] for r in rows] == [1e5, 2e5, 3e5] * 2
    table = pq.read_table(out / "sweep.parquet").to_pylist()
    assert physics(table) == physics(rows)
    for col in (
        "chain.stiffness_nm_per_rad*",
        "hydro.model",
        "worker",
        "task_time_s",
        "wall_time_s",
    ):
        assert col in table[0], col
    assert (out / "sweep.csv").read_text().count("\n") == 7
    pngs = sorted(p.name for p in out.glob("*.png"))
    # one plot per parameter that takes more than one value; the paper's Figs. 8-10 only
    # for a pressure (x frequency) sweep
    assert pngs == ["sweep_chain.stiffness_nm_per_rad_scale.png", "sweep_pump.amplitude_pa.png"]
    assert len(list(cache.glob("*.json"))) == 6


def test_scheduler_and_jobs_1_give_identical_results(cluster, reference, tmp_path):
    doc, ref_cache, _ = reference
    rc, got, err = sweep(*GRID, "--cycles", "3", "--scheduler", cluster.address, cache=tmp_path)
    assert rc == 0, err
    assert physics(got["rows"]) == physics(doc["rows"])
    workers = {r["worker"] for r in got["rows"]}
    assert workers <= {cluster.worker_address("w0"), cluster.worker_address("w1")}, workers
    assert_same_series(ref_cache, tmp_path, physics(doc["rows"]))


def test_deleting_half_the_cache_recomputes_only_that_half(cluster, reference, tmp_path):
    doc, ref_cache, _ = reference
    cache = tmp_path / "cache"
    shutil.copytree(ref_cache, cache)
    keys = [r["case_key"] for r in doc["rows"]]
    deleted = set(keys[::2])
    for key in deleted:
        (cache / f"{key}.json").unlink()
        (cache / f"{key}.npz").unlink()
    rc, got, err = sweep(*GRID, "--cycles", "3", "--scheduler", cluster.address, cache=cache)
    assert rc == 0, err
    assert got["counts"] == {"cases": 6, "cached": 3, "computed": 3, "failed": 0}
    assert {r["case_key"] for r in got["rows"] if not r["cached"]} == deleted
    assert physics(got["rows"]) == physics(doc["rows"])
    rc, again, err = sweep(*GRID, "--cycles", "3", "--scheduler", cluster.address, cache=cache)
    assert rc == 0 and again["counts"]["computed"] == 0 and again["counts"]["cached"] == 6, err


def test_a_worker_killed_mid_sweep_loses_nothing(cluster, tmp_path):
    victim, victim_addr = cluster.start_worker("victim")
    cmd = _sweep_cmd(*GRID, "--cycles", "12", "--scheduler", cluster.address, cache=tmp_path)
    run = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        busy = _wait_for(
            lambda: cluster.client.processing(workers=[victim_addr]).get(victim_addr),
            120,
            "the victim worker to run a case",
        )
        os.killpg(victim.pid, signal.SIGKILL)  # nanny and worker process, no goodbye
        out, err = run.communicate(timeout=600)
    finally:
        run.kill() if run.poll() is None else None
        _stop(victim)
    assert run.returncode == 0, err
    rows = json.loads(out)["rows"]
    assert [r["status"] for r in rows] == ["ok"] * 6
    by_key = {r["case_key"]: r for r in rows}
    lost = {k.removeprefix("fishtail-case-") for k in busy}
    assert lost and all(by_key[k]["worker"] != victim_addr for k in lost), (lost, by_key)
    # the same numbers as in this process
    cases = expand_cases(load_config(), GRID_AXES, Case(cycles=12))
    expected = {c.key: {k: run_spec(c.spec)["stats"][k] for k in RESULT_KEYS} for c in cases}
    assert physics(rows) == expected


def test_ctrl_c_keeps_the_finished_cases_and_a_rerun_computes_the_rest(cluster, tmp_path):
    cmd = _sweep_cmd(*GRID, "--cycles", "12", "--jobs", "1", cache=tmp_path)
    run = subprocess.Popen(
        cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True
    )
    try:
        _wait_for(lambda: list(tmp_path.glob("*.json")), 300, "a first finished case")
        os.killpg(run.pid, signal.SIGINT)  # what Ctrl-C in a terminal sends
        out, err = run.communicate(timeout=120)
    finally:
        if run.poll() is None:
            os.killpg(run.pid, signal.SIGKILL)
    assert run.returncode == 130, err
    assert "Traceback" not in err and "run the same command again" in err, err
    kept = len(list(tmp_path.glob("*.json")))
    assert 1 <= kept < 6
    rc, doc, err = sweep(*GRID, "--cycles", "12", "--scheduler", cluster.address, cache=tmp_path)
    assert rc == 0, err
    assert doc["counts"] == {"cases": 6, "cached": kept, "computed": 6 - kept, "failed": 0}


def test_a_failing_case_is_reported_and_the_others_go_on(cluster, tmp_path):
    # 100 kHz: the run is shorter than one 20 ms step (a run-time failure, not bad input)
    args = ["--frequencies", "1,100000", "--set", "hydro.model=standin", "--cycles", "3"]
    rc, doc, err = sweep(*args, "--scheduler", cluster.address, cache=tmp_path, out=tmp_path / "o")
    assert rc == 1, err
    ok, bad = doc["rows"]
    (listed,) = json.loads((tmp_path / "o" / "failed_cases.json").read_text())
    assert (
        listed["error"] == bad["error"] and listed["spec"]["config"]["pump"]["frequency_hz"] == 1e5
    )
    assert ok["status"] == "ok" and bad["status"] == "failed"
    assert (
        bad["error"].startswith("SimulationError: run too short") and bad["mean_thrust_n"] is None
    )
    assert f"case 1 failed (hydro.model='standin', pump.frequency_hz=100000): {bad['error']}" in err
    saved = json.loads((tmp_path / f"{bad['case_key']}.failed.json").read_text())
    assert (
        saved["spec"]["config"]["pump"]["frequency_hz"] == 1e5 and "Traceback" in saved["traceback"]
    )
    assert "Traceback" not in err
    rc, doc, _ = sweep(*args, "--scheduler", cluster.address, cache=tmp_path)
    assert rc == 1 and doc["counts"] == {"cases": 2, "cached": 1, "computed": 0, "failed": 1}


def test_a_pressure_sweep_still_writes_the_papers_figures(cluster, tmp_path):
    rc, doc, err = sweep(
        *["--pressures", "100000,300000", "--set", "hydro.model=standin", "--cycles", "3"],
        *["--scheduler", cluster.address],
        cache=tmp_path / "cache",
        out=tmp_path / "out",
    )
    assert rc == 0, err
    names = {Path(f).name for f in doc["files"]}
    assert {"fig8_forces_vs_time.png", "fig9_mean_thrust_vs_pressure.png"} <= names
    assert "sweep_pump.amplitude_pa.png" in names and doc["fit"]["a_n_per_pa2"] > 0


def test_a_panel_method_case_on_the_cluster_matches_this_process(cluster, tmp_path):
    rc, doc, err = sweep(
        *["--pressures", "300000", "--cycles", "3", "--scheduler", cluster.address],
        cache=tmp_path / "cache",
        out=tmp_path / "out",
    )
    assert rc == 0, err
    (case,) = expand_cases(load_config(), [Axis("pump.amplitude_pa", (3e5,))], Case(cycles=3))
    expected = run_spec(case.spec)
    assert physics(doc["rows"]) == {case.key: {k: expected["stats"][k] for k in RESULT_KEYS}}
    record, wake = ResultCache(tmp_path / "cache").arrays(case.key)
    np.testing.assert_array_equal(record["thrust_n"], expected["record"]["thrust_n"])
    np.testing.assert_array_equal(wake[1], expected["wake"][1])  # wake panel corners
    assert (tmp_path / "out" / "fig10_wake.png").exists()


def test_every_worker_warms_numba_up_before_its_first_case_also_one_that_joins_late(cluster):
    (case,) = expand_cases(load_config(), [Axis("pump.amplitude_pa", (3e5,))], Case(cycles=3))
    late = None
    with DaskEngine(scheduler=cluster.address) as engine:
        engine.prepare([case.spec])  # registers the warm-up plugin; waits for its setup
        assert set(engine.warm_up) == {cluster.worker_address("w0"), cluster.worker_address("w1")}
        assert all(t is not None and t > 0 and e is None for t, e in engine.warm_up.values())
        try:
            late, late_addr = cluster.start_worker("late")

            def warmed_up():
                report = engine.client.run(warm_up_report, workers=[late_addr])[late_addr]
                return report if report[0] is not None else None

            seconds, error = _wait_for(warmed_up, 120, "the late worker's warm-up")
            assert seconds > 0 and error is None
        finally:
            if late is not None:
                _stop(late)
    # the plugin is removed with the client: a later client's workers are not warmed up
    assert (
        "fishtail-warm-up"
        not in cluster.client.run(lambda dask_worker: list(dask_worker.plugins))[
            cluster.worker_address("w0")
        ]
    )
