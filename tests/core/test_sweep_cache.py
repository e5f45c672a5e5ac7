"""The sweep's case cache: round trip, complete-or-absent entries, failures not cached."""

import json

import numpy as np
import pytest

from fishtail_twin.core.sweep_cache import ResultCache, default_cache_dir
from fishtail_twin.errors import InputError

KEY = "ab" * 32


def _outcome(with_wake=True):
    record = {"t": np.linspace(0.02, 1.0, 50), "q": np.arange(200.0).reshape(50, 4)}
    wake = (np.ones((3, 4, 3)), np.zeros((2, 4, 3)), np.array([0.5, -0.5])) if with_wake else None
    return {"status": "ok", "record": record, "wake": wake}


def test_round_trip(tmp_path):
    cache = ResultCache(tmp_path / "c")
    assert cache.get(KEY) is None
    cache.put(KEY, {"status": "ok", "stats": {"mean_thrust_n": 0.0151}}, _outcome())
    entry = cache.get(KEY)
    assert entry["stats"] == {"mean_thrust_n": 0.0151} and entry["key"] == KEY
    record, wake = cache.arrays(KEY)
    np.testing.assert_array_equal(record["q"], _outcome()["record"]["q"])
    np.testing.assert_array_equal(wake[2], [0.5, -0.5])
    cache.put("cd" * 32, {"status": "ok"}, _outcome(with_wake=False))
    assert cache.arrays("cd" * 32)[1] is None
    assert not list((tmp_path / "c").glob(".tmp-*"))  # temporaries renamed or removed


def test_an_incomplete_or_foreign_entry_is_a_miss(tmp_path):
    cache = ResultCache(tmp_path)
    cache.put(KEY, {"status": "ok"}, _outcome())
    (tmp_path / f"{KEY}.npz").unlink()  # arrays lost: the case is computed again
    assert cache.get(KEY) is None
    cache.put(KEY, {"status": "ok"}, _outcome())
    (tmp_path / f"{KEY}.json").write_text("{truncated")
    assert cache.get(KEY) is None
    other = "ef" * 32
    (tmp_path / f"{other}.json").write_text(json.dumps({"key": KEY}))
    (tmp_path / f"{other}.npz").write_bytes((tmp_path / f"{KEY}.npz").read_bytes())
    assert cache.get(other) is None  # a file renamed by hand is not that case


def test_a_failure_is_kept_for_the_user_but_is_not_a_hit(tmp_path):
    cache = ResultCache(tmp_path)
    path = cache.put_failure(KEY, {"status": "failed", "error": "SimulationError: x", "spec": {}})
    assert json.loads(path.read_text())["error"] == "SimulationError: x"
    assert cache.get(KEY) is None and path == cache.failure_path(KEY)
    cache.put(KEY, {"status": "ok"}, _outcome())  # a later success replaces it
    assert cache.get(KEY) is not None and not path.exists()


def test_default_directory(monkeypatch, tmp_path):
    monkeypatch.setenv("FISHTAIL_CACHE_DIR", str(tmp_path / "x"))
    assert default_cache_dir() == tmp_path / "x"
    monkeypatch.delenv("FISHTAIL_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert default_cache_dir() == tmp_path / "fishtail_twin" / "sweep"


def test_an_unusable_directory_is_an_input_error(tmp_path):
    (tmp_path / "file").write_text("")
    with pytest.raises(InputError, match="--cache .*cannot create it"):
        ResultCache(tmp_path / "file" / "sub")
