"""The synergistic loop (thesis §3.3, §4.2): guide → motion queries → weights → guide.

Pure core: it sees the abstraction, the DFA, a search function and a weight
table from :mod:`ltlmanip.planning`, and a :class:`MotionBackend`.
"""

from __future__ import annotations

import enum
import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from ltlmanip.errors import PlanningTimeoutError
from ltlmanip.plan._model import IterationStats
from ltlmanip.planning._result import SearchResult
from ltlmanip.synergy._protocols import (
    Config,
    MotionBackend,
    MotionQuery,
    MotionStatus,
    PreimageStatus,
)
from ltlmanip.synergy._segments import GuideAction, Segment, cut_guide

log = logging.getLogger(__name__)


class LoopStatus(enum.Enum):
    COMPLETE = "complete"
    NO_PLAN = "no_plan"
    TIMEOUT = "timeout"


@dataclass(frozen=True)
class LoopConfig:
    """Budgets of one synergy run."""

    query_time: float = 2.0
    """Seconds per motion-query attempt."""
    time_limit: float = 120.0
    """Global wall-clock limit in seconds."""
    penalty: float = 1.0
    """Weight added to each transition of a timed-out segment per ``query_time`` spent."""


@dataclass(frozen=True)
class Progress:
    """What the loop reports as it goes."""

    iteration: int
    guide_cost: float
    solved: int
    total: int
    elapsed: float
    message: str


@dataclass(frozen=True)
class SolvedAction:
    """A grasp/place of the final guide with its controller path (pre → contact → pre)."""

    action: GuideAction
    path: tuple[Config, ...]


@dataclass(frozen=True)
class SolvedSegment:
    """A segment of the final guide with its validated path (empty tuple if unsolved)."""

    segment: Segment
    path: tuple[Config, ...]


@dataclass(frozen=True)
class LoopResult:
    status: LoopStatus
    items: tuple[SolvedAction | SolvedSegment, ...]
    """The last guide's actions and segments, solved ones with paths."""
    guide: object | None
    """The last guide (a :class:`ltlmanip.planning.Guide`), None if none was found."""
    iterations: tuple[IterationStats, ...]
    diagnostics: tuple[str, ...]
    task_time: float
    motion_time: float


@dataclass
class _Iteration:
    """Mutable per-iteration counters, frozen into IterationStats at the end."""

    tried: int = 0
    solved: int = 0
    timed_out: int = 0
    cached: int = 0
    infeasible: int = 0
    motion_time: float = 0.0
    changes: list[dict] = field(default_factory=list)


SearchFn = Callable[..., SearchResult]


