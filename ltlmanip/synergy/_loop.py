"""The synergistic loop (thesis §3.3, §4.2): guide → motion queries → weights → guide.

Pure core: it sees the abstraction, the DFA, a search function and a weight
table from :mod:`ltlmanip.planning`, and a :class:`MotionBackend`.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Literal

from ltlmanip.planning import SearchResult
from ltlmanip.synergy._iterate import Iteration as _Iteration
from ltlmanip.synergy._iterate import LoopStatus, iterate
from ltlmanip.synergy._segments import GuideAction, Segment, cut_guide
from ltlmanip.synergy._stats import IterationStats
from ltlmanip.world import (
    Config,
    MotionBackend,
    MotionQuery,
    MotionStatus,
    Preimage,
    PreimageStatus,
    WorldState,
)

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class LoopConfig:
    """Budgets of one synergy run."""

    query_time: float = 2.0
    """Seconds per motion-query attempt."""
    time_limit: float = 120.0
    """Global wall-clock limit in seconds."""
    penalty: float = 1.0
    """Weight added to each transition of a timed-out segment per ``query_time`` spent."""
    cache: bool = True
    """Reuse the path of a segment solved before (False: plan every guide's segments afresh)."""
    resume: bool = True
    """A timed-out query asked again grows its old tree (False: starts from an empty tree)."""
    learn: Literal["pair", "transition"] = "pair"
    """How an (object, location) without a controller for any grasp is learned: 'pair'
    bans every grasp/place of the object there at once (``Weights.ban_pair``);
    'transition' forbids only the guide's transition (thesis §4.2.3)."""
    mismatch_penalty: float = 5.0
    """Weight added to each transition of a carry whose two ends have controllers but no
    grasp in common. Not inf: the abstraction does not know where the held object was
    picked up, so the same transitions serve other carries (a regrasp elsewhere)."""
    grasps: Literal["choose", "first"] = "choose"
    """'choose': pick a grasp that has controllers at both ends of each grasp-hold-place;
    'first': use only each object's first grasp (one grasp per object, as in the thesis)."""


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
    grasp: str | None = None
    """Name of the grasp the controller uses."""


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
    banned_pairs: frozenset[tuple[str, str]] = frozenset()
    """(object, location) pairs banned during the run: no controller there for any grasp."""


SearchFn = Callable[..., SearchResult]

PathCheck = Callable[[tuple[Config, ...], WorldState], "str | None"]
"""Why a solved segment's path cannot go into the plan (None: it can): the plan's timing,
which must not write a trajectory its own validation rejects."""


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
        accept: PathCheck | None = None,
    ):
        self.abstraction = abstraction
        self.dfa = dfa
        self.search = search
        self.weights = weights
        self.backend = backend
        self.config = config
        self.progress = progress or (lambda p: None)
        self.accept = accept or (lambda path, world: None)
        self._rejected: set[tuple] = set()
        """Queries whose solved path ``accept`` refused: planned afresh when asked again."""
        self.cache: dict[tuple, tuple[Config, ...]] = {}
        self.diagnostics: list[str] = []
        self._pair_reasons: dict[tuple[str, str], str] = {}
        self._start = 0.0

    def _elapsed(self) -> float:
        return time.perf_counter() - self._start

    def run(self) -> LoopResult:
        self._start = time.perf_counter()
        done = iterate(self, self._attempt)
        return LoopResult(
            status=done.status,
            items=done.items,
            guide=done.guide,
            iterations=done.iterations,
            diagnostics=tuple(self.diagnostics),
            task_time=done.task_time,
            motion_time=done.motion_time,
            banned_pairs=frozenset(self.weights.banned_pairs),
        )

    def _attempt(self, guide, it: _Iteration, iteration: int):
        """Cut one guide into actions and segments and solve them (:func:`iterate`'s step)."""
        cut = cut_guide(self.abstraction.object_names, guide.nodes, guide.states)
        n_seg = sum(isinstance(x, Segment) for x in cut)
        self.progress(
            Progress(
                iteration=iteration,
                guide_cost=guide.cost,
                solved=0,
                total=n_seg,
                elapsed=self._elapsed(),
                message="searching motions",
            )
        )
        items, done = self._solve(cut, it, iteration, guide.cost, n_seg)
        return tuple(items), done, n_seg

    def _solve(self, cut, it: _Iteration, iteration: int, cost: float, n_seg: int):
        """Choose the guide's controllers, then plan its segments in order; stop at a failure."""
        out: list[SolvedAction | SolvedSegment] = []
        chosen = self._controllers(cut, it)
        if chosen is None:
            return out, False
        solved = 0
        for item in cut:
            if isinstance(item, GuideAction):
                pre = chosen[item.position]
                controller = tuple(pre.approach) + tuple(reversed(pre.approach[:-1]))
                out.append(SolvedAction(item, controller, pre.grasp))
                continue
            path = self._segment(item, chosen, it)
            if path is None:
                return out, False
            out.append(SolvedSegment(item, path))
            solved += 1
            self.progress(
                Progress(
                    iteration=iteration,
                    guide_cost=cost,
                    solved=solved,
                    total=n_seg,
                    elapsed=self._elapsed(),
                    message=f"segment {solved}/{n_seg} solved",
                )
            )
        return out, True

    # -- grasp/place controllers ------------------------------------------------------------
    def _grasps(self, obj: str) -> tuple[str, ...]:
        grasps = tuple(self.backend.grasps(obj))
        return grasps[:1] if self.config.grasps == "first" else grasps

    def _pair(self, obj: str, location: str) -> Preimage | None:
        """A controller of ``obj`` at ``location`` for some allowed grasp, else None."""
        tried = [self.backend.preimage(obj, location, g) for g in self._grasps(obj)]
        ok = next((p for p in tried if p.status is PreimageStatus.OK), None)
        if ok is None:
            self._pair_reasons[(obj, location)] = "; ".join(p.reason for p in tried)
        return ok

    def _controllers(self, cut, it: _Iteration) -> dict[int, Preimage] | None:
        """The controller of every grasp/place of the guide, keyed by the action's position.

        First every (object, location) of the guide must have a controller for
        some grasp; all that have none are learned at once. Then each grasp and
        the place that follows it (same object) get one grasp that has
        controllers at both locations. None after learning why there is no such choice.
        """
        t0 = time.perf_counter()
        try:
            actions = [x for x in cut if isinstance(x, GuideAction)]
            missing = [a for a in actions if self._pair(a.obj, a.location) is None]
            for a in dict.fromkeys(missing):
                self._infeasible(a, self._pair_reasons[(a.obj, a.location)], it)
            if missing:
                return None
            chosen: dict[int, Preimage] = {}
            for k, a in enumerate(actions):
                if a.kind != "grasp":
                    continue
                place = actions[k + 1] if k + 1 < len(actions) else None
                assert place is None or (place.kind == "place" and place.obj == a.obj)
                pres = self._common_grasp(a, place)
                if pres is None:
                    self._no_common_grasp(cut, a, place, it)
                    return None
                for action, pre in zip((a, place), pres, strict=False):
                    if action is not None:
                        chosen[action.position] = pre
            return chosen
        finally:
            it.motion_time += time.perf_counter() - t0

    def _common_grasp(self, grasp: GuideAction, place: GuideAction | None):
        """(grasp controller, place controller) of the first grasp that has both, else None."""
        for g in self._grasps(grasp.obj):
            first = self.backend.preimage(grasp.obj, grasp.location, g)
            if first.status is not PreimageStatus.OK:
                continue
            if place is None:
                return (first,)
            second = self.backend.preimage(place.obj, place.location, g)
            if second.status is PreimageStatus.OK:
                return first, second
        return None

    def _no_common_grasp(self, cut, grasp: GuideAction, place, it: _Iteration) -> None:
        """Each end has a controller but no grasp serves both: this carry gets dearer."""
        it.infeasible += 1
        hold = next(x for x in cut if isinstance(x, Segment) and x.before == grasp)
        transitions = (*hold.transitions, place.transition)
        extra = self.config.mismatch_penalty
        for u, v in transitions:
            self.weights.add(u, v, extra)
        what = f"carry {grasp.obj} {grasp.location} -> {place.location}"
        _change(it, what, "no_common_grasp", 0.0, len(transitions), extra)
        note = (
            f"{what}: no grasp of {grasp.obj} has controllers at both ends "
            f"(grasps: {', '.join(self._grasps(grasp.obj))})"
        )
        if note not in self.diagnostics:
            self.diagnostics.append(note)

    def _infeasible(self, action: GuideAction, reason: str, it: _Iteration) -> None:
        """``action`` has no controller for any grasp: learn it per pair or per transition."""
        it.infeasible += 1
        pair = (action.obj, action.location)
        if self.config.learn == "pair":
            if pair in self.weights.banned_pairs:
                return
            self.weights.ban_pair(*pair)
            it.banned += 1
            what = f"{action.obj} at {action.location}"
            _change(it, what, "banned", 0.0, 0, "inf")
            note = f"({action.obj}, {action.location}) banned: {reason}"
        else:
            self.weights.set(*action.transition, math.inf)
            what = f"{action.kind} {action.obj} at {action.location}"
            _change(it, what, "infeasible", 0.0, 1, "inf")
            note = f"{what} is infeasible: {reason}"
        if note not in self.diagnostics:
            self.diagnostics.append(note)

    # -- motion segments --------------------------------------------------------------------
    def _segment(self, seg: Segment, chosen, it: _Iteration) -> tuple[Config, ...] | None:
        """A validated path for the segment, or None after learning why there is none."""
        t0 = time.perf_counter()
        try:
            return self._plan_segment(seg, chosen, it)
        finally:
            it.motion_time += time.perf_counter() - t0

    def _plan_segment(self, seg: Segment, chosen, it: _Iteration) -> tuple[Config, ...] | None:
        if seg.before is None:
            start: Config = tuple(self.backend.start_config)
        else:
            start = chosen[seg.before.position].config
        after = chosen[seg.after.position]
        goal = after.config
        if max((abs(a - b) for a, b in zip(start, goal, strict=True)), default=0.0) < 1e-9:
            it.solved += 1
            return (start,)
        world = replace(seg.world, grasp=after.grasp) if seg.held else seg.world
        query = MotionQuery(start, goal, world)
        if self.config.cache and query.key in self.cache:
            it.cached += 1
            it.solved += 1
            return self.cache[query.key]
        budget = min(self.config.query_time, max(0.0, self.config.time_limit - self._elapsed()))
        if budget <= 0:
            return None
        it.tried += 1
        reuse = self.config.cache and query.key not in self._rejected
        result = self.backend.plan(query, budget, resume=self.config.resume, reuse=reuse)
        label = _describe(seg)
        n = len(seg.transitions)
        refused = None
        if result.status is MotionStatus.SOLVED:
            t0 = time.perf_counter()
            refused = self.accept(result.path, world)
            it.motion_time -= time.perf_counter() - t0  # timing's seconds: the plan's timing_time
        if refused is not None:
            return self._refused(seg, query, refused, result.time, it)
        if result.status is MotionStatus.SOLVED:
            it.solved += 1
            self.cache[query.key] = result.path
            self.weights.set_many(seg.transitions, 0.0)
            _change(it, label, "solved", result.time, n, 0.0)
            return result.path
        if result.status is MotionStatus.INVALID:
            it.infeasible += 1
            self.weights.set_many(seg.transitions, math.inf)
            self.diagnostics.append(f"{label}: {result.message}")
            _change(it, label, result.status.value, result.time, n, "inf")
            return None
        it.timed_out += 1
        extra = self._penalise(seg, result.time)
        log.info("%s timed out after %.2f s (%.2f s in all)", label, result.time, result.total_time)
        _change(it, label, result.status.value, result.time, n, extra)
        return None

    def _penalise(self, seg: Segment, spent: float) -> float:
        """A failed segment's transitions (and the action after it) get dearer in proportion
        to the ``spent`` seconds; returns the weight added to each."""
        extra = self.config.penalty * spent / self.config.query_time
        for u, v in (*seg.transitions, seg.after.transition):
            self.weights.add(u, v, extra)
        return extra

    def _refused(self, seg: Segment, query: MotionQuery, why: str, spent: float, it: _Iteration):
        """A solved path the plan's timing refused: re-planned afresh, and dearer meanwhile."""
        self._rejected.add(query.key)
        it.timed_out += 1
        extra = self._penalise(seg, spent)
        label = _describe(seg)
        log.info("%s: path refused by timing: %s", label, why)
        _change(it, label, "refused", spent, len(seg.transitions), extra)
        note = f"{label}: a solved path was planned again: {why}"
        if note not in self.diagnostics:
            self.diagnostics.append(note)


def _change(it: _Iteration, segment: str, status: str, spent: float, n: int, weight) -> None:
    it.change(segment, status, spent, n, weight)


def _describe(seg: Segment) -> str:
    src = "start" if seg.before is None else seg.before.location
    what = f"hold {seg.held}" if seg.held else "move"
    return f"{what} {src} -> {seg.after.location}"
