"""The library entry point: plan a (scene file, spec file) problem.

``ltlmanip plan``, ``compare`` and ``batch`` all go through :func:`plan_files`.
Loading a problem and its first guide live in :mod:`ltlmanip.problem`
(re-exported here), so commands that only search do not import the loop.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from ltlmanip.plan import (
    ActionKind,
    IterationStats,
    Plan,
    PlanAction,
    PlanStatus,
    Totals,
    Trajectory,
    letter_of,
)
from ltlmanip.planning import DEFAULT_MAX_MEMORY
from ltlmanip.problem import Problem, first_guide, load_problem
from ltlmanip.scene import Scene
from ltlmanip.synergy import (
    LoopConfig,
    LoopResult,
    LoopStatus,
    MotionBackend,
    SolvedSegment,
    SynergyLoop,
    WorldState,
    world_of,
)

if TYPE_CHECKING:
    from ltlmanip.trajectory import PieceMemo


@dataclass(frozen=True)
class PlanOptions:
    """Options of one planning run; None means 'the scene's [planner] setting'."""

    abstraction: str = "manip"
    """Abstraction registry name: 'manip' or 'naive'."""
    search: str = "astar"
    """Product-search registry name."""
    planner: str | None = None
    """OMPL geometric planner name (scene default: KPIECE1)."""
    query_time: float | None = None
    """Seconds per motion-query attempt."""
    time_limit: float | None = None
    """Global time limit in seconds."""
    seed: int = 0
    """Seed for the motion planner's random number generator."""
    task_only: bool = False
    """Compute only the first guide (no motion planning)."""
    weight: float | None = None
    """Bound of ``search='wastar'``: guides cost at most this x the minimum (default 2)."""
    max_memory: float | None = DEFAULT_MAX_MEMORY
    """Memory budget of each product search in bytes (None: no limit)."""
    loop: LoopConfig | None = None
    """Loop switches (cache, resume, learn, grasps; see :class:`LoopConfig`); None: the
    defaults. Its budgets are replaced by ``query_time`` / ``time_limit`` as resolved."""


def open_backend(problem: Problem, options: PlanOptions = PlanOptions()) -> MotionBackend:
    """The scene's motion backend with the options' planner and seed (close it after use)."""
    scene = problem.scene
    if scene.robot is None:
        from ltlmanip.errors import SceneError

        raise SceneError(scene.path or scene.name, "robot", "no [robot]; use --task-only")
    from ltlmanip.motion import build_backend

    return build_backend(scene, planner=options.planner or scene.planner.planner, seed=options.seed)


def plan_files(
    scene_path: str | Path,
    spec_path: str | Path,
    options: PlanOptions = PlanOptions(),
    *,
    progress: Callable | None = None,
) -> Plan:
    """Plan a problem given as files. Raises UnsatisfiableError when no plan exists.

    A run that hits the time limit returns a plan with status PARTIAL.
    """
    return plan_problem(load_problem(scene_path, spec_path), options, progress=progress)


def plan_problem(
    problem: Problem,
    options: PlanOptions,
    *,
    progress: Callable | None = None,
    backend: MotionBackend | None = None,
) -> Plan:
    """Plan a loaded problem (see :func:`plan_files`).

    ``backend`` is the scene's motion backend if the caller already has one (it
    is left open); by default one is built for this run and closed after it.
    """
    from ltlmanip.abstraction import ABSTRACTIONS
    from ltlmanip.errors import UnknownNameError
    from ltlmanip.planning import SEARCHES, Weights, bind_search

    if options.abstraction not in ABSTRACTIONS:
        raise UnknownNameError("abstraction", options.abstraction, ABSTRACTIONS)
    if options.search not in SEARCHES:
        raise UnknownNameError("search", options.search, SEARCHES)
    scene, dfa = problem.scene, problem.dfa
    settings = scene.planner
    planner = options.planner or settings.planner
    query_time = options.query_time or settings.query_time
    time_limit = options.time_limit or settings.time_limit
    resolved: dict[str, object] = {
        "abstraction": options.abstraction,
        "search": options.search,
        "planner": planner,
        "seed": options.seed,
        "query_time": query_time,
        "time_limit": time_limit,
        "task_only": options.task_only,
    }
    if options.loop is not None:  # recorded only when a switch was given
        switches = options.loop
        resolved.update(
            cache=switches.cache,
            resume=switches.resume,
            learn=switches.learn,
            grasps=switches.grasps,
        )
    t0 = time.perf_counter()
    if options.task_only:
        return _task_only_plan(problem, options, resolved, t0)
    abstraction = ABSTRACTIONS[options.abstraction](scene, tuple(dfa.propositions))
    # the run owns its search context: built here, gone with the run
    search = bind_search(options.search, weight=options.weight, max_memory=options.max_memory)
    owned = backend is None
    if backend is None:
        backend = open_backend(problem, options)
    try:
        backend.acceleration_limits  # noqa: B018  (a clear error now, not after planning)
        loop = SynergyLoop(
            abstraction,
            dfa,
            search,
            Weights(abstraction),
            backend,
            replace(options.loop or LoopConfig(), query_time=query_time, time_limit=time_limit),
            progress=progress,
        )
        result = loop.run()
        return assemble_plan(problem, abstraction, backend, result, resolved, t0)
    finally:
        if owned:
            backend.close()


