"""Thread counts of the panel solver's numba kernels and of BLAS (LU factor/solve)."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

__all__ = ["set_solver_threads", "solver_threads"]


def set_solver_threads(n: int) -> None:
    """Use ``n`` threads in numba's parallel kernels and in BLAS, process-wide.

    Both pools busy-wait between parallel regions; with 2 cores shared by several twin
    processes, one thread each is faster and much steadier (see ``hydro.yaml``; measured
    on the loaded 2-core machine: a 161-step validation run took 8.3 s with numba's 2
    threads and 1.7 s with 1).
    """
    import numba
    from threadpoolctl import threadpool_limits

    numba.set_num_threads(min(int(n), numba.config.NUMBA_NUM_THREADS))
    threadpool_limits(limits=int(n), user_api="blas")


@contextlib.contextmanager
def solver_threads(n: int) -> Iterator[None]:
    """Run a block with ``n`` numba threads (this thread) and ``n`` BLAS threads."""
    import numba
    from threadpoolctl import threadpool_limits

    before = numba.get_num_threads()
    numba.set_num_threads(min(int(n), numba.config.NUMBA_NUM_THREADS))
    try:
        with threadpool_limits(limits=int(n), user_api="blas"):
            yield
    finally:
        numba.set_num_threads(before)
