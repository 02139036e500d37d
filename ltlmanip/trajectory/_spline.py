"""A C² spline through waypoints: the geometric path of a part that is re-checked in full.

A grasp's approach is a Cartesian line whose IK waypoints bend smoothly in
joint space; a spline through them (parameter: cumulative joint-space
length, zero path speed at both ends) follows that bend, where blending each
short edge's corner would make the timing chatter. Nothing of it is on the
validated polyline, so every sample of it is checked.
"""

from __future__ import annotations

import numpy as np


class SplinePath:
    """Clamped cubic spline through ``waypoints`` (shape (m >= 2, n_joints))."""

    def __init__(self, waypoints: np.ndarray):
        self.waypoints = np.asarray(waypoints, dtype=float)
        steps = np.linalg.norm(np.diff(self.waypoints, axis=0), axis=1)
        self.knots = np.concatenate([[0.0], np.cumsum(steps)])
        self.slopes = _clamped_slopes(self.knots, self.waypoints)
        """d/ds at each waypoint (zero at both ends). Shape: (m, n_joints)."""
        self.elements = ()
        """No straight stretches on the validated polyline."""

    @property
    def length(self) -> float:
        return float(self.knots[-1])

    def __call__(self, s, order: int = 0) -> np.ndarray:
        """Positions (order 0) or derivatives d/ds (1, 2, 3) at ``s``. Shape: (len(s), n)."""
        s = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, self.length)
        K, W, M = self.knots, self.waypoints, self.slopes
        i = np.clip(np.searchsorted(K, s, side="right") - 1, 0, len(K) - 2)
        h = (K[i + 1] - K[i])[:, None]
        u = ((s - K[i])[:, None]) / h
        p0, p1, m0, m1 = W[i], W[i + 1], M[i] * h, M[i + 1] * h
        # cubic Hermite in u: p0 + m0 u + c2 u² + c3 u³
        c2 = 3 * (p1 - p0) - 2 * m0 - m1
        c3 = 2 * (p0 - p1) + m0 + m1
        if order == 0:
            return p0 + u * (m0 + u * (c2 + u * c3))
        if order == 1:
            return (m0 + u * (2 * c2 + 3 * u * c3)) / h
        if order == 2:
            return (2 * c2 + 6 * u * c3) / h**2
        assert order == 3, "derivatives up to the third"
        return 6 * c3 / h**3 + 0 * u

    def stops(self) -> list[int]:
        return []

    def corner_near(self, s: float) -> int | None:
        """The interior waypoint nearest to path parameter ``s`` (None for a straight piece)."""
        if len(self.waypoints) <= 2:
            return None
        return int(np.clip(np.argmin(np.abs(self.knots - s)), 1, len(self.waypoints) - 2))


def _clamped_slopes(knots: np.ndarray, W: np.ndarray) -> np.ndarray:
    """Slopes of the C² cubic spline through ``W`` at ``knots`` with zero slope at both
    ends (``scipy.interpolate.CubicSpline(..., bc_type="clamped")``, whose import is slow:
    docs/benchmarks.md): a tridiagonal system for the interior slopes."""
    m = len(W)
    M = np.zeros_like(W)
    if m <= 2:
        return M
    h = np.diff(knots)
    delta = np.diff(W, axis=0) / h[:, None]
    hl, hr = h[:-1], h[1:]
    # continuity of the second derivative at each interior knot k:
    # m_{k-1}/hl + 2 (1/hl + 1/hr) m_k + m_{k+1}/hr = 3 (delta_{k-1}/hl + delta_k/hr)
    A = np.zeros((m - 2, m - 2))
    k = np.arange(m - 2)
    A[k, k] = 2 * (1 / hl + 1 / hr)
    A[k[1:], k[1:] - 1] = 1 / hl[1:]
    A[k[:-1], k[:-1] + 1] = 1 / hr[:-1]
    M[1:-1] = np.linalg.solve(A, 3 * (delta[:-1] / hl[:, None] + delta[1:] / hr[:, None]))
    return M
