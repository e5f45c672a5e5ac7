"""On-disk cache of sweep cases, keyed by :func:`fishtail_twin.core.sweep.case_key`.

One case is two files in the cache directory: ``<key>.npz`` (the time series and the wake
snapshot) and ``<key>.json`` (the spec, the statistics, the worker and the times). Each is
written to a temporary name and renamed into place, the JSON last, so a case is either
complete or absent: a crash, a Ctrl-C or a dead worker loses only the cases in flight.
Only successful cases are stored; a failed case is computed again on the next run.
"""

from __future__ import annotations

import json
import os
import tempfile
import typing
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["ResultCache", "default_cache_dir"]


def default_cache_dir() -> Path:
    """``$FISHTAIL_CACHE_DIR``, else ``$XDG_CACHE_HOME/fishtail_twin/sweep`` (~/.cache)."""
    env = os.environ.get("FISHTAIL_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "fishtail_twin" / "sweep"


class ResultCache:
    """Completed cases in ``directory`` (created if missing)."""

    def __init__(self, directory: str | os.PathLike):
        self.directory = Path(directory)
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            from fishtail_twin.errors import InputError

            raise InputError(
                f"--cache {self.directory}: cannot create it ({exc.strerror})"
            ) from None

    def _path(self, key: str, suffix: str) -> Path:
        return self.directory / f"{key}{suffix}"

    def get(self, key: str) -> dict[str, Any] | None:
        """The stored entry of ``key``, or None if it is absent or unreadable."""
        try:
            entry = json.loads(self._path(key, ".json").read_text())
        except (OSError, ValueError):
            return None
        if entry.get("key") != key or not self._path(key, ".npz").exists():
            return None
        return entry

    def put(self, key: str, entry: dict[str, Any], outcome: dict[str, Any]) -> None:
        """Store a successful case: ``entry`` (JSON-ready) and ``outcome``'s arrays."""
        arrays = {f"record/{k}": np.asarray(v) for k, v in outcome["record"].items()}
        wake = outcome.get("wake")
        if wake is not None:
            body, panels, mu = wake
            arrays["wake/body"], arrays["wake/panels"] = body, panels
            if mu is not None:
                arrays["wake/mu"] = mu
        self._atomic(
            self._path(key, ".npz"),
            lambda fh: np.savez_compressed(
                fh, **typing.cast(dict[str, Any], arrays)
            ),  # names, not options
        )
        text = json.dumps({**entry, "key": key}, indent=1, allow_nan=False).encode()
        self._atomic(self._path(key, ".json"), lambda fh: fh.write(text))
        self._path(key, ".failed.json").unlink(missing_ok=True)

    def put_failure(self, key: str, entry: dict[str, Any]) -> Path:
        """Keep a failed case's spec and error as ``<key>.failed.json``; it is not a hit."""
        path = self._path(key, ".failed.json")
        text = json.dumps({**entry, "key": key}, indent=1, allow_nan=False, default=str)
        self._atomic(path, lambda fh: fh.write(text.encode()))
        return path

    def failure_path(self, key: str) -> Path:
        """Where :meth:`put_failure` keeps the failed case ``key``."""
        return self._path(key, ".failed.json")

    def arrays(self, key: str) -> tuple[dict[str, np.ndarray], tuple | None]:
        """(time-series arrays, wake snapshot or None) of a stored case."""
        with np.load(self._path(key, ".npz")) as data:
            record = {k.split("/", 1)[1]: data[k] for k in data.files if k.startswith("record/")}
            wake = None
            if "wake/body" in data.files:
                mu = data["wake/mu"] if "wake/mu" in data.files else None
                wake = (data["wake/body"], data["wake/panels"], mu)
        return record, wake

    def _atomic(self, path: Path, write) -> None:
        fd, tmp = tempfile.mkstemp(dir=self.directory, prefix=".tmp-", suffix=path.suffix)
        try:
            with os.fdopen(fd, "wb") as fh:
                write(fh)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
