"""The synergy loop for several robots: joint guide → coordinated steps → weights → guide.

Each step of a joint guide gives every robot at most one action (a move or
hold, which is one motion query, or a grasp or place, which is one
controller). The robots of a step are planned one after the other, by
priority (path–velocity decomposition, ``docs/two-arms.md``):

- the first robot plans against the others parked where the step starts;
- each next robot plans (or checks its controller) against the earlier ones
  parked where their actions end, and against the later ones where they start;
- the :class:`StepScheduler` times every path under its robot's limits and
  finds the least start delay of each next robot for which the timed
  trajectories do not collide; a delay as long as the earlier robots' actions
  always works (by then they are parked where this robot planned against them).

Objects another robot places in the step count as resting at their new
location for the whole step, and an object another robot grasps as resting
where it was: a superset of what is really there at any instant, so a path
valid in that world is valid whatever the timing inside the step.

What the loop learns: a motion query that times out makes the step dearer,
an invalid one (start or goal in collision) forbids it, a pair without a
controller for a robot is banned for that robot, and a step whose robots
cannot be coordinated in either order is forbidden. Solved steps keep their
initial weight: the weights model time, so the next guide's makespan stays
meaningful (the one-robot loop sets solved segments to 0 instead).
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Protocol

from ltlmanip.planning import SearchResult
from ltlmanip.synergy._iterate import Iteration as _Iteration
from ltlmanip.synergy._iterate import LoopStatus, iterate
from ltlmanip.synergy._loop import LoopConfig, Progress
from ltlmanip.synergy._stats import IterationStats
from ltlmanip.world import (
    Config,
    MotionBackend,
    MotionQuery,
    MotionStatus,
    Parked,
    Preimage,
    PreimageStatus,
    World,
    WorldState,
)

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class RobotMotion:
    """One robot's action in a step, with the path it takes and the world it was checked in."""

    robot: str
    kind: str
    """'move', 'hold', 'grasp' or 'place'."""
    obj: str | None
    source: str | None
    """Where a move/hold starts (None: the robot's start configuration)."""
    location: str
    path: tuple[Config, ...]
    """A motion's validated path, or a controller's pre-image → contact → pre-image."""
    world: WorldState
    """What the robot's action was checked against (the other robots parked in it); a
    controller's world up to its contact."""
    after: WorldState | None = None
    """A controller's world after its contact (None for a motion)."""
    grasp: str | None = None
    held_during: str | None = None
    """The object that moves with the robot during the action (the robot-robot check
    counts a grasped or placed object as held for the whole action)."""


@dataclass(frozen=True)
class SolvedStep:
    """A joint step whose actions are planned and coordinated."""

    index: int
    transition: tuple[int, int]
    motions: tuple[RobotMotion, ...]
    """In priority order."""
    delays: tuple[float, ...]
    """Seconds each motion waits at rest after the step starts (same order)."""


@dataclass(frozen=True)
class JointLoopResult:
    status: LoopStatus
    steps: tuple[SolvedStep, ...]
    """The last guide's steps solved so far (all of them when COMPLETE)."""
    guide: object | None
    iterations: tuple[IterationStats, ...]
    diagnostics: tuple[str, ...]
    task_time: float
    motion_time: float
    banned_pairs: frozenset[tuple[str, str, str]] = frozenset()
    """(robot, object, location) triples banned: no controller for that robot there."""


class StepScheduler(Protocol):
    """Times a step's paths and coordinates them in time (the plan layer implements it)."""

    def refuse(self, motion: RobotMotion) -> str | None:
        """Time ``motion`` now; why its timed trajectory fails the dense check in its world,
        or None when it passes."""
        ...

    def delays(self, motions: Sequence[RobotMotion]) -> tuple[float, ...] | str:
        """Start delays (seconds, one per motion, the first 0) under which the timed motions
        never come closer than the clearance; or why there are none."""
        ...


SearchFn = Callable[..., SearchResult]


class _StepFailed(Exception):
    """A step cannot be done as planned; the weights were updated."""


