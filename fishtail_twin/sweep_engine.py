"""Engines that run sweep cases: in this process, or on Dask distributed.

:class:`DaskEngine` runs every case as one Dask task of
:func:`fishtail_twin.core.sweep.run_spec`: on a ``LocalCluster`` of J worker processes
(``--jobs J``), or on an existing cluster through its scheduler address (``--scheduler
tcp://HOST:PORT``, workers started with ``dask worker``). Dask does the scheduling: a task
whose worker dies is run again on another one, and a task that kills
``distributed.scheduler.allowed-failures`` + 1 workers (3 + 1 by default) fails as
``KilledWorker``.

numba on the workers: the panel kernels are compiled with ``cache=True``, so their machine
code is kept on disk (next to the installed sources, or ``~/.cache/numba`` where those are
read-only, or ``NUMBA_CACHE_DIR``). The :class:`WarmUp` worker plugin runs one short, coarse
panel case on every worker before it takes its first case, off the worker's event loop: a
worker compiles (or loads from the disk cache) once, compile time stays out of the cases'
timings, and a worker restarted after a crash warms up again from the disk cache.
"""

from __future__ import annotations

import asyncio
import logging
import os
import time
from collections import defaultdict
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from distributed.diagnostics.plugin import WorkerPlugin

from fishtail_twin.core.sweep import case_key, code_version, run_spec
from fishtail_twin.errors import InputError

__all__ = ["SerialEngine", "DaskEngine", "WarmUp", "warm_up_spec", "warm_up_report", "execute"]

Outcome = dict[str, Any]


class SerialEngine:
    """Every case in this process, in order (the library's ``jobs=1``)."""

    description = "this process"
    n_workers = 1

    def __enter__(self) -> SerialEngine:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def run(
        self, specs: Sequence[dict], task: Callable[[dict], Outcome] | None = None
    ) -> Iterator[tuple[int, Outcome]]:
        """Yield (index, outcome of ``task`` (default :func:`run_spec`) plus ``worker``)
        for every spec."""
        for i, spec in enumerate(specs):
            yield i, {**(task or run_spec)(spec), "worker": "local"}


def _silence_worker_logs() -> None:
    """On a worker, before an interrupted sweep closes it: no shutdown tracebacks."""
    for name in ("distributed", "asyncio"):
        logging.getLogger(name).setLevel(logging.CRITICAL + 1)


def _task(spec: dict, task: Callable[[dict], Outcome] | None = None) -> Outcome:
    """One case on a Dask worker: ``task`` (default :func:`run_spec`), plus the worker's
    address."""
    from distributed import get_worker

    out = (task or run_spec)(spec)
    try:
        out["worker"] = get_worker().address
    except ValueError:  # not on a worker (Dask's synchronous scheduler)
        out["worker"] = "local"
    return out


def warm_up_spec(specs: Sequence[dict]) -> dict | None:
    """A short, coarse copy of the first panel-method case, or None if none uses panels."""
    from fishtail_twin.core.scenario import Case, transient_cycles
    from fishtail_twin.core.studies import scale_mesh
    from fishtail_twin.core.sweep import config_from_spec, spec_from_config

    for spec in specs:
        if spec["config"]["hydro"]["model"] == "panel" and spec["run"]["water"] != "none":
            cfg = config_from_spec(spec)
            cfg = scale_mesh(cfg, 0.5)
            run = spec["run"]
            case = Case(cycles=transient_cycles(cfg) + 1, coupling=run["coupling"])
            return spec_from_config(cfg, case)
    return None


