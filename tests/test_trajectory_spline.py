"""The clamped cubic spline through a part's waypoints: scipy's, without its import."""

from __future__ import annotations

import numpy as np
import pytest

from ltlmanip.trajectory._spline import SplinePath


@pytest.mark.parametrize("m", [2, 3, 5, 12])
def test_the_spline_and_its_derivatives_are_scipys_clamped_cubic_spline(m):
    from scipy.interpolate import CubicSpline

    rng = np.random.default_rng(m)
    W = np.cumsum(rng.normal(scale=0.05, size=(m, 7)), axis=0)
    path = SplinePath(W)
    ref = CubicSpline(path.knots, W, bc_type="clamped")
    s = np.r_[np.linspace(-0.1, path.length + 0.1, 401), path.knots]  # outside: clamped to ends
    inside = np.clip(s, 0.0, path.length)
    for order, tol in ((0, 1e-12), (1, 1e-10), (2, 1e-8), (3, 1e-6)):
        assert np.allclose(path(s, order), ref(inside, order), atol=tol), order
    assert np.allclose(path(path.knots), W, atol=1e-12)
    assert np.allclose(path([0.0, path.length], 1), 0.0)
