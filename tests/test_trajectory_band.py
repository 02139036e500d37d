"""ltlmanip/trajectory/_band.py: the compiled banded solve equals LAPACK's (scipy's
``solve_banded``) and a dense solve, pivoting included."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import solve_banded

from ltlmanip._compiled import import_compiled

band = import_compiled("ltlmanip.trajectory._band")


def _system(rng, m: int, lower: int, upper: int, dominant: bool) -> np.ndarray:
    """A dense (m, m) matrix with ``lower`` sub- and ``upper`` super-diagonals; unless
    ``dominant``, plain normal entries, so that elimination pivots."""
    a = rng.normal(size=(m, m))
    i, j = np.indices((m, m))
    a[(j < i - lower) | (j > i + upper)] = 0.0
    if dominant:
        a[i == j] += 2 * (lower + upper + 1)
    return a


def _rows(a: np.ndarray, lower: int, upper: int) -> np.ndarray:
    m = len(a)
    W = np.zeros((m, 2 * lower + upper + 1))
    for r in range(m):
        for c in range(max(0, r - lower), min(m, r + upper + 1)):
            W[r, c - r + lower] = a[r, c]
    return W


def _lapack_band(a: np.ndarray, lower: int, upper: int) -> np.ndarray:
    m = len(a)
    ab = np.zeros((lower + upper + 1, m))
    for r in range(m):
        for c in range(max(0, r - lower), min(m, r + upper + 1)):
            ab[upper + r - c, c] = a[r, c]
    return ab


@pytest.mark.parametrize("lower,upper", [(3, 3), (1, 1), (2, 0), (0, 2), (1, 4)])
@pytest.mark.parametrize("dominant", [True, False])
def test_the_solve_equals_lapacks_and_a_dense_one(lower, upper, dominant):
    rng = np.random.default_rng(lower * 10 + upper + dominant)
    tried = 0
    for m in (1, 2, 5, 9, 40, 301, 12, 25, 60):
        a = _system(rng, m, lower, upper, dominant)
        if np.linalg.cond(a) > 1e10:  # random triangular bands can be all but singular
            continue
        tried += 1
        b = rng.normal(size=(m, 7))
        W, z = _rows(a, lower, upper), b.copy()
        assert band.solve(W, z, lower, upper)
        want = solve_banded((lower, upper), _lapack_band(a, lower, upper), b)
        # both are backward stable: they agree to the condition number's share of eps
        tol = 1e-14 * np.linalg.cond(a) * m * (1 + np.abs(want).max())
        assert np.abs(z - want).max() <= tol
        assert np.allclose(a @ z, b, rtol=0, atol=1e-12 * np.linalg.cond(a) * m)
    assert tried >= 4


def test_a_singular_system_is_reported_not_solved():
    a = np.diag([1.0, 0.0, 2.0])
    assert not band.solve(_rows(a, 1, 1), np.ones((3, 1)), 1, 1)