class WarmUp(WorkerPlugin):
    """Worker plugin: set ``NUMBA_CACHE_DIR`` (optional), then run one warm-up case.

    ``setup`` runs when the plugin is registered (on every worker then connected) and on
    every worker that joins later, before that worker runs a task. The case runs in a
    thread so that the worker keeps answering the scheduler while numba compiles.
    """

    name = "fishtail-warm-up"

    def __init__(self, spec: dict | None, numba_cache_dir: str | None = None):
        self.spec = spec
        self.numba_cache_dir = numba_cache_dir
        self.seconds: float | None = None
        self.error: str | None = None

    async def setup(self, worker: Any) -> None:
        if self.numba_cache_dir:
            os.environ["NUMBA_CACHE_DIR"] = self.numba_cache_dir  # read when numba loads
        if self.spec is None:
            return
        t0 = time.perf_counter()
        out = await asyncio.get_running_loop().run_in_executor(None, run_spec, self.spec)
        self.seconds = time.perf_counter() - t0
        if out["status"] != "ok":
            self.error = out["error"]


def warm_up_report(dask_worker: Any) -> tuple[float | None, str | None]:
    """(seconds, error) of this worker's warm-up; for ``client.run(warm_up_report)``."""
    plugin = dask_worker.plugins.get(WarmUp.name)
    return (plugin.seconds, plugin.error) if plugin else (None, "no warm-up plugin")


#: Worker preload (Python source) of the LocalCluster: a Ctrl-C in the terminal reaches the
#: whole process group; the client alone handles it and closes the cluster, so the local
#: workers ignore it rather than die printing tracebacks.
_IGNORE_SIGINT = "import signal; signal.signal(signal.SIGINT, signal.SIG_IGN)"


