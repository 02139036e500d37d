"""Time-optimal parameterisation of a path under joint velocity and acceleration limits.

TOPP-RA (Pham and Pham, "A New Approach to Time-Optimal Path Parameterization
Based on Reachability Analysis", 2018), as toppra computes it with its
``JointVelocityConstraint``, ``JointAccelerationConstraint`` (interpolation
discretisation) and ``ParametrizeConstAccel``, for the one case ltlmanip uses:
from rest to rest, box limits. Numpy and one compiled banded solve
(:mod:`ltlmanip.trajectory._band`), no scipy: importing toppra imports
``scipy.interpolate`` (and ``scipy.optimize``), and ``scipy.linalg`` alone takes
about 0.2 s, most of a short plan's timing (docs/benchmarks.md);
``tests/test_trajectory_reach.py`` holds toppra's and ours equal.

Per stage ``i`` (grid point ``s_i``, step ``Δ_i``) the variables are ``x = ṡ²`` at
``s_i`` and ``y = ṡ²`` at ``s_{i+1}`` (toppra's ``u = (y - x) / 2Δ``). Each joint's
acceleration bound at ``s_i`` and at ``s_{i+1}`` is a two-sided linear constraint
in ``(x, y)``; the joint velocity bounds cap ``x``. The backward pass finds each
stage's largest controllable ``x``: eliminating ``y`` (Fourier-Motzkin; the
projection of a 2-D polygon is exact) leaves upper bounds on ``x``, all but those
through the next stage's bound computed for every stage at once. The forward pass
takes, stage by stage, the largest ``y`` that stays controllable. A quintic spline
in time (:func:`rest_quintic`) gives the velocities and accelerations at the
points.
"""

from __future__ import annotations

import math

import numpy as np

from ltlmanip._compiled import import_compiled
from ltlmanip.errors import TimingError
from ltlmanip.trajectory._blend import BlendedPath
from ltlmanip.trajectory._limits import Limits
from ltlmanip.trajectory._quintic import Points
from ltlmanip.trajectory._spline import SplinePath

GRID_STEP = 0.01
"""Path parameter (joint-space length, rad) between TOPP-RA grid points."""
STRAIGHT_STEP = 0.05
"""Grid step on straight stretches away from the ends of a piece."""
EASE_STEP = 0.02
"""Grid step on the straight stretches where a piece starts and stops."""
GRID_POINTS = 40
"""Least TOPP-RA grid points per piece."""
MAX_PATH_SPEED = 1e8
"""Largest path speed ṡ a velocity bound allows (toppra's ``JVEL_MAXSD``)."""
TINY = 1e-8
"""toppra's margin (``TINY``) below the largest reachable ``ṡ²`` in the forward pass."""
MAX_TRIES = 10
"""Times the forward pass lowers ``ṡ²`` at a stage it finds numerically infeasible."""


def grid(path: BlendedPath | SplinePath) -> np.ndarray:
    """TOPP-RA grid: :data:`GRID_STEP` on blends, coarser on straight stretches (the
    optimal profile there is a constant-acceleration ramp or a cruise)."""
    if not path.elements:  # a spline: uniform
        n = max(GRID_POINTS, math.ceil(path.length / GRID_STEP))
        return np.linspace(0.0, path.length, n + 1)
    parts = []
    for e in path.elements:
        straight = len(e.control) == 2
        step = GRID_STEP if not straight else EASE_STEP if e.ease else STRAIGHT_STEP
        n = max(2, math.ceil(e.length / step))
        parts.append(np.linspace(e.start, e.start + e.length, n + 1))
    out = np.unique(np.concatenate(parts))
    if len(out) < GRID_POINTS:
        out = np.unique(np.concatenate([out, np.linspace(0.0, path.length, GRID_POINTS)]))
    return out


class TimeOptimal:
    """TOPP-RA under one set of limits, from rest to rest (a :data:`TopP`)."""

    def __init__(self, limits: Limits):
        self.limits = limits
        self.velocity = np.asarray(limits.velocity, dtype=float)
        self.acceleration = np.asarray(limits.acceleration, dtype=float)

    def __call__(self, path: BlendedPath | SplinePath, limits: Limits) -> tuple[Points, np.ndarray]:
        """Time one rest-to-rest piece along ``path``: the points and the path parameter
        at each point (zero velocity and acceleration at both ends)."""
        assert limits == self.limits
        s = grid(path)
        x = path_speeds(s, path(s, 1), path(s, 2), self.velocity, self.acceleration)
        if x is None:
            raise TimingError(
                f"TOPP-RA found no parameterisation of a {len(path.waypoints)}-waypoint path "
                f"({path.length:.3f} rad long) under the velocity and acceleration limits"
            )
        sd = np.sqrt(x)
        t = np.concatenate([[0.0], np.cumsum(2 * np.diff(s) / (sd[:-1] + sd[1:]))])
        keep = np.concatenate([[True], np.diff(t) > 1e-9])
        t, s = t[keep], s[keep]
        q = path(s)
        q[0], q[-1] = path.waypoints[0], path.waypoints[-1]
        v, a = rest_quintic(t, q)
        return Points(t, q, v, a), s