def _task_only_plan(problem: Problem, options: PlanOptions, resolved: dict, t0: float) -> Plan:
    result = first_guide(
        problem,
        abstraction=options.abstraction,
        search=options.search,
        weight=options.weight,
        max_memory=options.max_memory,
    )
    guide, stats = result.guide, result.stats
    assert guide is not None
    it = IterationStats(
        1, guide.cost, stats.generated, stats.expanded, stats.time, 0.0, 0, 0, 0, 0, 0, 0
    )
    names = tuple(o.name for o in problem.scene.objects)
    actions = tuple(
        PlanAction(
            a.kind,
            a.obj,
            a.location,
            a.source,
            None,
            world_of(names, guide.states[a.start]).placements,
        )
        for a in guide.actions
    )
    word, run = _replay_word(problem, actions)
    return Plan(
        PlanStatus.TASK_ONLY,
        problem.inputs,
        resolved,
        actions,
        word,
        run,
        (it,),
        Totals(problem.dfa.size, stats.generated, stats.time, 0.0, 1, time.perf_counter() - t0),
    )


def assemble_plan(problem, abstraction, backend, result: LoopResult, resolved, t0) -> Plan:
    """Turn the loop's result into a :class:`Plan` (raises UnsatisfiableError for no plan)."""
    if result.status is LoopStatus.NO_PLAN:
        from ltlmanip.errors import NoPlanError

        reasons = "; ".join(result.diagnostics) or "the spec cannot be satisfied in this scene"
        banned = tuple(sorted(result.banned_pairs))
        pairs = ", ".join(f"({o}, {loc})" for o, loc in banned)
        found = f" ({len(banned)} (object, location) pairs banned: {pairs})" if banned else ""
        raise NoPlanError(
            f"{problem.inputs['spec']}: no plan exists after {len(result.iterations)} "
            f"iterations{found}: {reasons}",
            iterations=result.iterations,
            banned_pairs=banned,
        )
    names = tuple(backend.joint_names)
    timer = _Timer(problem.scene, backend)
    placements = {o.name: o.initial for o in problem.scene.objects}
    held = held_grasp = None
    actions = []
    for item in result.items:
        if isinstance(item, SolvedSegment):
            seg = item.segment
            kind: ActionKind = "hold" if seg.held else "move"
            source = None if seg.before is None else seg.before.location
            # the world the loop planned this segment in: a held object by its chosen grasp
            world = replace(seg.world, grasp=held_grasp) if seg.held else seg.world
            act = PlanAction(
                kind,
                seg.held,
                seg.after.location,
                source,
                timer.segment(names, item.path, world),
                seg.world.placements,
                grasp=held_grasp if seg.held else None,
            )
        else:
            a = item.action
            resting = tuple(
                sorted((o, at) for o, at in placements.items() if o not in (held, a.obj))
            )
            manipulation: ActionKind = "grasp" if a.kind == "grasp" else "place"
            before = WorldState(
                tuple(sorted(placements.items())), held, held_grasp if held else None
            )
            if a.kind == "grasp":
                held, held_grasp = a.obj, item.grasp
                placements.pop(a.obj, None)
            else:
                held = None
                placements[a.obj] = a.location
            after = WorldState(
                tuple(sorted(placements.items())), held, held_grasp if held else None
            )
            act = PlanAction(
                manipulation,
                a.obj,
                a.location,
                None,
                timer.controller(names, item.path, a, before, after),
                resting,
                grasp=item.grasp,
            )
        actions.append(act)
    word, run = _replay_word(problem, actions)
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
    limits = timer.limits
    resolved = {
        **resolved,
        "limits": {  # what every trajectory respects: URDF/scene limits times the scales
            "lower": list(limits.lower),
            "upper": list(limits.upper),
            "velocity": list(limits.velocity),
            "acceleration": list(limits.acceleration),
            "velocity_scale": problem.scene.robot.velocity_scale,
            "acceleration_scale": problem.scene.robot.acceleration_scale,
        },
    }
    return Plan(
        status,
        problem.inputs,
        resolved,
        tuple(actions),
        word,
        run,
        result.iterations,
        totals,
        diagnostics,
    )


