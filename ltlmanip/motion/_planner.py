"""OMPL adapter: the only module that imports ompl.

One :class:`OmplQuery` per motion query; calling :meth:`OmplQuery.solve`
again continues the same planner tree (OMPL's ``solve()`` resumes).
"""

from __future__ import annotations

import gc
import logging
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from ltlmanip.motion._names import PLANNER_NAMES

log = logging.getLogger(__name__)
ou.setLogLevel(ou.LOG_WARN)

PLANNERS: dict[str, Callable] = {name: getattr(og, name) for name in PLANNER_NAMES}
"""OMPL geometric planners by name (the CLI's ``--planner`` choices)."""

PROJECTED = ("KPIECE1", "BKPIECE1", "LBKPIECE1")
"""Planners that need a projection (we give them the first joints, as MoveIt does)."""

_seeded: list[int] = []


def seed_ompl(seed: int) -> None:
    """Seed OMPL's global RNG. OMPL honours this only before its first RNG exists,
    so only the first seed in a process takes effect; later ones are logged."""
    if not _seeded:
        ou.RNG.setSeed(int(seed) + 1)  # OMPL treats seed 0 as "not set"
        _seeded.append(seed)
    elif _seeded[0] != seed:
        log.warning(
            "OMPL already seeded with %d in this process; ignoring seed %d", _seeded[0], seed
        )


@dataclass(frozen=True)
class SolveOutcome:
    solved: bool
    path: tuple[tuple[float, ...], ...]
    """Simplified waypoints (empty unless solved)."""
    time: float
    tree_size: int


class _EdgeValidator(ob.MotionValidator):
    """OMPL motion validator that hands each whole edge to one Python call (a batch check).

    OMPL's own validator calls back once per interpolated state; this one once per edge.
    Planners that ask for the last valid state of an edge (KPIECE1) get a plain yes/no
    from the bindings, so they keep no partial edge.
    """

    def __init__(self, si, n: int, motion: Callable[[list[float], list[float]], bool]):
        super().__init__(si)
        self._n, self._motion = n, motion

    def checkMotion(self, s1, s2) -> bool:
        n = self._n
        return bool(self._motion([s1[i] for i in range(n)], [s2[i] for i in range(n)]))


def shorten(simplifier, path) -> None:
    """Shorten a solution ``path`` in place: RRT-Rope's shortcuts (OMPL's
    ``ropeShortcutPath``: deterministic, the farthest pairs of states first, through
    points between the vertices too), then a pass that drops the vertices a straight edge
    can skip.

    Not ``simplifyMax``: its repeated random shortcuts and B-spline smoothing made 97 % of
    two_tables' edge checks, for paths no shorter than these on the bundled scenes; the
    timing layer smooths the corners itself (docs/benchmarks.md, "Shortcuts instead of
    simplifyMax").
    """
    simplifier.ropeShortcutPath(path)
    simplifier.reduceVertices(path)


class OmplQuery:
    """One start/goal query over a joint box, resumable across :meth:`solve` calls.

    ``motion(q0, q1)``, if given, checks a whole edge (``q0`` already valid) in one call;
    otherwise OMPL checks edges state by state at ``resolution`` (a fraction of the
    space's extent) through ``valid``.
    """

    def __init__(
        self,
        lower: Sequence[float] | np.ndarray,
        upper: Sequence[float] | np.ndarray,
        valid: Callable[[list[float]], bool],
        start,
        goal,
        *,
        planner: str = "KPIECE1",
        resolution: float = 0.002,
        projection_dims: int = 2,
        motion: Callable[[list[float], list[float]], bool] | None = None,
    ):
        n = len(lower)
        self.n = n
        self.space = ob.RealVectorStateSpace(n)
        bounds = ob.RealVectorBounds(n)
        for i, (lo, hi) in enumerate(zip(lower, upper, strict=True)):
            bounds.setLow(i, float(lo))
            bounds.setHigh(i, float(hi))
        self.space.setBounds(bounds)
        self.ss = og.SimpleSetup(self.space)
        self.ss.setStateValidityChecker(lambda s: valid([s[i] for i in range(n)]))
        self.si = self.ss.getSpaceInformation()
        self.si.setStateValidityCheckingResolution(resolution)
        self.validator = None
        if motion is not None:
            self.validator = _EdgeValidator(self.si, n, motion)
            self.si.setMotionValidator(self.validator)
        self.start, self.goal = self._state(start), self._state(goal)
        self.ss.setStartAndGoalStates(self.start, self.goal)
        self.planner = PLANNERS[planner](self.si)
        self.projection = None
        if planner in PROJECTED:
            self.projection = ob.RealVectorOrthogonalProjectionEvaluator(
                self.space, list(range(min(projection_dims, n)))
            )
            self.planner.setProjectionEvaluator(self.projection)
        self.ss.setPlanner(self.planner)
        self.total_time = 0.0

    def _state(self, values):
        s = self.space.allocState()
        for i, v in enumerate(values):
            s[i] = float(v)
        return s

    def solve(self, budget: float, *, simplify: bool = True) -> SolveOutcome:
        t0 = time.perf_counter()
        self.ss.solve(float(budget))
        solved = bool(self.ss.haveExactSolutionPath())
        path: tuple = ()
        if solved:
            geo = self.ss.getSolutionPath()
            if simplify:
                shorten(og.PathSimplifier(self.si), geo)
            path = tuple(
                tuple(float(geo.getState(k)[i]) for i in range(self.n))
                for k in range(geo.getStateCount())
            )
        dt = time.perf_counter() - t0
        self.total_time += dt
        return SolveOutcome(solved, path, dt, self.tree_size())

    def tree_size(self) -> int:
        data = ob.PlannerData(self.si)
        self.planner.getPlannerData(data)
        return int(data.numVertices())

    def close(self, *, collect: bool = True) -> None:
        """Drop every OMPL object (nanobind warns about survivors at exit). ``collect``
        False leaves the garbage collection to the caller (a full one costs a while)."""
        for name in ("ss", "si", "validator", "planner", "projection", "start", "goal", "space"):
            self.__dict__.pop(name, None)
        if collect:
            gc.collect()


def plan_once(
    lower,
    upper,
    valid,
    start,
    goal,
    budget: float,
    *,
    planner: str = "RRTConnect",
    resolution: float = 0.002,
    motion: Callable[[list[float], list[float]], bool] | None = None,
) -> SolveOutcome:
    """A one-shot query (used to repair a segment); releases its OMPL objects."""
    q = OmplQuery(
        lower, upper, valid, start, goal, planner=planner, resolution=resolution, motion=motion
    )
    try:
        return q.solve(budget)
    finally:
        q.close(collect=False)


def extent(lower, upper) -> float:
    return float(np.linalg.norm(np.asarray(upper) - np.asarray(lower)))
