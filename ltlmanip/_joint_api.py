"""Planning with several robots acting: the joint abstraction, its search, the joint loop.

The face :func:`ltlmanip.api.plan_problem` calls this when more than one robot acts;
it wires the pieces as ``api`` does for one robot (``docs/two-arms.md``).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Literal, Protocol

from ltlmanip.abstraction import Stance

if TYPE_CHECKING:
    from ltlmanip.plan import Plan, RunSettings
    from ltlmanip.planning import SearchResult
    from ltlmanip.problem import Problem

JOINT_SEARCHES = ("astar", "dijkstra", "wastar")
"""Searches of the joint product (``--search``)."""


class PlanOptions(Protocol):
    """What a joint run reads of :class:`ltlmanip.api.PlanOptions` (the face above this)."""

    @property
    def abstraction(self) -> str: ...
    @property
    def search(self) -> str: ...
    @property
    def weight(self) -> float | None: ...
    @property
    def max_memory(self) -> float | None: ...
    @property
    def cost(self) -> str: ...
    @property
    def task_only(self) -> bool: ...
    @property
    def loop(self): ...


def joint_abstraction(
    problem: Problem,
    options: PlanOptions,
    acting: tuple[str, ...],
    stances: Stances | None = None,
):
    """The joint abstraction of the scene's robots, ``acting`` among them; with
    ``stances`` (:func:`stances_of`), it never puts robots where they cannot be."""
    from ltlmanip.abstraction import JointAbstraction
    from ltlmanip.errors import UnknownNameError

    if options.cost not in ("makespan", "sum"):
        raise UnknownNameError("cost", options.cost, ("makespan", "sum"))
    style: Literal["manip", "naive"] = "naive" if options.abstraction == "naive" else "manip"
    cost: Literal["makespan", "sum"] = "sum" if options.cost == "sum" else "makespan"
    return JointAbstraction(
        problem.scene,
        tuple(problem.dfa.propositions),
        style=style,
        cost=cost,
        robots=acting,
        apart=stances.apart if stances is not None else (),
        unreachable=stances.unreachable if stances is not None else (),
    )


@dataclass(frozen=True)
class Stances:
    """What the robots' pre-images say before any search: where each robot has no controller,
    and which of their rest configurations collide with each other."""

    banned: tuple[tuple[str, str, str], ...]
    """(robot, object, location) without a controller for any grasp."""
    unreachable: tuple[Stance, ...]
    """Stances a robot cannot take (no pre-image)."""
    apart: tuple[tuple[Stance, Stance], ...]
    """Pairs of stances of two robots whose configurations collide (or come closer than
    the clearance) for every grasp either may use there."""
    seconds: float
    """Time it took (pre-images and robot-robot checks)."""


def _apart(backend, other: str, mine, theirs) -> list[tuple[Stance, Stance]]:
    """The pairs of ``mine`` x ``theirs`` (stance, [(config, held)]) whose configurations
    meet for every grasp, checked in one batch per pair of held objects."""
    import numpy as np

    groups: dict[tuple, list[tuple[int, int, int, int]]] = {}
    for x, (sa, ca) in enumerate(mine):
        for y, (sb, cb) in enumerate(theirs):
            if sa.at is not None and sa.at == sb.at:
                continue  # never together anyway
            for u, (_, ha) in enumerate(ca):
                for v, (_, hb) in enumerate(cb):
                    groups.setdefault((ha, hb), []).append((x, y, u, v))
    meets: dict[tuple[int, int], bool] = {}
    for (ha, hb), rows in groups.items():
        QA = np.asarray([mine[x][1][u][0] for x, _, u, _ in rows])
        QB = np.asarray([theirs[y][1][v][0] for _, y, _, v in rows])
        hit = backend.robots_meet(QA, other, QB, held=ha, held_other=hb)
        for (x, y, _, _), h in zip(rows, hit, strict=True):
            meets[(x, y)] = meets.get((x, y), True) and bool(h)
    return [(mine[x][0], theirs[y][0]) for (x, y), m in sorted(meets.items()) if m]


def stances_of(problem: Problem, acting: tuple[str, ...], backends: dict) -> Stances:
    """Every acting robot's pre-images (object, location, grasp), checked against each
    other's and against the other robots' start configurations."""

    from ltlmanip.world import PreimageStatus

    t0 = time.perf_counter()
    scene = problem.scene
    banned, unreachable = [], []
    rests: dict[str, list[tuple[Stance, list]]] = {}
    for name in scene.robot_names:
        backend = backends[name]
        rows: list[tuple[Stance, list]] = [(Stance(name, None), [(backend.start_config, None)])]
        if name in acting:
            for o in scene.objects:
                for loc in scene.locations:
                    pres = [backend.preimage(o.name, loc.name, g) for g in backend.grasps(o.name)]
                    ok = [p for p in pres if p.status is PreimageStatus.OK]
                    if not ok:
                        banned.append((name, o.name, loc.name))
                    for holding in (False, True):
                        stance = Stance(name, loc.name, o.name, holding)
                        if not ok:
                            unreachable.append(stance)
                            continue
                        held = [(p.config, (o.name, p.grasp) if holding else None) for p in ok]
                        rows.append((stance, held))
        rests[name] = rows
    apart = []
    names = scene.robot_names
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            if a in acting or b in acting:
                apart += _apart(backends[a], b, rests[a], rests[b])
    return Stances(
        banned=tuple(banned),
        unreachable=tuple(unreachable),
        apart=tuple(apart),
        seconds=time.perf_counter() - t0,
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


def joint_graph(problem: Problem, options: PlanOptions, acting: tuple[str, ...], backends):
    """The joint abstraction with the stances the robots' pre-images give (``backends``:
    every robot's), and the weights with each robot's pairs without a controller banned."""
    from ltlmanip.planning import Weights

    stances = stances_of(problem, acting, backends)
    abstraction = joint_abstraction(problem, options, acting, stances)
    weights = Weights(abstraction)
    for robot, obj, loc in stances.banned:
        weights.ban_pair(obj, loc, robot=robot)
    return abstraction, weights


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
    every robot of the scene; with ``task_only`` they give the stances alone)."""
    from ltlmanip.abstraction import joint_steps
    from ltlmanip.plan import StepTimer, assemble_joint_plan, joint_task_plan
    from ltlmanip.synergy import JointLoop, LoopConfig
    from ltlmanip.world import World

    scene = problem.scene
    search = joint_search_fn(options)
    settings = replace(settings, robots=acting, cost=options.cost)
    abstraction, weights = joint_graph(problem, options, acting, backends)
    if options.task_only:
        result = search(abstraction, problem.dfa, weights)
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
        weights,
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


__all__ = [
    "JOINT_SEARCHES",
    "Stances",
    "joint_abstraction",
    "joint_graph",
    "joint_search_fn",
    "plan_joint",
    "stances_of",
]
