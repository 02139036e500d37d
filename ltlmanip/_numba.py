"""The options every ltlmanip kernel is compiled with, and the two decorators that apply
them (``robot/_kernels.py``, ``collision/_sphere_kernel.py``).

Imported only by the kernels' modules, which import numba anyway.
"""

from __future__ import annotations

from typing import Any

import numba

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
