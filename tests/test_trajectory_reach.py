"""TOPP-RA in numpy: the same parameterisation as toppra's, within the limits, no scipy."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from _timed import LIMITS

from ltlmanip.trajectory._blend import BlendedPath
from ltlmanip.trajectory._reach import TimeOptimal, grid, path_speeds, rest_quintic
from ltlmanip.trajectory._spline import SplinePath

RNG = np.random.default_rng(11)
HOME = np.array([0.0, 0.3, 0.0, -1.5, 0.0, 1.5, 0.0])


def _waypoints(n: int, scale: float = 0.3) -> np.ndarray:
    W = HOME + np.cumsum(RNG.normal(scale=scale, size=(n, 7)), axis=0)
    return np.clip(W, np.asarray(LIMITS.lower) + 0.1, np.asarray(LIMITS.upper) - 0.1)


def _paths():
    for n in (2, 3, 5, 8):
        yield BlendedPath.build(_waypoints(n))
    yield SplinePath(_waypoints(6, scale=0.05))
    yield SplinePath(_waypoints(3, scale=0.2))


@pytest.mark.parametrize("path", list(_paths()), ids=lambda p: f"{type(p).__name__}")
def test_the_parameterisation_is_toppras(path):
    """Same grid, same algorithm: toppra's times and points, to rounding."""
    from _toppra_reference import ToppRA

    ours, s = TimeOptimal(LIMITS)(path, LIMITS)
    ref, s_ref = ToppRA(LIMITS)(path, LIMITS)
    assert len(ours) == len(ref) and np.allclose(s, s_ref, atol=1e-12)
    assert np.allclose(ours.t, ref.t, rtol=1e-6, atol=1e-9)
    assert abs(ours.t[-1] / ref.t[-1] - 1) < 1e-6
    assert np.allclose(ours.q, ref.q, atol=1e-9)
    assert np.allclose(ours.v, ref.v, atol=1e-5) and np.allclose(ours.a, ref.a, atol=1e-3)


def test_the_path_speeds_keep_every_limit_and_are_at_rest_at_both_ends():
    path = BlendedPath.build(_waypoints(6))
    s = grid(path)
    dq, ddq = path(s, 1), path(s, 2)
    vel, acc = np.asarray(LIMITS.velocity), np.asarray(LIMITS.acceleration)
    x = path_speeds(s, dq, ddq, vel, acc)
    assert x is not None and x[0] == 0 and x[-1] == 0 and np.all(x >= 0)
    assert np.all(np.abs(dq) * np.sqrt(x)[:, None] <= vel * (1 + 1e-9))
    u = np.diff(x) / (2 * np.diff(s))  # constant path acceleration on each stage
    for q1, q2, xs in ((dq[:-1], ddq[:-1], x[:-1]), (dq[1:], ddq[1:], x[1:])):
        assert np.all(np.abs(q1 * u[:, None] + q2 * xs[:, None]) <= acc * (1 + 1e-6) + 1e-9)
    # time-optimal: somewhere a limit is active (not a slow but valid profile)
    assert (
        np.max(np.abs(dq) * np.sqrt(x)[:, None] / vel) > 0.99
        or np.max(np.abs(dq[:-1] * u[:, None] + ddq[:-1] * x[:-1, None]) / acc) > 0.99
    )


@pytest.mark.parametrize("n", [3, 4, 40, 300])
def test_the_rest_quintic_is_scipys_quintic_spline(n):
    from scipy.interpolate import make_interp_spline

    t = np.cumsum(np.r_[0.0, RNG.uniform(0.001, 0.1, size=n - 1)])
    q = np.cumsum(RNG.normal(scale=0.01, size=(n, 7)), axis=0)
    v, a = rest_quintic(t, q)
    zero = np.zeros(7)
    ends = [(1, zero), (2, zero)]
    ref = make_interp_spline(t, q, k=5, bc_type=(ends, ends))
    scale = 1 + np.abs(ref(t, 2)).max()
    assert np.allclose(v, ref(t, 1), atol=1e-9 * scale)
    assert np.allclose(a, ref(t, 2), atol=1e-8 * scale)


def test_timing_a_motion_imports_neither_toppra_nor_scipy_interpolate():
    code = (
        "import sys\n"
        "from ltlmanip.trajectory import Limits, Part, time_motion\n"
        f"LIMITS = Limits{(LIMITS.velocity, LIMITS.acceleration, LIMITS.lower, LIMITS.upper)}\n"
        "W = [(0.0, 0.3, 0.0, -1.5, 0.0, 1.5, 0.0), (0.4, 0.1, 0.2, -1.2, 0.1, 1.7, 0.3),"
        " (0.5, 0.5, 0.0, -1.0, 0.0, 1.5, 0.0)]\n"
        "m = time_motion([Part(tuple(W), lambda Q: None), Part(tuple(W[::-1]),"
        " lambda Q: None)], LIMITS)\n"
        "assert m.points.t[-1] > 0\n"
        "print(sorted(k for k in ('toppra', 'scipy.interpolate', 'scipy.optimize')"
        " if k in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
