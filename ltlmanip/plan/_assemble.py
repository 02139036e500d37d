"""From what the synergy loop (or the first search) found to a :class:`Plan`.

The world is stepped through the actions with :meth:`ltlmanip.world.World.apply`,
the one rule that the validator and the physics replay use too.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from ltlmanip.plan._model import (
    ActionKind,
    Plan,
    PlanAction,
    PlanStatus,
    Totals,
    group_steps,
)
from ltlmanip.plan._schedule import StepTimer, delayed
from ltlmanip.plan._timer import MotionTimer
from ltlmanip.synergy import (
    IterationStats,
    JointLoopResult,
    LoopConfig,
    LoopResult,
    LoopStatus,
    SolvedSegment,
)
from ltlmanip.world import SOLE_ROBOT, World

if TYPE_CHECKING:
    from ltlmanip.planning import SearchResult
    from ltlmanip.problem import Problem


@dataclass(frozen=True)
class RunSettings:
    """The options of one run as resolved against the scene's ``[planner]`` (``plan.options``)."""

    abstraction: str
    """Abstraction registry name."""
    search: str
    """Product-search registry name."""
    planner: str
    """OMPL geometric planner name."""
    seed: int
    """Seed of the motion planner's random number generator."""
    query_time: float
    """Seconds per motion-query attempt."""
    time_limit: float
    """Global time limit in seconds."""
    task_only: bool
    """Only the first guide was computed."""
    clearance: float
    """Metres kept in free motion (the validator checks the plan's trajectories with it)."""
    switches: LoopConfig | None = None
    """The loop's switches when the caller gave them (recorded only then)."""
    robots: tuple[str, ...] = ()
    """Several robots: those that act (recorded only then)."""
    cost: str | None = None
    """Several robots: what the joint search minimises, 'makespan' or 'sum'."""

    def options(self, limits: dict | None = None) -> dict:
        """``plan.options``: these settings, then the ``limits`` every trajectory respects."""
        out: dict[str, object] = {
            "abstraction": self.abstraction,
            "search": self.search,
            "planner": self.planner,
            "seed": self.seed,
            "query_time": self.query_time,
            "time_limit": self.time_limit,
            "task_only": self.task_only,
            "clearance": self.clearance,
        }
        if self.switches is not None:
            s = self.switches
            out.update(cache=s.cache, resume=s.resume, learn=s.learn, grasps=s.grasps)
        if self.robots:
            out.update(robots=list(self.robots), cost=self.cost)
        if limits is not None:
            out["limits"] = limits
        return out


def task_only_plan(
    problem: Problem, result: SearchResult, settings: RunSettings, t0: float
) -> Plan:
    """The first guide as a plan without trajectories."""
    guide = result.guide
    assert guide is not None
    world = World.initial((o.name, o.initial) for o in problem.scene.objects)
    actions = []
    for a in guide.actions:
        actions.append(
            PlanAction(
                kind=a.kind,
                obj=a.obj,
                location=a.location,
                source=a.source,
                trajectory=None,
                placements=_resting(world, a.kind, a.obj),
            )
        )
        world = world.apply(a.kind, a.obj, a.location)
    return _guide_plan(problem, result, settings, t0, actions, (SOLE_ROBOT,))


def _guide_plan(
    problem: Problem,
    result: SearchResult,
    settings: RunSettings,
    t0: float,
    actions: list[PlanAction],
    robots: tuple[str, ...],
) -> Plan:
    """A task-only plan of ``actions`` (a first guide's), with its one iteration's figures."""
    guide, stats = result.guide, result.stats
    assert guide is not None
    iteration = IterationStats(
        iteration=1,
        guide_cost=guide.cost,
        generated=stats.generated,
        expanded=stats.expanded,
        task_time=stats.time,
        motion_time=0.0,
        segments=0,
        tried=0,
        solved=0,
        timed_out=0,
        cached=0,
        infeasible=0,
    )
    word, run = replay_word(problem, actions)
    totals = Totals(
        dfa_size=problem.dfa.size,
        generated=stats.generated,
        task_time=stats.time,
        motion_time=0.0,
        iterations=1,
        wall_time=time.perf_counter() - t0,
    )
    return Plan(
        status=PlanStatus.TASK_ONLY,
        inputs=problem.inputs,
        options=settings.options(),
        actions=tuple(actions),
        word=word,
        dfa_run=run,
        iterations=(iteration,),
        totals=totals,
        robots=robots,
    )


