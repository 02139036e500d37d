"""Points and the quintic between them: exact for quintics, dense enough, time-stretchable."""

from __future__ import annotations

import numpy as np

from ltlmanip.trajectory import DENSE_STEP, Points, dense, dense_path, evaluate


def _poly(t):  # a quintic per joint, and its derivatives
    c = np.array([[0.1, -0.3], [0.5, 0.2], [-0.4, 0.1], [0.3, -0.2], [-0.1, 0.05], [0.02, 0.01]])
    T = np.asarray(t)[:, None]
    q = sum(c[k] * T**k for k in range(6))
    v = sum(k * c[k] * T ** (k - 1) for k in range(1, 6))
    a = sum(k * (k - 1) * c[k] * T ** (k - 2) for k in range(2, 6))
    return q, v, a


def test_the_quintic_between_points_reproduces_a_quintic_exactly():
    t = np.array([0.0, 0.7, 1.1, 2.5])
    p = Points.of(t, *_poly(t))
    tau = np.linspace(0, 1, 11)
    for i in range(3):
        s = evaluate(p, np.full(len(tau), i), tau)
        q, v, a = _poly(s.t)
        assert np.allclose(s.q, q) and np.allclose(s.v, v) and np.allclose(s.a, a)


def test_dense_samples_keep_every_point_and_step_at_most_the_resolution():
    t = np.linspace(0, 3, 7)
    p = Points.of(t, *_poly(t))
    s = dense(p)
    assert np.max(np.abs(np.diff(s.q, axis=0))) <= DENSE_STEP * (1 + 1e-9)
    assert set(p.t) <= set(s.t.tolist())
    assert len(dense(p, per_interval=50)) >= 50 * (len(p) - 1)


def test_stretching_time_keeps_the_path_and_scales_the_rates():
    t = np.linspace(0, 2, 5)
    p = Points.of(t, *_poly(t))
    slow = p.scaled_in_time(2.0)
    a, b = dense(p, per_interval=8), dense(slow, per_interval=8)
    assert np.allclose(a.q, b.q) and np.allclose(b.t, 2 * a.t)
    assert np.allclose(b.v, a.v / 2) and np.allclose(b.a, a.a / 4)


def test_dense_path_is_denses_times_and_positions():
    t = np.linspace(0, 3, 7)
    p = Points.of(t, *_poly(t))
    for step in (DENSE_STEP, 0.01, 0.2):
        times, q = dense_path(p, step)
        s = dense(p, step)
        assert np.array_equal(times, s.t) and np.array_equal(q, s.q)
    one = Points.of([0.0], *(x[:1] for x in _poly(np.zeros(1))))
    times, q = dense_path(one)
    assert np.array_equal(times, one.t) and np.array_equal(q, one.q)