class DaskEngine:
    """Cases as Dask tasks on a LocalCluster (``jobs``) or an existing cluster (``scheduler``).

    Args:
        jobs: worker processes of the LocalCluster (one thread each).
        scheduler: address of a running scheduler, e.g. ``tcp://10.0.0.5:8786``.
        connect_timeout_s: how long to try to reach the scheduler.
        workers_timeout_s: how long to wait for a first worker on that scheduler.
        numba_cache_dir: ``NUMBA_CACHE_DIR`` to set on every worker, or None.
    """

    def __init__(
        self,
        jobs: int | None = None,
        scheduler: str | None = None,
        *,
        connect_timeout_s: float = 10.0,
        workers_timeout_s: float = 60.0,
        numba_cache_dir: str | None = None,
    ):
        if (jobs is None) == (scheduler is None):
            raise ValueError("give exactly one of jobs and scheduler")
        self.jobs, self.scheduler = jobs, scheduler
        self.connect_timeout_s, self.workers_timeout_s = connect_timeout_s, workers_timeout_s
        self.numba_cache_dir = numba_cache_dir
        self.cluster: Any = None
        self.client: Any = None
        self.warm_up: dict[str, tuple[float | None, str | None]] = {}
        self._plugin = False
        #: called with one-line progress messages (warm-up); None: silent
        self.log: Callable[[str], None] | None = None

    # ----------------------------------------------------------------- lifecycle
    def __enter__(self) -> DaskEngine:
        from distributed import Client, LocalCluster

        # Dask logs every start and stop at INFO; show that only with fishtail-twin -v.
        logging.getLogger("distributed").setLevel(max(logging.WARNING, logging.root.level))
        import signal

        from fishtail_twin.ros.processes import SignalLatch

        # Ctrl-C / SIGTERM while the cluster starts are held until it is up: interrupted
        # half-way, a LocalCluster cannot be closed (Dask's exit hook then fails with an
        # AssertionError traceback, workers still in Status.init).
        latch = SignalLatch()
        try:
            with latch:
                if self.scheduler is None:
                    self.cluster = LocalCluster(
                        n_workers=self.jobs,
                        threads_per_worker=1,
                        processes=True,
                        host="127.0.0.1",
                        dashboard_address=":0",  # any free port: never clash on 8787
                        silence_logs=logging.ERROR,
                        preload=[_IGNORE_SIGINT],
                    )
                    self.client = Client(self.cluster)
                else:
                    self._connect(Client)
        except BaseException:
            self.__exit__()
            raise
        if latch.signum:
            self.__exit__(KeyboardInterrupt)
            signal.raise_signal(latch.signum)  # now as the caller handles it
        if self.log:
            self.log(f"engine: {self.description}")
        return self

    def _connect(self, client_cls: Any) -> None:
        where = f"--scheduler {self.scheduler}"
        try:
            self.client = client_cls(self.scheduler, timeout=self.connect_timeout_s)
        except (OSError, ValueError, TypeError) as exc:
            raise InputError(f"{where}: cannot connect: {exc}") from None
        try:
            self.client.wait_for_workers(1, timeout=self.workers_timeout_s)
        except TimeoutError:
            raise InputError(
                f"{where}: no worker connected within {self.workers_timeout_s:g} s "
                f"(start one with: dask worker {self.scheduler})"
            ) from None
        self._check_workers(where)

    def _check_workers(self, where: str) -> None:
        """Every worker must run this code version, with matching Dask packages."""
        try:
            versions = self.client.run(code_version)
        except Exception as exc:
            raise InputError(
                f"{where}: a worker cannot run fishtail_twin ({type(exc).__name__}: "
                f"{str(exc).splitlines()[0] if str(exc) else ''}); install it on every "
                "worker machine (see the README)"
            ) from None
        here = code_version()
        bad = {addr: v for addr, v in versions.items() if v != here}
        if bad:
            addr, v = next(iter(bad.items()))
            raise InputError(
                f"{where}: worker {addr} runs fishtail_twin code {v}, this client {here}; "
                f"install the same commit and libraries on every worker ({len(bad)} differ)"
            )
        try:
            self.client.get_versions(check=True)
        except ValueError as exc:
            first = str(exc).strip().splitlines()[0]
            raise InputError(f"{where}: package versions differ: {first}") from None

    def __exit__(self, exc_type: type | None = None, *exc: object) -> None:
        if exc_type is not None and issubclass(exc_type, KeyboardInterrupt):
            # The local workers got the same Ctrl-C: their shutdown chatter (warnings,
            # nanny tracebacks) says nothing to the user, whose finished cases are cached.
            # That goes for the workers' own logs (a warm-up cut short logs a traceback
            # there) and for asyncio's "exception was never retrieved" here.
            for name in ("distributed", "asyncio"):
                logging.getLogger(name).setLevel(logging.CRITICAL + 1)
            if self.cluster is not None and self.client is not None:
                try:
                    self.client.run(_silence_worker_logs)
                except Exception:  # a worker already gone: nothing left to silence
                    pass
        if self.client is not None:
            if self.scheduler is not None and self._plugin:
                try:
                    self.client.unregister_worker_plugin(WarmUp.name)
                except Exception:  # the plugin is only a courtesy to later clients
                    pass
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        self.client = self.cluster = None

    # ----------------------------------------------------------------- running
    @property
    def n_workers(self) -> int:
        return len(self.client.scheduler_info(n_workers=-1)["workers"])

    @property
    def description(self) -> str:
        if self.scheduler is None:
            return f"Dask LocalCluster, {self.jobs} worker process(es)"
        return f"Dask scheduler {self.scheduler}, {self.n_workers} worker(s)"

    def prepare(self, specs: Sequence[dict]) -> None:
        """Register the warm-up plugin (runs on every worker now, and on later ones)."""
        spec = warm_up_spec(specs)
        if spec is None and not self.numba_cache_dir:
            return
        if self.log and spec is not None:
            self.log(f"numba warm-up on {self.n_workers} worker(s) (compile or load kernels)")
        self.client.register_plugin(WarmUp(spec, self.numba_cache_dir))
        self._plugin = True
        self.warm_up = self.client.run(warm_up_report)
        times = sorted(t for t, _ in self.warm_up.values() if t is not None)
        errors = sorted({e for _, e in self.warm_up.values() if e})
        if self.log and spec is not None:
            self.log(
                f"warm-up took {', '.join(f'{t:.1f}' for t in times)} s"
                + (f"; it failed ({errors[0]}), the cases will compile" if errors else "")
            )

    def run(
        self, specs: Sequence[dict], task: Callable[[dict], Outcome] | None = None
    ) -> Iterator[tuple[int, Outcome]]:
        """Submit every spec; yield (index, outcome) as cases finish, in any order.

        ``task``: the function each spec runs on a worker (default :func:`run_spec`; a
        module-level function, so that Dask sends it by name)."""
        from distributed import as_completed

        by_key: dict[str, list[int]] = defaultdict(list)
        for i, spec in enumerate(specs):
            by_key[case_key(spec)].append(i)
        futures = {
            self.client.submit(_task, specs[idx[0]], task, key=f"fishtail-case-{key}"): idx
            for key, idx in by_key.items()
        }
        for fut in as_completed(futures):
            outcome = _future_outcome(fut)
            fut.release()
            for i in futures[fut]:
                yield i, outcome


