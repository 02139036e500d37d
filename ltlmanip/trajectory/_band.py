"""A compiled banded solver (numba, cached on disk): Gaussian elimination with partial
pivoting, as LAPACK's ``gbsv`` (``scipy.linalg.solve_banded``) does it.

:func:`ltlmanip.trajectory._reach.rest_quintic` solves one banded system per timed path.
scipy's solver would cost a ``plan`` process the import of all of ``scipy.linalg``
(about 0.2 s here; docs/benchmarks.md); this kernel loads in milliseconds. Imported
through :func:`ltlmanip._compiled.import_compiled`.

The matrix is stored by rows, each with room for the fill-in that pivoting makes:
``W[r, c - r + l]`` holds ``a[r, c]`` for ``c`` from ``r - l`` to ``r + l + u``
(``l`` sub- and ``u`` super-diagonals; shape ``(m, 2 l + u + 1)``).
"""

from __future__ import annotations

from ltlmanip._numba import kernel as _kernel


@_kernel
def solve(W, B, lower, upper):
    """Solve ``a z = B`` in place: ``W`` (see the module) is overwritten by the
    factorisation and ``B`` (shape (m, k)) by ``z``. Returns False if ``a`` is singular."""
    m, k = B.shape
    width = lower + upper  # columns right of the diagonal a row can hold after pivoting
    for c in range(m):
        last = min(c + lower, m - 1)
        p, best = c, abs(W[c, lower])
        for r in range(c + 1, last + 1):
            v = abs(W[r, c - r + lower])
            if v > best:
                p, best = r, v
        if best == 0.0:
            return False
        end = min(c + width, m - 1)
        if p != c:  # rows c and p: columns c..end (both rows are zero left of c)
            for j in range(c, end + 1):
                t = W[c, j - c + lower]
                W[c, j - c + lower] = W[p, j - p + lower]
                W[p, j - p + lower] = t
            for j in range(k):
                t = B[c, j]
                B[c, j] = B[p, j]
                B[p, j] = t
        d = W[c, lower]
        for r in range(c + 1, last + 1):
            f = W[r, c - r + lower] / d
            if f != 0.0:
                W[r, c - r + lower] = 0.0
                for j in range(c + 1, end + 1):
                    W[r, j - r + lower] -= f * W[c, j - c + lower]
                for j in range(k):
                    B[r, j] -= f * B[c, j]
    for c in range(m - 1, -1, -1):
        end = min(c + width, m - 1)
        d = W[c, lower]
        for j in range(k):
            s = B[c, j]
            for i in range(c + 1, end + 1):
                s -= W[c, i - c + lower] * B[i, j]
            B[c, j] = s / d
    return True
