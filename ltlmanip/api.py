"""The library entry point: plan a (scene file, spec file) problem.

A thin face: it wires the scene, the spec, the motion backend and the synergy
loop; the plan is assembled in :mod:`ltlmanip.plan`. ``ltlmanip plan``,
``compare`` and ``batch`` all go through :func:`plan_problem`. Loading a
problem and its first guide live in :mod:`ltlmanip.problem` (re-exported
here), so commands that only search do not import the loop.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING

from ltlmanip.planning import DEFAULT_MAX_MEMORY
from ltlmanip.problem import Problem, first_guide, load_problem
from ltlmanip.scene import SOLE_ROBOT

if TYPE_CHECKING:
    from ltlmanip.plan import Plan, RunSettings
    from ltlmanip.synergy import LoopConfig
    from ltlmanip.world import MotionBackend

__all__ = [
    "PlanOptions",
    "Problem",
    "acting_robots",
    "first_guide",
    "load_problem",
    "open_backend",
    "open_backends",
    "plan_files",
    "plan_problem",
]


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
    clearance: float | None = None
    """Metres kept between the robot (and what it holds) and everything else in free
    motion (None: the scene's ``[planner] clearance``)."""
    loop: LoopConfig | None = None
    """Loop switches (cache, resume, learn, grasps; see :class:`LoopConfig`); None: the
    defaults. Its budgets are replaced by ``query_time`` / ``time_limit`` as resolved."""
    robots: tuple[str, ...] | None = None
    """The robots that act (None: all of the scene's); the others stay parked at their
    start configurations."""
    cost: str = "makespan"
    """Several robots: what the joint search minimises, 'makespan' (a step costs its
    longest action) or 'sum' (a step costs all its actions)."""


def acting_robots(problem: Problem, options: PlanOptions) -> tuple[str, ...]:
    """The robots that act in this run (``options.robots``, checked against the scene)."""
    from ltlmanip.errors import InputError, UnknownNameError

    names = problem.scene.robot_names or (SOLE_ROBOT,)  # a task-only scene has no robot
    if options.robots is None:
        return names
    for name in options.robots:
        if name not in names:
            raise UnknownNameError("robot", name, names, where="--robots")
    if len(set(options.robots)) != len(options.robots) or not options.robots:
        raise InputError(f"--robots must name distinct robots of the scene: {', '.join(names)}")
    return tuple(n for n in names if n in options.robots)


def open_backends(
    problem: Problem, options: PlanOptions = PlanOptions(), *, compiled: bool = True
) -> dict[str, MotionBackend]:
    """A motion backend per robot, by name (close each after use).

    One acting robot of several: its backend alone, the others parked at their start
    configurations in every check it makes. ``compiled`` False: the backends' checks
    compute FK with numpy (the same numbers; a process that only validates never loads
    numba, see :func:`~ltlmanip.motion.build_backend`).
    """
    scene = problem.scene
    if scene.robot is None:
        from ltlmanip.errors import SceneError

        raise SceneError(scene.path or scene.name, "robot", "no [robot]; use --task-only")
    from ltlmanip.motion import build_backend

    acting = acting_robots(problem, options)
    build = partial(
        build_backend,
        scene,
        planner=options.planner or scene.planner.planner,
        seed=options.seed,
        clearance=options.clearance,
        compiled=compiled,
    )
    if len(scene.robots) == 1:
        return {acting[0]: build()}
    if len(acting) == 1:
        return {acting[0]: build(robot=acting[0], parked="start")}
    out: dict[str, MotionBackend] = {}
    try:
        for name in scene.robot_names:
            out[name] = build(robot=name)
    except BaseException:
        for b in out.values():
            b.close()
        raise
    return out


def open_backend(problem: Problem, options: PlanOptions = PlanOptions()) -> MotionBackend:
    """The scene's motion backend with the options' planner and seed (close it after use)."""
    scene = problem.scene
    if scene.robot is None:
        from ltlmanip.errors import SceneError

        raise SceneError(scene.path or scene.name, "robot", "no [robot]; use --task-only")
    from ltlmanip.motion import build_backend

    return build_backend(
        scene,
        planner=options.planner or scene.planner.planner,
        seed=options.seed,
        clearance=options.clearance,
    )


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
    backend: MotionBackend | Mapping[str, MotionBackend] | None = None,
) -> Plan:
    """Plan a loaded problem (see :func:`plan_files`).

    ``backend`` is the scene's motion backend if the caller already has one, or one per
    robot by name (:func:`open_backends`; they are left open); by default they are built
    for this run and closed after it.
    """
    from ltlmanip.abstraction import ABSTRACTIONS
    from ltlmanip.errors import UnknownNameError
    from ltlmanip.planning import SEARCHES, Weights, bind_search

    if options.abstraction not in ABSTRACTIONS:
        raise UnknownNameError("abstraction", options.abstraction, ABSTRACTIONS)
    if options.search not in SEARCHES:
        raise UnknownNameError("search", options.search, SEARCHES)
    t0 = time.perf_counter()
    settings = _settings(problem, options)
    acting = acting_robots(problem, options)
    if len(acting) > 1:
        from ltlmanip._joint_api import plan_joint

        given = dict(backend) if isinstance(backend, Mapping) else None
        backends = given if given is not None else open_backends(problem, options)
        try:
            return plan_joint(
                problem, options, settings, acting, backends, progress=progress, t0=t0
            )
        finally:
            if given is None:
                for b in backends.values():
                    b.close()
    if isinstance(backend, Mapping):
        backend = backend[acting[0]]
    full = problem
    if len(problem.scene.robots) > 1:  # one robot acts, the others stay parked
        problem = replace(problem, scene=problem.scene.one_robot(acting[0]))
    if options.task_only:
        from ltlmanip.plan import task_only_plan

        result = first_guide(
            problem,
            abstraction=options.abstraction,
            search=options.search,
            weight=options.weight,
            max_memory=options.max_memory,
        )
        plan = task_only_plan(problem, result, settings, t0)
        return plan if acting[0] == SOLE_ROBOT else _acted_by(plan, acting[0])
    from ltlmanip.plan import MotionTimer, assemble_plan
    from ltlmanip.synergy import LoopConfig, SynergyLoop

    abstraction = ABSTRACTIONS[options.abstraction](problem.scene, tuple(problem.dfa.propositions))
    # the run owns its search context: built here, gone with the run
    search = bind_search(options.search, weight=options.weight, max_memory=options.max_memory)
    owned = backend is None
    if backend is None:
        backend = open_backends(full, options)[acting[0]]
    try:
        backend.acceleration_limits  # noqa: B018  (a clear error now, not after planning)
        settings = replace(settings, clearance=backend.clearance)  # a given backend's own
        # the loop times each segment it solves, so the plan's trajectories pass validation
        timer = MotionTimer(problem.scene, backend)
        loop = SynergyLoop(
            abstraction,
            problem.dfa,
            search,
            Weights(abstraction),
            backend,
            replace(
                options.loop or LoopConfig(),
                query_time=settings.query_time,
                time_limit=settings.time_limit,
            ),
            progress=progress,
            accept=timer.accept,
        )
        plan = assemble_plan(problem, timer, loop.run(), settings, t0)
        return plan if acting[0] == SOLE_ROBOT else _acted_by(plan, acting[0])
    finally:
        if owned:
            backend.close()


def _acted_by(plan: Plan, robot: str) -> Plan:
    """A one-robot plan of a several-robot scene: its actions done by ``robot``."""
    actions = tuple(replace(a, robot=robot) for a in plan.actions)
    return replace(plan, actions=actions, robots=(robot,))


def _settings(problem: Problem, options: PlanOptions) -> RunSettings:
    """The options with the scene's ``[planner]`` filling in what they leave open."""
    from ltlmanip.plan import RunSettings

    scene_settings = problem.scene.planner
    return RunSettings(
        abstraction=options.abstraction,
        search=options.search,
        planner=options.planner or scene_settings.planner,
        seed=options.seed,
        query_time=options.query_time or scene_settings.query_time,
        time_limit=options.time_limit or scene_settings.time_limit,
        task_only=options.task_only,
        clearance=scene_settings.clearance if options.clearance is None else options.clearance,
        switches=options.loop,
    )