class _Timer:
    """Times each motion of a plan under the scene's limits, checked by the backend."""

    def __init__(self, scene: Scene, backend: MotionBackend):
        from ltlmanip.trajectory import Limits

        robot = scene.robot
        assert robot is not None
        self.backend = backend
        self.limits = Limits.scaled(
            backend.velocity_limits,
            backend.acceleration_limits,
            backend.joint_limits,
            velocity_scale=robot.velocity_scale,
            acceleration_scale=robot.acceleration_scale,
        )
        self.memo: PieceMemo | None = None  # the plan's pieces (made when a motion is first timed)
        self.seconds = 0.0
        """Wall time spent timing and re-checking (s)."""
        self.corners = 0
        """Waypoints where smoothing fell back to a stop."""

    def segment(self, names, path, world: WorldState) -> Trajectory:
        from ltlmanip.trajectory import Part

        if not path:  # an unsolved segment of a partial plan
            return Trajectory(names, (), ())
        # the loop checked every edge of this path densely in this world
        return self._time(names, [Part(tuple(path), self._check(world), validated=True)])

    def controller(self, names, path, action, before: WorldState, after: WorldState):
        """Grasp/place: stop at the contact (the middle waypoint); touches as validated.

        The approach was checked with the manipulated object alone, so all of it is re-checked.
        """

        c = len(path) // 2
        grasp = action.kind == "grasp"
        first, second = _allowance(grasp, action), _allowance(not grasp, action)
        return self._time(
            names,
            [self._part(path[: c + 1], before, first), self._part(path[c:], after, second)],
        )

    def _part(self, waypoints, world: WorldState, allowance: dict):
        """A part re-checked in full in ``world`` with ``allowance`` (its identity)."""
        from ltlmanip.trajectory import Part

        check = self._check(world, **allowance)
        return Part(tuple(waypoints), check, world=(world, *sorted(allowance.items())))

    def _check(self, world: WorldState, **allowance):
        return lambda Q: self.backend.first_invalid(Q, world, **allowance)

    def _time(self, names, parts) -> Trajectory:
        from ltlmanip.trajectory import time_motion

        t0 = time.perf_counter()
        if self.memo is None:
            from ltlmanip.trajectory import PieceMemo, piece_timer

            self.memo = PieceMemo(piece_timer(self.limits), self.limits)
        timed = time_motion(parts, self.limits, memo=self.memo)
        self.seconds += time.perf_counter() - t0
        self.corners += timed.corners
        p = timed.points
        return Trajectory(
            names,
            tuple(map(tuple, p.q.tolist())),
            tuple(p.t.tolist()),
            tuple(map(tuple, p.v.tolist())),
            tuple(map(tuple, p.a.tolist())),
        )


def _allowance(resting: bool, action) -> dict:
    """What a grasp/place may touch: the object at rest, or the held object its support."""
    if resting:
        return {"touches": action.obj}
    return {"support": action.location}


def _replay_word(problem, actions):
    scene, dfa = problem.scene, problem.dfa
    placements = {o.name: o.initial for o in scene.objects}
    letters = [letter_of(scene, dfa.propositions, placements)]
    for act in actions:
        if act.kind == "grasp":
            placements.pop(act.obj, None)
        elif act.kind == "place":
            placements[act.obj] = act.location
        letters.append(letter_of(scene, dfa.propositions, placements))
    run, z = [], dfa.initial
    for letter in letters:
        z = dfa.step(z, letter)
        run.append(z)
    return tuple(letters), tuple(run)