def path_speeds(
    s: np.ndarray, dq: np.ndarray, ddq: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray
) -> np.ndarray | None:
    """ṡ² at each grid point ``s`` (shape (N+1,)) of the time-optimal motion from rest to
    rest, for a path with derivatives ``dq``, ``ddq`` (shape (N+1, n)) there; None if the
    forward pass fails (toppra's failure)."""
    n_stages = len(s) - 1
    two_d = 2 * np.diff(s)[:, None]
    with np.errstate(divide="ignore"):
        cap = np.minimum(MAX_PATH_SPEED, np.min(velocity / np.abs(dq), axis=1)) ** 2
    # rows: acceleration at s_i and at s_{i+1}, coefficients (e, f) of x and y times 2Δ
    alpha = np.concatenate([dq[:-1], dq[1:] + two_d * ddq[1:]], axis=1)
    beta = np.concatenate([ddq[:-1], ddq[1:]], axis=1)
    e = two_d * beta - alpha
    f = alpha
    g = two_d * np.concatenate([acceleration, acceleration])[None, :]
    sign = np.where(f < 0, -1.0, 1.0)
    E, F = sign * e, np.abs(f)  # |E x + F y| <= g, with F >= 0
    # upper bounds on x that do not involve the next stage's: pairs of rows, rows with y = 0
    pair_e = E[:, :, None] * F[:, None, :] - E[:, None, :] * F[:, :, None]
    pair_g = g[:, :, None] * F[:, None, :] + g[:, None, :] * F[:, :, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        fixed = np.where(pair_e > 0, pair_g / pair_e, np.inf).min(axis=(1, 2))
        fixed = np.minimum(fixed, np.where(E > 0, g / E, np.inf).min(axis=1))
        fixed = np.minimum(fixed, cap[:-1])
        # y <= H with a row's lower side: x <= (H F + g) / -E where E < 0
        down = E < 0
        slope, offset = F / np.where(down, -E, 1.0), g / np.where(down, -E, 1.0)
    x_only = F <= 0
    # only the lines that can bind: a line through the next stage's bound starts at its
    # offset and rises, so one whose offset is no lower than the fixed bound never does
    # nor one above another binding line over all of h in [0, cap_{i+1}] (linear: at both ends)
    binds = down & (offset < fixed[:, None])
    binds = _envelope(offset, slope * cap[1:, None] + offset, binds)
    st, lines = _grouped(binds, slope, offset)
    reach = np.zeros(n_stages + 1)  # the controllable sets are [0, reach]: rest is always
    fixed_l = fixed.tolist()
    h = 0.0
    for i in range(n_stages - 1, -1, -1):
        m = fixed_l[i]
        for j in range(st[i], st[i + 1]):
            a, b = lines[j]
            v = a * h + b
            if v < m:
                m = v
        h = m if m > 0.0 else 0.0
        reach[i] = h
    # the forward pass: |E x + F y| <= g bounds y to [(-g - E x) / F, (g - E x) / F], F > 0;
    # a row with F = 0 bounds x alone (|E| x <= g). With x in [0, reach_i], only the rows
    # whose bound can cross [0, reach_{i+1}] there can bind.
    with np.errstate(divide="ignore", invalid="ignore"):
        safe = np.where(x_only, 1.0, F)
        top, lean = g / safe, E / safe
        x_cap = np.where(x_only, g / np.abs(E), np.inf).min(axis=1).tolist()
    far = lean * reach[:-1, None]  # lean x at x = reach_i (0 at x = 0)
    upper = ~x_only & (np.minimum(top, top - far) < reach[1:, None])
    upper = _envelope(top, top - far, upper)
    lower = ~x_only & (np.maximum(-top, -top - far) > 0.0)
    lower = _envelope(top, top + far, lower)  # the upper envelope of the lower bounds
    su, tops = _grouped(upper, top, lean)
    sl, bottoms = _grouped(lower, -top, lean)
    x = np.zeros(n_stages + 1)
    reach_l = reach.tolist()
    xi, tries, i = 0.0, 0, 0
    while i < n_stages:
        hi, lo = reach_l[i + 1], 0.0
        for j in range(su[i], su[i + 1]):
            c, k = tops[j]
            v = c - k * xi
            if v < hi:
                hi = v
        for j in range(sl[i], sl[i + 1]):
            c, k = bottoms[j]
            v = c - k * xi
            if v > lo:
                lo = v
        if hi < lo or xi > x_cap[i]:  # just infeasible by rounding: lower ṡ² a little (toppra)
            if tries >= MAX_TRIES:
                return None
            xi = max(xi - TINY, 0.999 * xi)
            x[i] = xi
            tries += 1
            continue
        tries = 0
        y = max(hi - TINY, 0.9999 * hi)
        xi = min(reach_l[i + 1], max(0.0, y))
        x[i + 1] = xi
        i += 1
    return x


def _envelope(start: np.ndarray, end: np.ndarray, keep: np.ndarray) -> np.ndarray:
    """Of the kept lines (values at an interval's ``start`` and ``end``, shape (N, m) for N
    intervals), those no other kept line is below at both ends (below everywhere between,
    as both are straight; of equal lines the first): the only ones a minimum can take."""
    m = keep.shape[1]
    a = np.where(keep, start, np.inf)
    b = np.where(keep, end, np.inf)
    at_most = (a[:, :, None] <= a[:, None, :]) & (b[:, :, None] <= b[:, None, :])
    below = (a[:, :, None] < a[:, None, :]) | (b[:, :, None] < b[:, None, :])
    first = np.arange(m)[:, None] < np.arange(m)[None, :]
    beaten = (at_most & (below | first) & keep[:, :, None]).any(axis=1)
    return keep & ~beaten


def _grouped(keep: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[list, list]:
    """The kept entries of ``a`` and ``b`` (shape (N, m)) as (a, b) pairs, stage by stage:
    stage ``i``'s are ``pairs[starts[i]:starts[i + 1]]``."""
    stage, _ = np.nonzero(keep)
    starts = np.searchsorted(stage, np.arange(len(keep) + 1)).tolist()
    return starts, list(zip(a[keep].tolist(), b[keep].tolist(), strict=True))


def rest_quintic(t: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Velocities and accelerations at times ``t`` of the C⁴ quintic spline through ``q``
    (shape (N, n)) at rest at both ends (zero velocity and acceleration): the quintic
    between two points is the one :class:`Points` executes, so the spline's jerk and
    snap are continuous at every interior point (``scipy.interpolate.make_interp_spline``
    with ``k=5`` and these end conditions gives the same spline)."""
    N, n = q.shape
    if N <= 2:
        return np.zeros_like(q), np.zeros_like(q)

    h = np.diff(t)
    d = np.diff(q, axis=0)
    hl, hr = h[:-1], h[1:]  # the intervals left and right of interior points 1..N-2
    dl, dr = d[:-1], d[1:]
    # unknowns z[2k] = v_k, z[2k+1] = a_k; rows 2k, 2k+1 (interior k): jerk, snap continuous
    m = 2 * N
    band = np.zeros((m, 10))  # 3 sub- and 3 super-diagonals, by rows (trajectory/_band.py)
    rhs = np.zeros((m, n))

    def put(rows: np.ndarray, cols: np.ndarray, values: np.ndarray) -> None:
        band[rows, cols - rows + 3] = values

    k = np.arange(1, N - 1)
    r = 2 * k
    # jerk: 60 dL/hL³ - 24 v_{k-1}/hL² - 36 v_k/hL² - 3 a_{k-1}/hL + 9 a_k/hL
    #     = 60 dR/hR³ - 36 v_k/hR² - 24 v_{k+1}/hR² - 9 a_k/hR + 3 a_{k+1}/hR
    # (times hL hR / 3 to keep the rows of comparable size)
    s = hl * hr / 3
    put(r, r - 2, -24 / hl**2 * s)
    put(r, r - 1, -3 / hl * s)
    put(r, r, (-36 / hl**2 + 36 / hr**2) * s)
    put(r, r + 1, (9 / hl + 9 / hr) * s)
    put(r, r + 2, 24 / hr**2 * s)
    put(r, r + 3, -3 / hr * s)
    rhs[r] = (60 * dr / hr[:, None] ** 3 - 60 * dl / hl[:, None] ** 3) * s[:, None]
    # snap: 360 dL/hL⁴ - 168 v_{k-1}/hL³ - 192 v_k/hL³ - 24 a_{k-1}/hL² + 36 a_k/hL²
    #     = -360 dR/hR⁴ + 192 v_k/hR³ + 168 v_{k+1}/hR³ + 36 a_k/hR² - 24 a_{k+1}/hR²
    s = (hl * hr) ** 1.5 / 12
    put(r + 1, r - 2, -168 / hl**3 * s)
    put(r + 1, r - 1, -24 / hl**2 * s)
    put(r + 1, r, (-192 / hl**3 - 192 / hr**3) * s)
    put(r + 1, r + 1, (36 / hl**2 - 36 / hr**2) * s)
    put(r + 1, r + 2, -168 / hr**3 * s)
    put(r + 1, r + 3, 24 / hr**2 * s)
    rhs[r + 1] = (-360 * dr / hr[:, None] ** 4 - 360 * dl / hl[:, None] ** 4) * s[:, None]
    ends = np.array([0, 1, m - 2, m - 1])  # at rest: v = a = 0
    put(ends, ends, np.ones(4))
    if not import_compiled("ltlmanip.trajectory._band").solve(band, rhs, 3, 3):
        raise TimingError(f"the spline through {N} points is singular: two share a time")
    return rhs[0::2], rhs[1::2]
