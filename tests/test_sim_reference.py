"""The planned motion sampled on the simulation clock: linear pieces, or the timed quintics."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from ltlmanip.plan import Trajectory
from ltlmanip.sim import sample_reference as sample
from ltlmanip.trajectory import Points, dense

TRAJ = Trajectory(("a", "b"), ((0.0, 1.0), (1.0, 1.0), (1.0, -1.0)), (0.0, 1.0, 3.0))


def test_linear_pieces_at_constant_velocity():
    Q, V = sample(TRAJ, np.array([0.0, 0.5, 1.0, 2.0, 3.0, 4.0]))
    assert np.allclose(Q, [[0, 1], [0.5, 1], [1, 1], [1, 0], [1, -1], [1, -1]])
    assert np.allclose(V[:2], [[1, 0], [1, 0]]) and np.allclose(V[3], [0, -1])
    assert np.allclose(V[-1], [0, -1])  # past the end: the last piece's velocity, clipped time


def test_a_single_waypoint_holds_still():
    Q, V = sample(Trajectory(("a",), ((0.3,),), (0.0,)), np.array([0.0, 1.0]))
    assert np.allclose(Q, 0.3) and np.allclose(V, 0.0)


def test_repeated_times_do_not_divide_by_zero():
    traj = Trajectory(("a",), ((0.0,), (1.0,), (2.0,)), (0.0, 1.0, 1.0))
    Q, V = sample(traj, np.array([0.5, 1.0]))
    assert np.all(np.isfinite(Q)) and np.all(np.isfinite(V)) and np.isclose(Q[0, 0], 0.5)


@given(st.lists(st.floats(-2, 2), min_size=9, max_size=9))
def test_quintic_matches_positions_velocities_and_accelerations(values):
    P, W, A = (np.array(values[k : k + 3])[:, None] for k in (0, 3, 6))
    traj = Trajectory(("a",), _rows(P), (0.0, 0.5, 1.5), _rows(W), _rows(A))
    Q, V = sample(traj, np.array([0.0, 0.5, 1.5]))
    assert np.allclose(Q, P) and np.allclose(V, W)
    e = 1e-5  # the second derivative at each point, from either side where there is one
    for k, tk in enumerate((0.0, 0.5, 1.5)):
        for side in (1, -1):
            if 0.0 <= tk + 2 * side * e <= 1.5:
                _, Vs = sample(traj, np.array([tk, tk + side * e, tk + 2 * side * e]))
                acc = side * (-3 * Vs[0] + 4 * Vs[1] - Vs[2]) / (2 * e)
                assert np.allclose(acc, A[k], atol=1e-3)


def _rows(M) -> tuple[tuple[float, ...], ...]:
    return tuple(map(tuple, np.asarray(M, dtype=float).tolist()))


def test_timed_points_are_followed_as_the_trajectory_package_evaluates_them():
    rng = np.random.default_rng(0)
    t = np.array([0.0, 0.3, 0.5, 1.2])
    P, W, A = (rng.uniform(-1, 1, (4, 2)) for _ in range(3))
    traj = Trajectory(("a", "b"), _rows(P), tuple(t), _rows(W), _rows(A))
    d = dense(Points.of(t, P, W, A), 0.01)  # what plan timing and validate check
    Q, V = sample(traj, d.t)
    assert np.allclose(Q, d.q, atol=1e-12) and np.allclose(V, d.v, atol=1e-12)


def test_a_repeated_time_in_timed_points_is_one_point(recwarn):
    still = ((0.0,),) * 3
    traj = Trajectory(("a",), ((0.0,), (1.0,), (2.0,)), (0.0, 1.0, 1.0), still, still)
    Q, V = sample(traj, np.array([0.0, 0.5, 1.0, 2.0]))
    assert np.all(np.isfinite(Q)) and np.all(np.isfinite(V)) and not recwarn.list
    assert np.allclose(Q[[0, 2, 3], 0], [0.0, 2.0, 2.0])
