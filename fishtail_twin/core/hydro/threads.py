"""Thread counts of the panel solver's numba kernels and of BLAS (LU factor/solve)."""

from __future__ import annotations

__all__ = ["set_solver_threads"]


def set_solver_threads(n: int) -> None:
    """Use ``n`` threads in numba's parallel kernels and in BLAS, process-wide.

    Both pools busy-wait between parallel regions; with 2 cores shared by several twin
    processes, one thread each is faster and much steadier (see ``hydro.yaml``).
    """
    import numba
    from threadpoolctl import threadpool_limits

    numba.set_num_threads(min(int(n), numba.config.NUMBA_NUM_THREADS))
    threadpool_limits(limits=int(n), user_api="blas")
