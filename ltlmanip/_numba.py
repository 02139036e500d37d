"""The options every ltlmanip kernel is compiled with, and the two decorators that apply
them (``robot/_kernels.py``, ``collision/_sphere_kernel.py``, ``trajectory/_band.py``).

Imported only by the kernels' modules, which import numba anyway. Importing it starts
numba's CPU target without its BLAS probe (:func:`_start_cpu_target`).
"""

from __future__ import annotations

from typing import Any

import numba


def _start_cpu_target() -> None:
    """Start numba's CPU target now, telling its BLAS probe that there is no BLAS.

    The first kernel a process loads starts numba's CPU target, which imports
    ``numba.np.arraymath``; that module asks ``numba.np.linalg.ensure_blas`` whether
    ``np.dot`` may call BLAS, and the probe imports all of ``scipy.linalg`` (about 0.2 s
    of every ``plan`` process here; docs/benchmarks.md). No ltlmanip kernel calls BLAS.
    The probe gets its answer back once the target has started, so anyone's later kernel
    that calls ``np.dot`` still finds scipy's BLAS; only ``np.convolve`` and
    ``np.correlate`` then use numba's own inner product. Where the target had already
    started, this does nothing.
    """
    from numba.core.registry import cpu_target
    from numba.np import linalg

    probe = linalg.ensure_blas

    def no_blas() -> None:
        raise ImportError("ltlmanip's kernels call no BLAS")

    linalg.ensure_blas = no_blas
    try:
        cpu_target.target_context.refresh()
    finally:
        linalg.ensure_blas = probe


_start_cpu_target()

OPTIONS: dict[str, Any] = {
    "cache": True,
    "nogil": True,
    "error_model": "numpy",
    "no_cfunc_wrapper": True,
}
"""Every kernel's: cached on disk; no ZeroDivisionError paths (no divisor in a kernel is
ever zero); no C callback wrapper, which nothing uses (a dict: numba's type stubs do not
know the wrapper options)."""

kernel = numba.njit(**OPTIONS)
"""An entry point: a kernel Python calls."""

inner = numba.njit(**{**OPTIONS, "no_cpython_wrapper": True})
"""A kernel only kernels call: without the wrappers a call from Python (or C) needs,
which would be compiled for nothing (boxing a tuple of arrays is much code)."""