class JointLoop:
    """One run of the loop over a joint abstraction; ``run()`` returns a :class:`JointLoopResult`.

    ``backends`` maps every robot of the scene to its motion backend; ``steps_of`` turns a
    guide into its :class:`~ltlmanip.planning.JointStep` records.
    """

    def __init__(
        self,
        abstraction,
        dfa,
        search: SearchFn,
        weights,
        backends: dict[str, MotionBackend],
        scheduler: StepScheduler,
        config: LoopConfig,
        *,
        steps_of: Callable,
        initial: World,
        progress: Callable[[Progress], None] | None = None,
    ):
        self.abstraction = abstraction
        self.dfa = dfa
        self.search = search
        self.weights = weights
        self.backends = backends
        self.scheduler = scheduler
        self.config = config
        self.steps_of = steps_of
        self.initial = initial
        self.locations = frozenset(abstraction.layout.location_names)
        self.progress = progress or (lambda p: None)
        self.diagnostics: list[str] = []
        self._banned: set[tuple[str, str, str]] = set()
        self._start = 0.0

    def _elapsed(self) -> float:
        return time.perf_counter() - self._start

    # -- the loop ---------------------------------------------------------------------------
    def run(self) -> JointLoopResult:
        self._start = time.perf_counter()
        done = iterate(self, self._attempt)
        return JointLoopResult(
            status=done.status,
            steps=done.items,
            guide=done.guide,
            iterations=done.iterations,
            diagnostics=tuple(self.diagnostics),
            task_time=done.task_time,
            motion_time=done.motion_time,
            banned_pairs=frozenset(self._banned),
        )

    def _attempt(self, guide, it: _Iteration, iteration: int):
        """Plan and coordinate one guide's steps (:func:`iterate`'s step)."""
        steps = self.steps_of(self.abstraction, guide.nodes)
        self.progress(
            Progress(
                iteration=iteration,
                guide_cost=guide.cost,
                solved=0,
                total=len(steps),
                elapsed=self._elapsed(),
                message="coordinating steps",
            )
        )
        t0 = time.perf_counter()
        solved, done = self._solve(steps, it, iteration, guide.cost)
        it.motion_time = time.perf_counter() - t0
        return tuple(solved), done, len(steps)

    def _solve(self, steps, it: _Iteration, iteration: int, cost: float):
        """Plan the guide's steps in order; stop at the first that fails."""
        grasps = self._grasps_of(steps, it)
        if grasps is None:
            return [], False
        world = self.initial
        configs = {name: tuple(b.start_config) for name, b in self.backends.items()}
        out: list[SolvedStep] = []
        for k in range(len(steps)):
            if self._elapsed() >= self.config.time_limit:
                return out, False
            try:
                solved = self._step(k, steps, world, configs, grasps, it)
            except _StepFailed:
                return out, False
            out.append(solved)
            it.solved += 1
            for m in solved.motions:
                configs[m.robot] = m.path[-1]
                world = world.apply(m.kind, m.obj, m.location, grasp=m.grasp, robot=m.robot)
            self.progress(
                Progress(
                    iteration=iteration,
                    guide_cost=cost,
                    solved=k + 1,
                    total=len(steps),
                    elapsed=self._elapsed(),
                    message=f"step {k + 1}/{len(steps)} coordinated",
                )
            )
        return out, True

    # -- controllers ------------------------------------------------------------------------
    def _grasps_of(self, steps, it: _Iteration) -> dict[tuple[int, str], Preimage] | None:
        """The controller of every grasp and place, keyed by (step, robot).

        A grasp and the place that follows it by the same robot share one grasp that has
        controllers at both ends. Pairs without a controller for a robot are banned for it
        (all at once), and None is returned.
        """
        chosen: dict[tuple[int, str], Preimage] = {}
        missing: list[tuple[str, str, str, str]] = []
        pending: dict[str, tuple[int, str, str]] = {}  # robot -> (step, obj, location) grasped
        carries: list[tuple] = []
        for k, step in enumerate(steps):
            for a in step.actions:
                if a.kind == "grasp":
                    pending[a.robot] = (k, a.obj, a.location)
                elif a.kind == "place":
                    carries.append((a.robot, a.obj, pending.pop(a.robot, None), (k, a.location)))
        carries += [(robot, start[1], start, None) for robot, start in pending.items()]
        for robot, obj, start, end in carries:
            pair = self._carry(robot, obj, start, end, missing)
            if pair is not None:
                chosen.update(pair)
        if missing:
            for robot, obj, loc, reason in dict.fromkeys(missing):
                self._ban(robot, obj, loc, reason, it)
            return None
        return chosen

    def _grasp_names(self, robot: str, obj: str) -> tuple[str, ...]:
        names = tuple(self.backends[robot].grasps(obj))
        return names[:1] if self.config.grasps == "first" else names

    def _carry(self, robot, obj, start, end, missing) -> dict | None:
        """Controllers of one grasp–place of ``robot`` sharing a grasp; None (and the
        missing pairs recorded) when there is none. A place whose grasp came before the
        guide (the robot held the object at the start) is not in this guide's scope."""
        backend = self.backends[robot]
        ends = [e for e in (start, end) if e is not None]
        per_grasp = []
        for g in self._grasp_names(robot, obj):
            pres = [backend.preimage(obj, e[-1], g) for e in ends]
            if all(p.status is PreimageStatus.OK for p in pres):
                return {(e[0], robot): p for e, p in zip(ends, pres, strict=True)}
            per_grasp.append(pres)
        found = False
        for i, e in enumerate(ends):
            if all(p[i].status is not PreimageStatus.OK for p in per_grasp):
                missing.append((robot, obj, e[-1], "; ".join(p[i].reason for p in per_grasp)))
                found = True
        if not found:  # each end has a controller but no grasp serves both
            missing.append((robot, obj, ends[-1][-1], "no grasp has controllers at both ends"))
        return None

    def _ban(self, robot: str, obj: str, location: str, reason: str, it: _Iteration) -> None:
        it.infeasible += 1
        key = (robot, obj, location)
        if key in self._banned:
            return
        self._banned.add(key)
        self.weights.ban_pair(obj, location, robot=robot)
        it.banned += 1
        _change(it, f"{robot}: {obj} at {location}", "banned", 0.0, "inf")
        note = f"({obj}, {location}) banned for {robot}: {reason}"
        if note not in self.diagnostics:
            self.diagnostics.append(note)

    def _goal(self, k: int, steps, a, world: World, grasps, it) -> Preimage:
        """Where a move or hold ends: the pre-image of the object it is going to grasp
        (by the grasp its carry uses) or of the object it holds (by its grasp)."""
        backend = self.backends[a.robot]
        if a.kind == "hold":
            h = world.holding(a.robot)
            assert h is not None, f"{a.robot} holds nothing in a hold"
            pre = backend.preimage(h.obj, a.location, h.grasp)
            obj = h.obj
            names: tuple[str | None, ...] = (h.grasp,)
        else:
            found = [o for o, at in world.placements if at == a.location]
            assert found, f"the abstraction moved {a.robot} to the empty {a.location}"
            obj = found[0]
            nxt = next(
                (
                    grasps.get((j, a.robot))
                    for j in range(k + 1, len(steps))
                    for b in steps[j].actions
                    if b.robot == a.robot and b.kind == "grasp"
                ),
                None,
            )
            if nxt is not None and (nxt.obj, nxt.location) == (obj, a.location):
                return nxt
            names = self._grasp_names(a.robot, obj)
            pre = None
            for g in names:
                pre = backend.preimage(obj, a.location, g)
                if pre.status is PreimageStatus.OK:
                    return pre
        if pre is None or pre.status is not PreimageStatus.OK:
            reason = pre.reason if pre is not None else "no grasp"
            self._ban(a.robot, obj, a.location, reason, it)
            raise _StepFailed
        return pre

    # -- one step ---------------------------------------------------------------------------
    def _step(self, k: int, steps, world: World, configs, grasps, it: _Iteration) -> SolvedStep:
        step = steps[k]
        actions = tuple(step.actions)
        goals = {
            a.robot: self._goal(k, steps, a, world, grasps, it)
            if a.kind in ("move", "hold")
            else grasps[(k, a.robot)]
            for a in actions
        }
        orders = [actions] if len(actions) < 2 else [actions, tuple(reversed(actions))]
        why = ""
        for order in orders:
            found = self._try_order(k, step, order, world, configs, goals, it)
            if isinstance(found, SolvedStep):
                return found
            why = found
        label = _describe(k, actions)
        self.weights.set(*step.transition, math.inf)
        it.infeasible += 1
        _change(it, label, "uncoordinated", 0.0, "inf")
        note = f"{label}: {why}"
        if note not in self.diagnostics:
            self.diagnostics.append(note)
        raise _StepFailed

    def _try_order(self, k, step, order, world: World, configs, goals, it) -> SolvedStep | str:
        """The step with its robots planned in ``order``, or why they cannot be coordinated
        in it (a query that timed out or was invalid updates the weights and raises)."""
        ends: dict[str, Config] = {}
        motions: list[RobotMotion] = []
        for i, a in enumerate(order):
            later = {b.robot for b in order[i + 1 :]}
            others = []
            for name in sorted(self.backends):
                if name == a.robot:
                    continue
                at_end = name in ends and name not in later
                config = ends[name] if at_end else configs[name]
                held = self._held(name, order, world, goals, at_end)
                others.append(Parked(name, config, *held))
            # objects the others place in this step rest at their new place all step long
            rest = dict(world.placements)
            rest.update({b.obj: b.location for b in order if b.kind == "place" and b != a})
            motion = self._act(k, step, a, world, rest, tuple(others), configs, goals, it)
            if isinstance(motion, str):
                return motion
            refused = self.scheduler.refuse(motion)
            if refused is not None:
                return f"{a.robot}'s {a.kind}: {refused}"
            motions.append(motion)
            ends[a.robot] = motion.path[-1]
        delays = self.scheduler.delays(motions)
        if isinstance(delays, str):
            return delays
        return SolvedStep(
            index=k, transition=step.transition, motions=tuple(motions), delays=delays
        )

    def _held(self, name: str, order, world: World, goals, at_end: bool):
        """(object, grasp) robot ``name`` holds at the start or the end of its action."""
        mine = next((a for a in order if a.robot == name), None)
        if at_end and mine is not None and mine.kind == "place":
            return (None, None)
        if at_end and mine is not None and mine.kind == "grasp":
            return (mine.obj, goals[name].grasp)
        h = world.holding(name)
        return (h.obj, h.grasp) if h else (None, None)

    def _act(self, k, step, a, world: World, rest, others, configs, goals, it):
        pre = goals[a.robot]
        h = world.holding(a.robot)

        def view(placements, held, grasp):
            return WorldState(tuple(sorted(placements.items())), held, grasp, others)

        if a.kind == "grasp":
            after = {o: at for o, at in rest.items() if o != a.obj}
            before_w, after_w = view(rest, None, None), view(after, a.obj, pre.grasp)
        elif a.kind == "place":
            after = {**rest, a.obj: a.location}
            before_w, after_w = view(rest, a.obj, pre.grasp), view(after, None, None)
        if a.kind in ("grasp", "place"):
            return RobotMotion(
                robot=a.robot,
                kind=a.kind,
                obj=a.obj,
                source=None,
                location=a.location,
                path=tuple(pre.approach) + tuple(reversed(pre.approach[:-1])),
                world=before_w,
                after=after_w,
                grasp=pre.grasp,
                held_during=a.obj,
            )
        held = h.obj if (a.kind == "hold" and h) else None
        grasp = h.grasp if (a.kind == "hold" and h) else None
        return self._motion(k, step, a, configs[a.robot], pre, view(rest, held, grasp), it)

    def _motion(self, k, step, a, start: Config, pre: Preimage, world, it) -> RobotMotion | str:
        assert pre.config is not None
        goal = tuple(pre.config)
        motion = RobotMotion(
            robot=a.robot,
            kind=a.kind,
            obj=world.held,
            # a start area is no location: the plan says None (the robot's start), as for one
            source=a.source if a.source in self.locations else None,
            location=a.location,
            path=(start,),
            world=world,
            grasp=world.grasp,
            held_during=world.held,
        )
        if max((abs(x - y) for x, y in zip(start, goal, strict=True)), default=0.0) < 1e-9:
            return motion
        budget = min(self.config.query_time, max(0.0, self.config.time_limit - self._elapsed()))
        if budget <= 0:
            raise _StepFailed
        it.tried += 1
        query = MotionQuery(start, goal, world)
        result = self.backends[a.robot].plan(query, budget, resume=self.config.resume)
        label = f"{_describe(k, step.actions)}: {a.robot}"
        if result.status is MotionStatus.SOLVED:
            _change(it, label, "solved", result.time, step.cost)
            return replace(motion, path=tuple(result.path))
        if result.status is MotionStatus.INVALID:  # maybe the others' order: try the other
            _change(it, label, "invalid", result.time, "-")
            return f"{a.robot}: {result.message}"
        it.timed_out += 1
        extra = self.config.penalty * result.time / self.config.query_time
        self.weights.add(*step.transition, extra)
        log.info("%s timed out after %.2f s", label, result.time)
        _change(it, label, "timeout", result.time, extra)
        raise _StepFailed


def _change(it: _Iteration, what: str, status: str, spent: float, weight) -> None:
    it.change(what, status, spent, 1, weight)  # one joint transition


def _describe(k: int, actions) -> str:
    parts = []
    for a in actions:
        where = (
            f"{a.source or 'start'} -> {a.location}" if a.kind in ("move", "hold") else a.location
        )
        what = f"{a.kind} {a.obj}" if a.obj else a.kind
        parts.append(f"{a.robot} {what} {where}")
    return f"step {k + 1} ({'; '.join(parts)})"