def _future_outcome(fut: Any) -> Outcome:
    """The task's own outcome, or a failure for a task Dask could not finish."""
    if fut.status == "finished":
        return fut.result()
    try:
        exc = fut.exception()
        error = f"{type(exc).__name__}: {str(exc).strip().splitlines()[0] if str(exc) else ''}"
    except Exception as other:  # cancelled
        error = f"{type(other).__name__}: {other}"
    return {"status": "failed", "error": error, "traceback": "", "worker": "", "task_time_s": None}


# --------------------------------------------------------------------------- a whole sweep
def execute(cases: Sequence[Any], engine: Any, cache: Any, on_outcome: Any = None) -> dict:
    """Run the cases not in ``cache`` on ``engine`` and store each one as it finishes.

    Args:
        cases: :class:`~fishtail_twin.core.sweep.SweepCase` list.
        engine: a :class:`SerialEngine` or :class:`DaskEngine`, not yet entered: it is
            started only if some case is not in the cache, and stopped at the end.
        cache: a :class:`~fishtail_twin.core.sweep_cache.ResultCache`.
        on_outcome: called as ``on_outcome(case, entry, cached)`` for every case, cached ones
            first; ``entry`` is the cache entry (``status``, ``stats``, ``worker``, ...).

    Returns:
        ``{"entries": {case index: entry}, "cached": n, "computed": n, "failed": n}``.
    """
    entries: dict[int, dict] = {}
    todo: dict[str, list[Any]] = defaultdict(list)
    for case in cases:
        entry = cache.get(case.key)
        if entry is None:
            todo[case.key].append(case)
        else:
            entries[case.index] = {**entry, "status": "ok", "cached": True}
            if on_outcome:
                on_outcome(case, entries[case.index], True)
    counts = {"cached": len(entries), "computed": 0, "failed": 0}
    groups = list(todo.values())
    specs = [group[0].spec for group in groups]
    if not specs:
        return {"entries": entries, **counts}
    with engine:
        if getattr(engine, "log", None):
            engine.log(f"{len(specs)} of {len(cases)} case(s) to compute; cache {cache.directory}")
        if hasattr(engine, "prepare"):
            engine.prepare(specs)
        for i, entry in _run_and_store(engine, specs, groups, cache):
            counts["computed" if entry["status"] == "ok" else "failed"] += 1
            for case in groups[i]:
                entries[case.index] = entry
                if on_outcome:
                    on_outcome(case, entry, False)
    return {"entries": entries, **counts}


def _run_and_store(engine: Any, specs: list, groups: list, cache: Any) -> Iterator:
    """(group index, cache entry) as cases finish; each is stored before it is yielded."""
    for i, outcome in engine.run(specs):
        entry = {
            "status": outcome["status"],
            "spec": specs[i],
            "stats": outcome.get("stats"),
            "worker": outcome.get("worker", ""),
            "task_time_s": outcome.get("task_time_s"),
            "task_cpu_s": outcome.get("task_cpu_s"),
            "code_version": specs[i]["code_version"],
            "finished_at": time.strftime("%Y-%m-%dT%H:%M:%S"),
        }
        key = groups[i][0].key
        if outcome["status"] == "ok":
            cache.put(key, entry, outcome)
        else:
            entry.update(error=outcome["error"], traceback=outcome.get("traceback", ""))
            cache.put_failure(key, entry)
        yield i, entry
