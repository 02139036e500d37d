"""Joint (two-arm) task search: exact A* against Dijkstra, and weighted A*. Prints a table.

    python bench/bench_joint.py                       # every row
    python bench/bench_joint.py --tasks sorting --modes astar wastar:2 wastar:1.5
    python bench/bench_joint.py --cap 10              # seconds per search (deadline)

Scenes are built in code: two areas ``L`` and ``R`` joined by an edge, the
left arm starting at ``L`` and the right at ``R``; every location hangs off
one side or both (the ``M`` spots between the arms).

- ``serving``: the serving table of thesis §5.3 for two arms: cus1 (T1) on
  the left, cus2 (T2) on the right, the trash (T3) and the start spots of
  can, snack and tip jar (T4-T6) in the middle, two free spots (T7 left, T8
  right); spec phi4, ``F(can@trash & F(snack@cus1 & F tipjar@cus1) &
  F(snack@cus2 & F tipjar@cus2))``. ``serving-reach``: the same, each arm
  banned (per-robot pair bans) from the other side's spots, so the snack
  must be handed over through the middle.
- ``sorting``: six objects, bins b1-b3 on the left and b4-b6 on the right,
  two spots between the arms and one free spot per side; o1 and o4 start on
  each other's bin (the wrong side), o2/o3 and o5/o6 swapped on their side;
  spec ``F(o1@b1 & ... & o6@b6)``; each arm reaches its side and the middle.
- ``... one-arm`` (``--one-arm``): the left arm alone (the right parked, no
  reach bans: the one-arm plan of the same table), the comparison for the
  makespan and for the product's size.

Modes: ``dijkstra``, ``astar`` (exact), ``wastar:W`` (cost <= W x the minimum).

Cells: guide cost (the makespan under ``cost=makespan``), product nodes
generated and expanded, seconds of search (in process, one run).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from dataclasses import replace
from pathlib import Path
from time import perf_counter

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ltlmanip import ltl  # noqa: E402
from ltlmanip.abstraction import JointAbstraction  # noqa: E402
from ltlmanip.automaton import build_dfa  # noqa: E402
from ltlmanip.errors import PlanningTimeoutError, SearchMemoryError  # noqa: E402
from ltlmanip.geometry import Pose  # noqa: E402
from ltlmanip.planning import Weights, joint_search  # noqa: E402
from ltlmanip.scene import (  # noqa: E402
    Cylinder,
    Location,
    LocationGraph,
    RobotSpec,
    Scene,
    SceneObject,
)

SERVING = "F(can@trash & F(snack@cus1 & F tipjar@cus1) & F(snack@cus2 & F tipjar@cus2))"


def robot(name: str, start: str) -> RobotSpec:
    return RobotSpec(
        urdf=Path("/nonexistent.urdf"),
        base=Pose(),
        ee_link="ee",
        joints=(),
        start=(),
        name=name,
        start_area=start,
    )


def table(name: str, spots: list[tuple[str, list[str], str]], objects: dict[str, str]) -> Scene:
    """Locations (name, labels, side 'L', 'R' or 'LR'), objects (name -> location)."""
    locations = tuple(
        Location(loc, Pose((0.5, 0.1 * i, 0.0)), frozenset(labels))
        for i, (loc, labels, _) in enumerate(spots)
    )
    edges = [("L", "R")] + [(side, loc) for loc, _, sides in spots for side in sides]
    arms = (robot("left", "L"), robot("right", "R"))
    return Scene(
        name=name,
        description="",
        path=None,
        robot=arms[0],
        obstacles=(),
        locations=locations,
        objects=tuple(SceneObject(o, Cylinder(0.03, 0.1), at, Pose()) for o, at in objects.items()),
        graph=LocationGraph(("L", "R"), tuple(edges)),
        start_area="L",
        robots=arms,
    )


def serving() -> tuple[Scene, str, dict[str, str]]:
    spots = [
        ("T1", ["cus1"], "L"),
        ("T2", ["cus2"], "R"),
        ("T3", ["trash"], "LR"),
        ("T4", [], "LR"),
        ("T5", [], "LR"),
        ("T6", [], "LR"),
        ("T7", [], "L"),
        ("T8", [], "R"),
    ]
    scene = table("serving2", spots, {"can": "T4", "snack": "T5", "tipjar": "T6"})
    return scene, SERVING, {loc: sides for loc, _, sides in spots}


def sorting() -> tuple[Scene, str, dict[str, str]]:
    spots = [(f"B{i}", [f"b{i}"], "L" if i <= 3 else "R") for i in range(1, 7)]
    spots += [("M1", [], "LR"), ("M2", [], "LR"), ("F1", [], "L"), ("F2", [], "R")]
    start = {"o1": "B4", "o4": "B1", "o2": "B3", "o3": "B2", "o5": "B6", "o6": "B5"}
    objects = {o: start[o] for o in sorted(start)}
    spec = "F(" + " & ".join(f"o{i}@b{i}" for i in range(1, 7)) + ")"
    return table("sorting2", spots, objects), spec, {loc: sides for loc, _, sides in spots}


TASKS = {"serving": (serving, False), "serving-reach": (serving, True), "sorting": (sorting, True)}


def run(task: str, style: str, cost: str, mode: str, cap: float, one_arm: bool):
    build, reach = TASKS[task]
    scene, spec, sides = build()
    dfa = build_dfa(ltl.parse(spec))
    robots = ("left",) if one_arm else None
    if one_arm:
        scene = replace(scene, start_area="L")
    graph = JointAbstraction(scene, tuple(dfa.propositions), style=style, cost=cost, robots=robots)  # type: ignore[arg-type]
    weights = Weights(graph)
    if reach and not one_arm:
        for arm, side in (("left", "L"), ("right", "R")):
            for loc, on in sides.items():
                if side not in on:
                    for obj in graph.object_names:
                        weights.ban_pair(obj, loc, robot=arm)
    t0 = perf_counter()
    try:
        kind, _, w = mode.partition(":")
        r = joint_search(
            graph,
            dfa,
            weights,
            mode=kind,  # type: ignore[arg-type]
            weight=float(w) if w else None,
            deadline=perf_counter() + cap,
            max_memory=2 * 1024**3,
        )
    except (PlanningTimeoutError, SearchMemoryError) as exc:
        kind = "cap" if isinstance(exc, PlanningTimeoutError) else "mem"
        return {"cost": kind, "gen": "-", "exp": "-", "s": f"{perf_counter() - t0:.2f}"}
    c = r.stats.cost
    return {
        "cost": "unsat" if c == math.inf else f"{c:g}",
        "gen": f"{r.stats.generated:,}",
        "exp": f"{r.stats.expanded:,}",
        "s": f"{r.stats.time:.2f}",
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", nargs="+", default=list(TASKS), choices=list(TASKS))
    parser.add_argument("--styles", nargs="+", default=["manip", "naive"])
    parser.add_argument("--costs", nargs="+", default=["makespan"])
    parser.add_argument("--modes", nargs="+", default=["dijkstra", "astar", "wastar:2"])
    parser.add_argument("--cap", type=float, default=20.0, help="seconds per search")
    parser.add_argument("--one-arm", action="store_true", help="add the left-arm-alone rows")
    args = parser.parse_args()
    print(f"load average (1, 5, 15 min): {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print("| task | style | cost | mode | guide cost | generated | expanded | s |")
    print("|---|---|---|---|---|---|---|---|")
    for task in args.tasks:
        for arms in [False, True] if args.one_arm else [False]:
            for style in args.styles:
                for cost in args.costs:
                    for mode in args.modes:
                        cell = run(task, style, cost, mode, args.cap, arms)
                        name = task + (" one-arm" if arms else "")
                        print(
                            f"| {name} | {style} | {cost} | {mode} | {cell['cost']} | "
                            f"{cell['gen']} | {cell['exp']} | {cell['s']} |",
                            flush=True,
                        )
    print(f"load average (1, 5, 15 min): {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