class SynergyLoop:
    """One run of the loop; ``run()`` returns a :class:`LoopResult`."""

    def __init__(
        self,
        abstraction,
        dfa,
        search: SearchFn,
        weights,
        backend: MotionBackend,
        config: LoopConfig,
        *,
        progress: Callable[[Progress], None] | None = None,
    ):
        self.abstraction = abstraction
        self.dfa = dfa
        self.search = search
        self.weights = weights
        self.backend = backend
        self.config = config
        self.progress = progress or (lambda p: None)
        self.cache: dict[tuple, tuple[Config, ...]] = {}
        self.diagnostics: list[str] = []
        self._start = 0.0

    def _elapsed(self) -> float:
        return time.perf_counter() - self._start

    def run(self) -> LoopResult:
        self._start = time.perf_counter()
        iterations: list[IterationStats] = []
        task_time = motion_time = 0.0
        guide, items = None, ()
        while True:
            try:
                result = self.search(
                    self.abstraction,
                    self.dfa,
                    self.weights,
                    deadline=self._start + self.config.time_limit,
                )
            except PlanningTimeoutError:
                status = LoopStatus.TIMEOUT
                self.diagnostics.append(
                    f"time limit of {self.config.time_limit:g} s reached during the product "
                    f"search of iteration {len(iterations) + 1}"
                )
                break
            task_time += result.stats.time
            if result.guide is None:
                status = LoopStatus.NO_PLAN
                break
            guide = result.guide
            it = _Iteration()
            cut = cut_guide(self.abstraction.object_names, guide.nodes, guide.states)
            n_seg = sum(isinstance(x, Segment) for x in cut)
            self.progress(
                Progress(
                    len(iterations) + 1, guide.cost, 0, n_seg, self._elapsed(), "searching motions"
                )
            )
            items, done = self._solve(cut, it, len(iterations) + 1, guide.cost, n_seg)
            motion_time += it.motion_time
            iterations.append(
                IterationStats(
                    iteration=len(iterations) + 1,
                    guide_cost=guide.cost,
                    generated=result.stats.generated,
                    expanded=result.stats.expanded,
                    task_time=result.stats.time,
                    motion_time=it.motion_time,
                    segments=n_seg,
                    tried=it.tried,
                    solved=it.solved,
                    timed_out=it.timed_out,
                    cached=it.cached,
                    infeasible=it.infeasible,
                    weight_changes=tuple(it.changes),
                )
            )
            if done:
                status = LoopStatus.COMPLETE
                break
            if self._elapsed() >= self.config.time_limit:
                status = LoopStatus.TIMEOUT
                self.diagnostics.append(
                    f"time limit of {self.config.time_limit:g} s reached after "
                    f"{len(iterations)} iterations"
                )
                break
        return LoopResult(
            status,
            tuple(items),
            guide,
            tuple(iterations),
            tuple(self.diagnostics),
            task_time,
            motion_time,
        )

    def _solve(self, cut, it: _Iteration, iteration: int, cost: float, n_seg: int):
        """Plan the guide's segments in order; stop at the first failure."""
        out: list[SolvedAction | SolvedSegment] = []
        solved = 0
        for item in cut:
            if isinstance(item, GuideAction):
                pre = self._preimage(item, it)
                if pre is None:
                    return out, False
                controller = tuple(pre.approach) + tuple(reversed(pre.approach[:-1]))
                out.append(SolvedAction(item, controller))
                continue
            path = self._segment(item, it)
            if path is None:
                return out, False
            out.append(SolvedSegment(item, path))
            solved += 1
            self.progress(
                Progress(
                    iteration,
                    cost,
                    solved,
                    n_seg,
                    self._elapsed(),
                    f"segment {solved}/{n_seg} solved",
                )
            )
        return out, True

    def _preimage(self, action: GuideAction, it: _Iteration):
        t0 = time.perf_counter()
        pre = self.backend.preimage(action.obj, action.location)
        it.motion_time += time.perf_counter() - t0
        if pre.status is PreimageStatus.OK:
            return pre
        it.infeasible += 1
        self.weights.set(*action.transition, math.inf)
        it.changes.append(
            {
                "segment": f"{action.kind} {action.obj} at {action.location}",
                "status": "infeasible",
                "time": 0.0,
                "transitions": 1,
                "weight": "inf",
            }
        )
        note = f"{action.kind} {action.obj} at {action.location} is infeasible: {pre.reason}"
        if note not in self.diagnostics:
            self.diagnostics.append(note)
        return None

    def _endpoint(self, action: GuideAction | None) -> Config | None:
        if action is None:
            return tuple(self.backend.start_config)
        pre = self.backend.preimage(action.obj, action.location)
        return pre.config if pre.status is PreimageStatus.OK else None

    def _segment(self, seg: Segment, it: _Iteration) -> tuple[Config, ...] | None:
        t0 = time.perf_counter()
        start, goal = self._endpoint(seg.before), self._endpoint(seg.after)
        if goal is None:  # the action after is infeasible
            it.motion_time += time.perf_counter() - t0
            self._preimage(seg.after, it)
            return None
        if start is None:  # the action before is infeasible: learned when it was met
            return None
        if max((abs(a - b) for a, b in zip(start, goal, strict=True)), default=0.0) < 1e-9:
            it.solved += 1
            it.motion_time += time.perf_counter() - t0
            return (start,)
        query = MotionQuery(start, goal, seg.world)
        if query.key in self.cache:
            it.cached += 1
            it.solved += 1
            it.motion_time += time.perf_counter() - t0
            return self.cache[query.key]
        budget = min(self.config.query_time, max(0.0, self.config.time_limit - self._elapsed()))
        if budget <= 0:
            it.motion_time += time.perf_counter() - t0
            return None
        it.tried += 1
        result = self.backend.plan(query, budget)
        it.motion_time += time.perf_counter() - t0
        label = _describe(seg)
        if result.status is MotionStatus.SOLVED:
            it.solved += 1
            self.cache[query.key] = result.path
            for u, v in seg.transitions:
                self.weights.set(u, v, 0.0)
            it.changes.append(
                {
                    "segment": label,
                    "status": "solved",
                    "time": result.time,
                    "transitions": len(seg.transitions),
                    "weight": 0.0,
                }
            )
            return result.path
        if result.status is MotionStatus.INVALID:
            it.infeasible += 1
            weight: float | str = "inf"
            for u, v in seg.transitions:
                self.weights.set(u, v, math.inf)
            self.diagnostics.append(f"{label}: {result.message}")
        else:
            it.timed_out += 1
            extra = self.config.penalty * result.time / self.config.query_time
            for u, v in (*seg.transitions, seg.after.transition):
                self.weights.set(u, v, self.weights.weight(u, v) + extra)
            weight = extra
            log.info(
                "%s timed out after %.2f s (%.2f s in all)", label, result.time, result.total_time
            )
        it.changes.append(
            {
                "segment": label,
                "status": result.status.value,
                "time": result.time,
                "transitions": len(seg.transitions),
                "weight": weight,
            }
        )
        return None


def _describe(seg: Segment) -> str:
    src = "start" if seg.before is None else seg.before.location
    what = f"hold {seg.held}" if seg.held else "move"
    return f"{what} {src} -> {seg.after.location}"
