"""OmplQuery: whole edges go to one batch callback (our MotionValidator) when given."""

import itertools

import numpy as np

from ltlmanip.motion import OmplQuery


def blocked(p) -> bool:
    """A wall at |x| < 0.2 with a gap below y = -0.8."""
    return abs(p[0]) < 0.2 and p[1] > -0.8


def crosses_wall(a, b) -> bool:
    """Whether the segment ``a`` -> ``b`` meets :func:`blocked`'s wall (exactly: the open
    parameter intervals where |x| < 0.2 and where y > -0.8 overlap inside [0, 1])."""
    (ax, ay), (bx, by) = a, b
    lo, hi = 0.0, 1.0
    dx, dy = bx - ax, by - ay
    if dx == 0:
        if abs(ax) >= 0.2:
            return False
    else:
        t1, t2 = sorted(((-0.2 - ax) / dx, (0.2 - ax) / dx))
        lo, hi = max(lo, t1), min(hi, t2)
    if dy == 0:
        if ay <= -0.8:
            return False
    elif dy > 0:
        lo = max(lo, (-0.8 - ay) / dy)
    else:
        hi = min(hi, (-0.8 - ay) / dy)
    return lo < hi


def test_edges_are_checked_by_the_motion_callback():
    edges = []

    def motion(a, b) -> bool:
        edges.append((a, b))
        return not crosses_wall(a, b)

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
    assert not any(crosses_wall(a, b) for a, b in itertools.pairwise(path))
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


def test_solutions_are_shortened_near_the_shortest_path():
    """RRT-Rope's shortcuts (``shorten``): valid, same ends, close to the shortest path
    round the wall (through its gap's two corners), and shorter than OMPL's raw paths."""
    import math

    shortest = 2 * math.dist((-0.9, 0.5), (-0.2, -0.8)) + 0.4
    ratios: dict[bool, list[float]] = {True: [], False: []}
    for simplify, _ in itertools.product((True, False), range(5)):
        q = OmplQuery(
            [-1, -1], [1, 1], lambda s: not blocked(s), (-0.9, 0.5), (0.9, 0.5),
            planner="RRTConnect", motion=lambda a, b: not crosses_wall(a, b),
        )  # fmt: skip
        try:
            out = q.solve(5.0, simplify=simplify)
        finally:
            q.close()
        path = np.array(out.path)
        assert out.solved and path[0].tolist() == [-0.9, 0.5] and path[-1].tolist() == [0.9, 0.5]
        assert not any(crosses_wall(a, b) for a, b in itertools.pairwise(path))
        ratios[simplify].append(np.linalg.norm(np.diff(path, axis=0), axis=1).sum() / shortest)
    assert max(ratios[True]) <= 1.25
    assert np.mean(ratios[True]) < np.mean(ratios[False])
