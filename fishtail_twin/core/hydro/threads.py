"""Thread counts of the panel solver's numba kernels and of BLAS (LU factor/solve)."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

__all__ = ["set_solver_threads", "solver_threads", "one_blas_thread"]


def set_solver_threads(n: int) -> None:
    """Use ``n`` threads in numba's parallel kernels and in BLAS, process-wide.

    Both pools busy-wait between parallel regions; with 2 cores shared by several twin
    processes, one thread each is faster and much steadier (see ``hydro.yaml``; measured
    on the loaded 2-core machine: a 161-step validation run took 8.3 s with numba's 2
    threads and 1.7 s with 1).
    """
    import numba
    from threadpoolctl import threadpool_limits

    numba.set_num_threads(min(int(n), _numba_max_threads()))
    threadpool_limits(limits=int(n), user_api="blas")


@contextlib.contextmanager
def solver_threads(n: int) -> Iterator[None]:
    """Run a block with ``n`` numba threads (this thread) and ``n`` BLAS threads."""
    import numba
    from threadpoolctl import threadpool_limits

    before = numba.get_num_threads()
    numba.set_num_threads(min(int(n), _numba_max_threads()))
    try:
        with threadpool_limits(limits=int(n), user_api="blas"):
            yield
    finally:
        numba.set_num_threads(before)


_BLAS_LIBS: list | None = None


@contextlib.contextmanager
def one_blas_thread() -> Iterator[None]:
    """Run a block with BLAS on one thread (the panel solver's small dense LU solves).

    The same as ``threadpool_limits(1, "blas")`` but it asks and sets the BLAS libraries
    directly (found once per process), a few microseconds instead of about 0.1 ms per
    call, and only touches them when they are not on one thread already.
    """
    global _BLAS_LIBS
    if _BLAS_LIBS is None:
        from threadpoolctl import ThreadpoolController

        _BLAS_LIBS = ThreadpoolController().select(user_api="blas").lib_controllers
    changed = [(lib, n) for lib in _BLAS_LIBS if (n := lib.get_num_threads()) != 1]
    for lib, _ in changed:
        lib.set_num_threads(1)
    try:
        yield
    finally:
        for lib, n in changed:
            lib.set_num_threads(n)


def _numba_max_threads() -> int:
    """NUMBA_NUM_THREADS, the most threads numba may use (its config module sets its
    attributes at import, which a type checker cannot see)."""
    import numba

    return int(numba.config.NUMBA_NUM_THREADS)  # type: ignore[attr-defined]
