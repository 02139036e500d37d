"""OmplQuery: whole edges go to one batch callback (our MotionValidator) when given."""

import itertools

import numpy as np

from ltlmanip.motion import OmplQuery


def blocked(p) -> bool:
    """A wall at |x| < 0.2 with a gap below y = -0.8."""
    return abs(p[0]) < 0.2 and p[1] > -0.8


def test_edges_are_checked_by_the_motion_callback():
    edges = []

    def motion(a, b) -> bool:
        edges.append((a, b))
        return not any(blocked(p) for p in np.linspace(a, b, 200))

    q = OmplQuery(
        [-1, -1],
        [1, 1],
        lambda s: not blocked(s),
        (-0.9, 0.5),
        (0.9, 0.5),
        planner="RRTConnect",
        motion=motion,
    )
    try:
        out = q.solve(5.0)
    finally:
        q.close()
    assert out.solved and edges
    path = np.array(out.path)
    for a, b in itertools.pairwise(path):
        assert not any(blocked(p) for p in np.linspace(a, b, 500))
    assert path[:, 1].min() < -0.8  # went round through the gap


def test_without_a_motion_callback_ompl_checks_states():
    states = []

    def valid(s) -> bool:
        states.append(s)
        return not blocked(s)

    q = OmplQuery([-1, -1], [1, 1], valid, (-0.9, 0.5), (0.9, 0.5), planner="KPIECE1")
    try:
        out = q.solve(5.0)
    finally:
        q.close()
    assert out.solved and len(states) > len(out.path)
