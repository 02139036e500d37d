"""The blended polyline: C² in s, on the polyline away from corners, at rest at its ends."""

from __future__ import annotations

import numpy as np

from ltlmanip.trajectory._blend import BLEND, BlendedPath

W = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.2], [1.0, 1.0, 0.2], [2.0, 1.2, 0.0]])


def test_derivatives_agree_with_finite_differences_and_are_continuous():
    p = BlendedPath.build(W)
    s = np.linspace(0, p.length, 40001)
    q, d1, d2 = p(s), p(s, 1), p(s, 2)
    assert np.allclose(np.gradient(q, s, axis=0)[2:-2], d1[2:-2], atol=1e-4)
    assert np.allclose(np.gradient(d1, s, axis=0)[2:-2], d2[2:-2], atol=2e-2)
    assert np.max(np.abs(np.diff(d2, axis=0))) < 0.05  # no jump in the second derivative


def test_ends_are_the_waypoints_at_rest_and_straight_parts_lie_on_the_edges():
    p = BlendedPath.build(W)
    assert np.allclose(p([0.0])[0], W[0]) and np.allclose(p([p.length])[0], W[-1])
    assert np.allclose(p([0.0], 1), 0) and np.allclose(p([p.length], 1), 0)
    for e in p.elements:
        if e.edge >= 0:
            s = np.linspace(e.start, e.start + e.length, 50)
            a, b = W[e.edge], W[e.edge + 1]
            u = (p(s) - a) @ (b - a) / ((b - a) @ (b - a))
            assert np.allclose(p(s), a + u[:, None] * (b - a)) and u.min() >= -1e-12
    assert p.stops() == []


def test_blends_stay_within_their_reach_of_the_corner():
    p = BlendedPath.build(W)
    for e in p.elements:
        if e.edge < 0:
            corner = W[-1 - e.edge]
            s = np.linspace(e.start, e.start + e.length, 100)
            assert np.max(np.linalg.norm(p(s) - corner, axis=1)) <= BLEND + 1e-12


def test_a_reversal_gets_no_blend_and_is_a_stop():
    back = np.array([[0.0, 0.0], [1.0, 0.0], [0.2, 0.01]])
    assert BlendedPath.build(back).stops() == [1]
    assert BlendedPath.build(W, blended=frozenset({2})).stops() == [1]
