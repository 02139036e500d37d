"""Planning with several robots acting: the joint abstraction, its search, the joint loop.

The face :func:`ltlmanip.api.plan_problem` calls this when more than one robot acts;
it wires the pieces as ``api`` does for one robot (``docs/two-arms.md``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import TYPE_CHECKING, Literal

if TYPE_CHECKING:
    from ltlmanip.api import PlanOptions
    from ltlmanip.plan import Plan, RunSettings
    from ltlmanip.planning import SearchResult
    from ltlmanip.problem import Problem

JOINT_SEARCHES = ("astar", "dijkstra", "wastar")
"""Searches of the joint product (``--search``)."""


def joint_abstraction(problem: Problem, options: PlanOptions, acting: tuple[str, ...]):
    """The joint abstraction of the scene's robots, ``acting`` among them."""
    from ltlmanip.abstraction import JointAbstraction
    from ltlmanip.errors import UnknownNameError

    if options.cost not in ("makespan", "sum"):
        raise UnknownNameError("cost", options.cost, ("makespan", "sum"))
    style: Literal["manip", "naive"] = "naive" if options.abstraction == "naive" else "manip"
    cost: Literal["makespan", "sum"] = "sum" if options.cost == "sum" else "makespan"
    return JointAbstraction(
        problem.scene, tuple(problem.dfa.propositions), style=style, cost=cost, robots=acting
    )


def joint_search_fn(options: PlanOptions) -> Callable[..., SearchResult]:
    """The joint product search ``options.search`` names, with its options bound."""
    from functools import partial

    from ltlmanip.errors import InputError
    from ltlmanip.planning import joint_search

    if options.search not in JOINT_SEARCHES:
        raise InputError(
            f"--search {options.search} does not search the joint product of several "
            f"robots; use one of {', '.join(JOINT_SEARCHES)}"
        )
    from ltlmanip.planning import JointContext

    mode = {"astar": "astar", "dijkstra": "dijkstra", "wastar": "wastar"}[options.search]
    return partial(
        joint_search,
        mode=mode,  # type: ignore[arg-type]
        weight=options.weight,
        max_memory=options.max_memory,
        context=JointContext(),  # the run's: reused by every search of the loop
    )


def plan_joint(
    problem: Problem,
    options: PlanOptions,
    settings: RunSettings,
    acting: tuple[str, ...],
    backends: dict,
    *,
    progress: Callable | None,
    t0: float,
) -> Plan:
    """Plan with the ``acting`` robots at once (``backends``: robot -> its motion backend,
    every robot of the scene; unused with ``task_only``)."""
    from ltlmanip.abstraction import joint_steps
    from ltlmanip.plan import StepTimer, assemble_joint_plan, joint_task_plan
    from ltlmanip.planning import Weights
    from ltlmanip.synergy import JointLoop, LoopConfig
    from ltlmanip.world import World

    scene = problem.scene
    abstraction = joint_abstraction(problem, options, acting)
    search = joint_search_fn(options)
    settings = replace(settings, robots=acting, cost=options.cost)
    if options.task_only:
        result = search(abstraction, problem.dfa)
        return joint_task_plan(problem, abstraction, result, settings, t0)
    for b in backends.values():
        b.acceleration_limits  # noqa: B018  (a clear error now, not after planning)
    first = next(iter(backends.values()))
    settings = replace(settings, clearance=first.clearance)
    scenes = {name: scene.one_robot(name) for name in backends}
    timer = StepTimer(scenes, backends)
    loop = JointLoop(
        abstraction,
        problem.dfa,
        search,
        Weights(abstraction),
        backends,
        timer,
        replace(
            options.loop or LoopConfig(),
            query_time=settings.query_time,
            time_limit=settings.time_limit,
        ),
        steps_of=joint_steps,
        initial=World.initial((o.name, o.initial) for o in scene.objects),
        progress=progress,
    )
    return assemble_joint_plan(problem, timer, loop.run(), settings, t0)


__all__ = ["JOINT_SEARCHES", "joint_abstraction", "joint_search_fn", "plan_joint"]
