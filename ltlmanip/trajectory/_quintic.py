"""Trajectory points and the quintic polynomials between them (pure numpy).

A trajectory is a sequence of points (time, position, velocity, acceleration);
between two points the motion is the one quintic matching both points'
position, velocity and acceleration, as ROS's ``joint_trajectory_controller``
executes it. :func:`dense` samples that motion finely enough for collision
checking and for the velocity and acceleration bounds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

DENSE_STEP = 0.002
"""Max joint step (rad or m) between consecutive dense samples (the collision checker's)."""
RATE_SUBSAMPLES = 4
"""Samples per point interval at least when checking the velocity/acceleration bounds."""


@dataclass(frozen=True)
class Points:
    """Trajectory points as arrays."""

    t: np.ndarray
    """Seconds, increasing. Shape: (n,)."""
    q: np.ndarray
    """Positions (rad or m). Shape: (n, n_joints)."""
    v: np.ndarray
    """Velocities. Shape: (n, n_joints)."""
    a: np.ndarray
    """Accelerations. Shape: (n, n_joints)."""

    @classmethod
    def of(cls, t, q, v, a) -> Points:
        q = np.atleast_2d(np.asarray(q, dtype=float))
        return cls(
            np.asarray(t, dtype=float).reshape(-1),
            q,
            np.asarray(v, dtype=float).reshape(q.shape),
            np.asarray(a, dtype=float).reshape(q.shape),
        )

    def __len__(self) -> int:
        return len(self.t)

    def scaled_in_time(self, k: float) -> Points:
        """The same path k times slower (velocities / k, accelerations / k²)."""
        return Points(self.t * k, self.q, self.v / k, self.a / (k * k))


def _coefficients(p: Points) -> tuple[np.ndarray, np.ndarray]:
    """Quintic coefficients of each interval in τ ∈ [0, 1]: shape (n-1, 6, n_joints); and h."""
    h = np.diff(p.t)[:, None]
    q0, q1, v0, v1 = p.q[:-1], p.q[1:], p.v[:-1] * h, p.v[1:] * h
    a0, a1 = p.a[:-1] * h * h, p.a[1:] * h * h
    d = q1 - q0
    c3 = 10 * d - 6 * v0 - 4 * v1 - (3 * a0 - a1) / 2
    c4 = -15 * d + 8 * v0 + 7 * v1 + (3 * a0 - 2 * a1) / 2
    c5 = 6 * d - 3 * (v0 + v1) - (a0 - a1) / 2
    return np.stack([q0, v0, a0 / 2, c3, c4, c5], axis=1), h[:, 0]


def evaluate(p: Points, interval: np.ndarray, tau: np.ndarray) -> Points:
    """The motion at fraction ``tau`` of point intervals ``interval`` (both shape (m,))."""
    C, h = _coefficients(p)
    return _points(p, C, h, interval, tau)


def _positions(C: np.ndarray, interval: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Positions at ``tau`` of ``interval`` from the coefficients ``C``. Shape: (m, n_joints)."""
    c, T = C[interval], tau[:, None]
    return c[:, 0] + T * (c[:, 1] + T * (c[:, 2] + T * (c[:, 3] + T * (c[:, 4] + T * c[:, 5]))))


def _points(p: Points, C: np.ndarray, h: np.ndarray, interval: np.ndarray, tau, q=None) -> Points:
    """:func:`evaluate` with the coefficients ``C`` and interval lengths ``h`` computed (and
    the positions ``q``, if given)."""
    c, hh, T = C[interval], h[interval][:, None], tau[:, None]
    q = _positions(C, interval, tau) if q is None else q
    v = c[:, 1] + T * (2 * c[:, 2] + T * (3 * c[:, 3] + T * (4 * c[:, 4] + T * 5 * c[:, 5])))
    a = 2 * c[:, 2] + T * (6 * c[:, 3] + T * (12 * c[:, 4] + T * 20 * c[:, 5]))
    t = p.t[interval] + tau * h[interval]
    return Points(t, q, v / hh, a / (hh * hh))


def at_times(p: Points, times) -> np.ndarray:
    """Positions of the motion at ``times`` (seconds, any order, shape (m,)): at rest at the
    first point before it and at the last point after it. Shape: (m, n_joints)."""
    t = np.asarray(times, dtype=float).reshape(-1)
    if len(p) < 2:
        return np.repeat(p.q[:1], len(t), axis=0)
    clipped = np.clip(t, p.t[0], p.t[-1])
    interval = np.clip(np.searchsorted(p.t, clipped, side="right") - 1, 0, len(p) - 2)
    h = p.t[interval + 1] - p.t[interval]
    tau = np.clip((clipped - p.t[interval]) / h, 0.0, 1.0)
    return _positions(_coefficients(p)[0], interval, tau)


def dense(p: Points, step: float = DENSE_STEP, *, per_interval: int = 1) -> Points:
    """Samples of the motion, every point included, no joint moving more than ``step``
    between consecutive samples and at least ``per_interval`` per point interval
    (:data:`RATE_SUBSAMPLES` for the velocity and acceleration bounds).

    The sample counts are refined on positions alone; velocities and accelerations are
    computed once, at the samples kept.
    """
    if len(p) < 2:
        return p
    C, h = _coefficients(p)
    interval, tau, q = _grid(p, C, step, per_interval)
    s = _points(p, C, h, interval, tau, q[:-1])
    return Points(
        np.append(s.t, p.t[-1]),
        q,
        np.vstack([s.v, p.v[-1:]]),
        np.vstack([s.a, p.a[-1:]]),
    )


def dense_path(p: Points, step: float = DENSE_STEP) -> tuple[np.ndarray, np.ndarray]:
    """The times (shape (m,)) and positions (shape (m, n_joints)) of ``dense(p, step)``'s
    samples, without their velocities and accelerations: what a collision or joint-limit
    check reads."""
    if len(p) < 2:
        return p.t, p.q
    C, h = _coefficients(p)
    interval, tau, q = _grid(p, C, step, 1)
    return np.append(p.t[interval] + tau * h[interval], p.t[-1]), q


def _grid(
    p: Points, C: np.ndarray, step: float, per_interval: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`dense`'s samples: the interval and fraction of each but the last point, and
    the positions of all (the last point's included), the counts per interval refined
    until no joint moves more than ``step``."""
    span = np.max(np.abs(np.diff(p.q, axis=0)), axis=1)
    counts = np.maximum(per_interval, np.ceil(span / step)).astype(int)
    while True:
        interval = np.repeat(np.arange(len(counts)), counts)
        starts = np.cumsum(counts) - counts
        k = np.arange(int(counts.sum())) - np.repeat(starts, counts)
        tau = k / np.repeat(counts, counts)
        samples = _positions(C, interval, tau)
        q = np.vstack([samples, p.q[-1:]])
        jumps = np.max(np.abs(np.diff(q, axis=0)), axis=1)
        over = np.zeros(len(counts), dtype=bool)
        np.logical_or.at(over, interval, jumps > step * (1 + 1e-9))
        if not over.any():
            return interval, tau, q
        counts[over] = [
            max(2 * c, math.ceil(c * m / step))
            for c, m in zip(counts[over], _max_per_interval(jumps, interval)[over], strict=True)
        ]


def _max_per_interval(jumps: np.ndarray, interval: np.ndarray) -> np.ndarray:
    out = np.zeros(int(interval.max()) + 1)
    np.maximum.at(out, interval, jumps)
    return out
