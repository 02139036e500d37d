"""The library entry point: plan a (scene file, spec file) problem.

``ltlmanip plan``, ``compare`` and ``batch`` all go through :func:`plan_files`.
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from ltlmanip.automaton import Dfa
from ltlmanip.errors import UnsatisfiableError
from ltlmanip.ltl import Formula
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
from ltlmanip.planning import SearchResult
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
    from ltlmanip.trajectory import TopP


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


@dataclass(frozen=True)
class Problem:
    """A loaded (scene, spec) pair with its DFA."""

    scene: Scene
    formula: Formula
    """The parsed, co-safe formula (negation normal form)."""
    dfa: Dfa
    """The minimal DFA of the formula."""
    inputs: dict
    """Paths and SHA-256 of the scene and spec files, and the formula text."""


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def load_problem(scene_path: str | Path, spec_path: str | Path) -> Problem:
    """Load and check a scene and a spec: names in the spec must exist in the scene."""
    from ltlmanip.automaton import build_dfa
    from ltlmanip.ltl import check_cosafe, check_names, parse_file
    from ltlmanip.scene import load_scene

    scene_path, spec_path = Path(scene_path), Path(spec_path)
    scene = load_scene(scene_path)
    formula = parse_file(spec_path)
    check_names(formula, [o.name for o in scene.objects], scene.labels, source=str(spec_path))
    formula = check_cosafe(formula)
    dfa = build_dfa(formula)
    inputs = {
        "scene": str(scene_path),
        "scene_sha256": _sha256(scene_path),
        "spec": str(spec_path),
        "spec_sha256": _sha256(spec_path),
        "formula": str(formula),
    }
    return Problem(scene, formula, dfa, inputs)


def first_guide(problem: Problem, *, abstraction: str, search: str) -> SearchResult:
    """The first guide at initial weights, checked; UnsatisfiableError if none exists."""
    from ltlmanip.planning import plan_task

    result = plan_task(
        problem.scene, problem.formula, abstraction=abstraction, search=search, dfa=problem.dfa
    )
    if result.guide is None:
        raise UnsatisfiableError(
            f"{problem.inputs['spec']}: unsatisfiable in this scene {problem.inputs['scene']}: "
            f"the whole reachable product ({result.stats.generated} nodes, {abstraction} "
            "abstraction) has no accepting node"
        )
    return result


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
    from ltlmanip.planning import SEARCHES, Weights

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
    t0 = time.perf_counter()
    if options.task_only:
        return _task_only_plan(problem, options, resolved, t0)
    abstraction = ABSTRACTIONS[options.abstraction](scene, tuple(dfa.propositions))
    search = SEARCHES[options.search]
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
            LoopConfig(query_time=query_time, time_limit=time_limit),
            progress=progress,
        )
        result = loop.run()
        return assemble_plan(problem, abstraction, backend, result, resolved, t0)
    finally:
        if owned:
            backend.close()


def _task_only_plan(problem: Problem, options: PlanOptions, resolved: dict, t0: float) -> Plan:
    result = first_guide(problem, abstraction=options.abstraction, search=options.search)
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
        reasons = "; ".join(result.diagnostics) or "the spec cannot be satisfied in this scene"
        raise UnsatisfiableError(f"{problem.inputs['spec']}: no plan exists: {reasons}")
    names = tuple(backend.joint_names)
    timer = _Timer(problem.scene, backend)
    placements = {o.name: o.initial for o in problem.scene.objects}
    held = None
    actions = []
    for item in result.items:
        if isinstance(item, SolvedSegment):
            seg = item.segment
            kind: ActionKind = "hold" if seg.held else "move"
            source = None if seg.before is None else seg.before.location
            act = PlanAction(
                kind,
                seg.held,
                seg.after.location,
                source,
                timer.segment(names, item.path, seg.world),
                seg.world.placements,
            )
        else:
            a = item.action
            resting = tuple(
                sorted((o, at) for o, at in placements.items() if o not in (held, a.obj))
            )
            manipulation: ActionKind = "grasp" if a.kind == "grasp" else "place"
            before = WorldState(tuple(sorted(placements.items())), held)
            if a.kind == "grasp":
                held = a.obj
                placements.pop(a.obj, None)
            else:
                held = None
                placements[a.obj] = a.location
            after = WorldState(tuple(sorted(placements.items())), held)
            act = PlanAction(
                manipulation,
                a.obj,
                a.location,
                None,
                timer.controller(names, item.path, a, before, after),
                resting,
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
        self.topp: TopP | None = None
        """TOPP-RA for these limits, made when the first motion is timed."""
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
        from ltlmanip.trajectory import Part

        c = len(path) // 2
        grasp = action.kind == "grasp"
        first = self._check(before, **_allowance(grasp, action))
        second = self._check(after, **_allowance(not grasp, action))
        return self._time(names, [Part(tuple(path[: c + 1]), first), Part(tuple(path[c:]), second)])

    def _check(self, world: WorldState, **allowance):
        return lambda Q: self.backend.first_invalid(Q, world, **allowance)

    def _time(self, names, parts) -> Trajectory:
        from ltlmanip.trajectory import time_motion

        t0 = time.perf_counter()
        if self.topp is None:
            from ltlmanip.trajectory import piece_timer

            self.topp = piece_timer(self.limits)
        timed = time_motion(parts, self.limits, topp=self.topp)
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
