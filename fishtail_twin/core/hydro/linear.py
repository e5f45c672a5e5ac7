"""The dense linear solves of the panel method: LU factors and solves on one BLAS thread.

The Kutta-augmented influence matrix of a step (N ~ 250-1000 unknowns) is factored once
(LAPACK dgetrf) and solved for the strengths and for the added-mass right-hand sides
(dgetrs): the same LAPACK calls as ``scipy.linalg.lu_factor`` / ``lu_solve``, without
their per-call wrappers and checks (about 0.1 ms each at this size).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg.lapack import dgetrf, dgetrs

from fishtail_twin.core.hydro.threads import one_blas_thread
from fishtail_twin.errors import HydroError

__all__ = ["lu_factor", "lu_solve"]

# BLAS runs single-threaded for our small dense solves (N ~ 300-1000): measured here,
# OpenBLAS's 2 threads on a loaded 2-core machine took 1-350 ms for one N = 300 LU
# factorization, 1 thread 0.9-26 ms (:func:`.threads.one_blas_thread`).


def lu_factor(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """LU factors of the square matrix a (LAPACK dgetrf, as ``scipy.linalg.lu_factor``
    without its per-call checks), one BLAS thread."""
    with one_blas_thread():
        lu, piv, info = dgetrf(a)
    if info < 0:  # info > 0 (an exactly singular U) gives non-finite strengths, caught later
        raise HydroError(f"LU factorization: illegal argument {-info}")
    return lu, piv


def lu_solve(lu: tuple[np.ndarray, np.ndarray], b: np.ndarray) -> np.ndarray:
    """Solve A x = b, b (N,) or (N, k), from :func:`lu_factor` (LAPACK dgetrs)."""
    with one_blas_thread():
        x, info = dgetrs(lu[0], lu[1], b)
    if info < 0:
        raise HydroError(f"LU solve: illegal argument {-info}")
    return x
