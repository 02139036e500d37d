"""Timing motions: limits hold, rest where required, corner cutting caught and fixed."""

from __future__ import annotations

import numpy as np
import pytest
from _timed import LIMITS, assert_within_limits, timed

from ltlmanip.errors import TimingError
from ltlmanip.trajectory import Part, dense, time_motion

RNG = np.random.default_rng(7)


@pytest.mark.parametrize("n", [2, 3, 6])
def test_random_paths_respect_the_limits_and_start_and_end_at_rest(n):
    W = np.array([0.0, 0.3, 0.0, -1.5, 0.0, 1.5, 0.0]) + np.cumsum(
        RNG.normal(scale=0.25, size=(n, 7)), axis=0
    )
    W = np.clip(W, np.asarray(LIMITS.lower) + 0.1, np.asarray(LIMITS.upper) - 0.1)
    traj = timed(W)
    assert_within_limits(traj, LIMITS.velocity, LIMITS.acceleration)
    assert np.allclose(traj.positions[0], W[0]) and np.allclose(traj.positions[-1], W[-1])
    assert np.max(np.abs(traj.accelerations[0])) < 1e-6


def test_the_robot_stops_between_parts():
    A, B, C = (np.array(x, dtype=float) for x in ([0] * 7, [0.5] + [0] * 6, [0.5, 0.5] + [0] * 5))
    A[3] = B[3] = C[3] = -1.5
    m = time_motion(
        [Part((tuple(A), tuple(B)), lambda Q: None), Part((tuple(B), tuple(C)), lambda Q: None)],
        LIMITS,
    )
    k = int(np.argmin(np.abs(m.points.q - B).max(axis=1)))
    assert np.allclose(m.points.q[k], B) and np.allclose(m.points.v[k], 0)
    assert m.pieces == 2


def _square(side=0.6):
    """An L: along joint 1, then along joint 2, with the corner at (side, 0)."""
    base = np.array([0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0])
    W = np.stack([base, base, base])
    W[1, 0] = W[2, 0] = side
    W[2, 1] = side
    return W


def test_smoothing_that_cuts_a_corner_through_an_obstacle_falls_back_to_the_polyline():
    W = _square()
    # an obstacle inside the corner: the blend cuts through it, the polyline does not
    inside = lambda Q: np.flatnonzero((Q[:, 0] < 0.59) & (Q[:, 0] > 0.45) & (Q[:, 1] > 0.01))  # noqa: E731

    def first_invalid(Q):
        bad = inside(Q)
        return int(bad[0]) if len(bad) else None

    smooth = time_motion([Part(tuple(map(tuple, W)), lambda Q: None, validated=True)], LIMITS)
    assert smooth.corners == 0 and len(inside(dense(smooth.points).q)) > 0  # the blend cuts in
    fixed = time_motion([Part(tuple(map(tuple, W)), first_invalid, validated=True)], LIMITS)
    assert fixed.corners == 1 and fixed.pieces == 2
    assert len(inside(dense(fixed.points).q)) == 0
    k = int(np.argmin(np.abs(fixed.points.q - W[1]).max(axis=1)))
    assert np.allclose(fixed.points.q[k], W[1]) and np.allclose(fixed.points.v[k], 0)
    assert fixed.points.t[-1] > smooth.points.t[-1]  # stopping at the corner costs time


def test_validated_straight_edges_are_not_rechecked_but_blends_are():
    W = _square()
    seen = []

    def first_invalid(Q):
        seen.append(len(Q))
        return None

    time_motion([Part(tuple(map(tuple, W)), first_invalid, validated=True)], LIMITS)
    checked = sum(seen)
    seen.clear()
    time_motion([Part(tuple(map(tuple, W)), first_invalid)], LIMITS)
    assert 0 < checked < sum(seen) / 2


def test_a_straight_edge_that_fails_its_check_is_an_error():
    W = _square()[:2]
    with pytest.raises(TimingError, match="straight edge"):
        time_motion([Part(tuple(map(tuple, W)), lambda Q: 0)], LIMITS)


def test_a_retreat_along_the_approach_is_its_time_reverse():
    W = _square()
    forth, back = tuple(map(tuple, W)), tuple(map(tuple, W[::-1]))
    m = time_motion([Part(forth, lambda Q: None), Part(back, lambda Q: None)], LIMITS)
    n = (len(m.points) + 1) // 2
    p = m.points
    assert np.allclose(p.q[:n], p.q[n - 1 :][::-1])
    assert np.allclose(p.v[:n], -p.v[n - 1 :][::-1]) and np.allclose(p.a[:n], p.a[n - 1 :][::-1])


def test_a_motion_that_does_not_move_is_one_point_at_rest():
    q = (0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0)
    m = time_motion([Part((q, q), lambda Q: None)], LIMITS)
    assert len(m.points) == 1 and np.allclose(m.points.v, 0)


def test_a_rechecked_part_follows_a_spline_and_stops_at_a_waypoint_where_it_fails():
    W = _square(0.3)
    seen = []

    def first_invalid(Q):  # anything off the polyline's two edges is "in collision"
        off = (np.abs(Q[:, 1]) > 1e-6) & (np.abs(Q[:, 0] - 0.3) > 1e-6)
        seen.append(int(off.sum()))
        bad = np.flatnonzero(off)
        return int(bad[0]) if len(bad) else None

    m = time_motion([Part(tuple(map(tuple, W)), first_invalid)], LIMITS)
    assert seen[0] > 0 and m.corners == 1 and m.pieces == 2  # the spline left the edges
    k = int(np.argmin(np.abs(m.points.q - W[1]).max(axis=1)))
    assert np.allclose(m.points.v[k], 0)


def test_a_plan_memo_checks_identical_samples_in_one_world_once():
    """A regrasp where the object was just placed: the grasp's approach is the place's
    retreat reversed, in the same world; its samples are checked there once, and again in
    any other world; the reversed piece's samples are the forward samples, reversed."""
    from ltlmanip.trajectory import PieceMemo, piece_timer

    W = _square()
    forth, back = tuple(map(tuple, W)), tuple(map(tuple, W[::-1]))
    seen: list[tuple[str, np.ndarray]] = []

    def check(world):
        def first_invalid(Q):
            seen.append((world, Q))
            return None

        return first_invalid

    memo = PieceMemo(piece_timer(LIMITS), LIMITS)
    place = time_motion(
        [Part(forth, check("held"), world="held"), Part(back, check("rest"), world="rest")],
        LIMITS,
        memo=memo,
    )
    grasp = time_motion(
        [Part(forth, check("rest"), world="rest"), Part(back, check("held"), world="held")],
        LIMITS,
        memo=memo,
    )
    other = time_motion([Part(back, check("moved"), world="moved")], LIMITS, memo=memo)
    assert [w for w, _ in seen] == ["held", "rest", "moved"]
    assert np.array_equal(seen[0][1], seen[1][1][::-1]) and np.array_equal(seen[2][1], seen[1][1])
    assert np.array_equal(place.points.q, grasp.points.q)
    assert len(other.points) == (len(place.points) + 1) // 2
    unknown = time_motion([Part(forth, check(None))], LIMITS, memo=memo)  # no world: checked
    assert len(seen) == 4 and np.array_equal(unknown.points.q, place.points.q[: len(other.points)])