def assemble_plan(
    problem: Problem,
    timer: MotionTimer,
    result: LoopResult,
    settings: RunSettings,
    t0: float,
) -> Plan:
    """Turn the loop's result into a :class:`Plan` timed by ``timer`` (the one the loop
    checked its segments with; NoPlanError when there is no plan)."""
    if result.status is LoopStatus.NO_PLAN:
        raise _no_plan(problem, result)
    scene = problem.scene
    world = World.initial((o.name, o.initial) for o in scene.objects)
    actions = []
    for item in result.items:
        if isinstance(item, SolvedSegment):
            actions.append(_motion(item, world, timer))
            continue
        a = item.action
        after = world.apply(a.kind, a.obj, a.location, grasp=item.grasp)
        trajectory = timer.controller(item.path, a, world.view(), after.view())
        kind: ActionKind = "grasp" if a.kind == "grasp" else "place"
        actions.append(
            PlanAction(
                kind=kind,
                obj=a.obj,
                location=a.location,
                source=None,
                trajectory=trajectory,
                placements=_resting(world, a.kind, a.obj),
                grasp=item.grasp,
            )
        )
        world = after
    return _motion_plan(problem, timer, result, settings, t0, actions, (SOLE_ROBOT,))


def _motion_plan(
    problem: Problem,
    timer: MotionTimer | StepTimer,
    result: LoopResult | JointLoopResult,
    settings: RunSettings,
    t0: float,
    actions: list[PlanAction],
    robots: tuple[str, ...],
) -> Plan:
    """The plan of a loop's timed ``actions``: word, status, totals, diagnostics."""
    word, run = replay_word(problem, actions)
    status = PlanStatus.COMPLETE if result.status is LoopStatus.COMPLETE else PlanStatus.PARTIAL
    totals = Totals(
        dfa_size=problem.dfa.size,
        generated=sum(it.generated for it in result.iterations),
        task_time=result.task_time,
        motion_time=result.motion_time,
        iterations=len(result.iterations),
        wall_time=time.perf_counter() - t0,
        timing_time=timer.seconds,
    )
    diagnostics = result.diagnostics
    if timer.corners:
        diagnostics += (
            f"smoothing would have left the free space near {timer.corners} waypoint(s): "
            "the robot stops there and follows the validated polyline",
        )
    return Plan(
        status=status,
        inputs=problem.inputs,
        options=settings.options(timer.limits_record()),
        actions=tuple(actions),
        word=word,
        dfa_run=run,
        iterations=result.iterations,
        totals=totals,
        diagnostics=diagnostics,
        robots=robots,
    )


def _resting(world: World, kind: str, obj: str | None) -> tuple[tuple[str, str], ...]:
    """``PlanAction.placements``: the objects at rest during the action (a grasp's or
    place's own object is in transit)."""
    if kind in ("grasp", "place"):
        return tuple(o for o in world.placements if o[0] != obj)
    return world.placements


def _motion(item: SolvedSegment, world: World, timer: MotionTimer) -> PlanAction:
    """A move or hold of the plan: the segment's path timed in the world it was planned in."""
    seg = item.segment
    held = world.holding()
    grasp = held.grasp if seg.held and held is not None else None
    kind: ActionKind = "hold" if seg.held else "move"
    return PlanAction(
        kind=kind,
        obj=seg.held,
        location=seg.after.location,
        source=None if seg.before is None else seg.before.location,
        # the world the loop planned this segment in: a held object by its chosen grasp
        trajectory=timer.segment(item.path, replace(seg.world, grasp=grasp)),
        placements=seg.world.placements,
        grasp=grasp,
    )


def _no_plan(problem: Problem, result: LoopResult | JointLoopResult):
    from ltlmanip.errors import NoPlanError

    reasons = "; ".join(result.diagnostics) or "the spec cannot be satisfied in this scene"
    banned = tuple(sorted(result.banned_pairs))
    pairs = ", ".join(f"({', '.join(t)})" for t in banned)
    what = (
        "(robot, object, location) triples"
        if banned and len(banned[0]) == 3
        else ("(object, location) pairs")
    )
    found = f" ({len(banned)} {what} banned: {pairs})" if banned else ""
    return NoPlanError(
        f"{problem.inputs['spec']}: no plan exists after {len(result.iterations)} "
        f"iterations{found}: {reasons}",
        iterations=result.iterations,
        banned_pairs=banned,
    )


def replay_word(
    problem: Problem, actions: Sequence[PlanAction]
) -> tuple[tuple[tuple[str, ...], ...], tuple[int, ...]]:
    """The word (a letter at the start and after each step: each action of one robot, each
    joint step of several) and the DFA's run on it."""
    scene, dfa = problem.scene, problem.dfa
    world = World.initial((o.name, o.initial) for o in scene.objects)
    letters = [world.letter(scene, dfa.propositions)]
    for group in group_steps(actions):
        for act in group:
            world = world.apply(act.kind, act.obj, act.location, grasp=act.grasp, robot=act.robot)
        letters.append(world.letter(scene, dfa.propositions))
    run, z = [], dfa.initial
    for letter in letters:
        z = dfa.step(z, letter)
        run.append(z)
    return tuple(letters), tuple(run)


def joint_task_plan(
    problem: Problem, abstraction, result: SearchResult, settings: RunSettings, t0: float
) -> Plan:
    """The first joint guide as a plan without trajectories: each step's actions."""
    from ltlmanip.abstraction import joint_steps
    from ltlmanip.errors import UnsatisfiableError

    guide, stats = result.guide, result.stats
    if guide is None:
        raise UnsatisfiableError(
            f"{problem.inputs['spec']}: unsatisfiable in this scene {problem.inputs['scene']}: "
            f"the whole reachable joint product ({stats.generated} nodes) has no accepting node"
        )
    world = World.initial((o.name, o.initial) for o in problem.scene.objects)
    locations = {loc.name for loc in problem.scene.locations}
    actions = []
    for k, step in enumerate(joint_steps(abstraction, guide.nodes)):
        after = world
        for a in step.actions:
            actions.append(
                PlanAction(
                    kind=a.kind,
                    obj=a.obj,
                    location=a.location,
                    source=a.source if a.source in locations else None,
                    trajectory=None,
                    placements=_resting(world, a.kind, a.obj),
                    robot=a.robot,
                    step=k,
                )
            )
            after = after.apply(a.kind, a.obj, a.location, robot=a.robot)
        world = after
    return _guide_plan(problem, result, settings, t0, actions, problem.scene.robot_names)


def assemble_joint_plan(
    problem: Problem,
    timer: StepTimer,
    result: JointLoopResult,
    settings: RunSettings,
    t0: float,
) -> Plan:
    """A several-robot plan from the joint loop's steps, each robot's trajectory timed by
    ``timer`` (the one the loop coordinated the steps with) and delayed as coordinated."""
    if result.status is LoopStatus.NO_PLAN:
        raise _no_plan(problem, result)
    scene = problem.scene
    world = World.initial((o.name, o.initial) for o in scene.objects)
    actions = []
    for step in result.steps:
        after = world
        for motion, delay in zip(step.motions, step.delays, strict=True):
            kind: ActionKind = motion.kind  # type: ignore[assignment]
            actions.append(
                PlanAction(
                    kind=kind,
                    obj=motion.obj,
                    location=motion.location,
                    source=motion.source,
                    trajectory=delayed(timer.trajectory(motion), delay),
                    placements=_resting(world, motion.kind, motion.obj),
                    grasp=motion.grasp,
                    robot=motion.robot,
                    step=step.index,
                )
            )
            after = after.apply(
                motion.kind, motion.obj, motion.location, grasp=motion.grasp, robot=motion.robot
            )
        world = after
    return _motion_plan(problem, timer, result, settings, t0, actions, scene.robot_names)
