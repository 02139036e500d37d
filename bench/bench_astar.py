"""Informed product search vs Dijkstra vs Fast Downward (issue 8). Prints tables.

    python bench/bench_astar.py bar      # bar phi3, k = 4..8: Dijkstra, A*, FD A*+LM-cut
    python bench/bench_astar.py sweep    # Table 5.2 sweep extended to 8 objects, 20 locations
    python bench/bench_astar.py synergy  # total task time over simulated synergy runs
    python bench/bench_astar.py all

Times are wall seconds measured here, in this run. "A* (files)" counts
everything from the scene and spec files to the first guide (loading, DFA,
heuristic, search); FD counts its whole driver run (translator + search,
Python start-up included) on ``ltlmanip export-pddl``'s output. Dijkstra is
skipped for k above ``--dijkstra-max-k`` (6); an FD run past ``--fd-limit``
seconds shows as a timeout. Needs ``pip install 'ltlmanip[bench]'`` for FD.
"""

from __future__ import annotations

import argparse
import math
import random
import sys
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ltlmanip import ltl  # noqa: E402
from ltlmanip.abstraction import ABSTRACTIONS  # noqa: E402
from ltlmanip.automaton import build_dfa  # noqa: E402
from ltlmanip.geometry import Pose  # noqa: E402
from ltlmanip.pddl import export_pddl  # noqa: E402
from ltlmanip.pddl._downward import LMCUT, find_fast_downward, run_fast_downward  # noqa: E402
from ltlmanip.planning import SearchContext, Weights, astar, check_guide, dijkstra  # noqa: E402
from ltlmanip.scene import (  # noqa: E402
    Cylinder,
    Location,
    LocationGraph,
    Scene,
    SceneObject,
    load_scene,
    parse_scene,
)
from ltlmanip.scene._generate import bar_scene  # noqa: E402

THESIS_52 = {  # (objects, locations): (manip |P|, manip s, naive |P|, naive s)
    (3, 6): (19370, 0.883, 8941, 1.12),
    (3, 8): (66164, 2.28, 31137, 4.84),
    (3, 10): (168966, 7.51, 80461, 15.5),
    (3, 12): (360800, 16.2, 173185, 39.8),
    (4, 6): (77246, 4.03, 35653, 5.34),
    (5, 6): (228540, 12.6, 105481, 16.8),
}


def bar(k: int) -> Scene:
    path = ROOT / "scenes" / f"bar_k{k}.toml"
    if path.exists():
        return load_scene(path)
    return parse_scene(tomllib.loads(bar_scene(k)), file=path, check_files=False)


def phi3(k: int):
    return ltl.parse(" & ".join(f"F snack@cus{i}" for i in range(1, k + 1)))


def first_guide(make_scene, formula, abstraction: str, search):
    """Seconds from scene + formula to a checked first guide, and the result."""
    t0 = time.perf_counter()
    scene = make_scene()
    dfa = build_dfa(formula)
    graph = ABSTRACTIONS[abstraction](scene, dfa.propositions)
    result = search(graph, dfa)
    seconds = time.perf_counter() - t0
    if result.guide is not None:
        check_guide(scene, dfa, result.guide, abstraction=abstraction)
    return seconds, result, scene, dfa


def _fd(task, limit: float):
    """FD A*+LM-cut; a run past ``limit`` seconds is reported as (None, limit)."""
    import subprocess

    from ltlmanip.pddl._downward import DownwardRun

    try:
        return run_fast_downward(task, search=LMCUT, timeout=limit)
    except subprocess.TimeoutExpired:
        return DownwardRun(None, math.inf, ())


def bench_bar(ks, abstractions, dijkstra_max_k: int, fd_limit: float) -> None:
    have_fd = find_fast_downward() is not None
    print("\n## Bar, phi3: first guide (seconds from files; FD includes translator start-up)\n")
    print(
        "| k | abstr. | cost | FD cost | Dijkstra |P| | A* |P| | |P| ratio | Dijkstra s | A* s "
        "| FD LM-cut s | Dijkstra/A* | FD/A* |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for k in ks:
        for ab in abstractions:
            ta, ra, scene, dfa = first_guide(lambda k=k: bar(k), phi3(k), ab, astar)
            td = rd = None
            if k <= dijkstra_max_k:
                td, rd, _, _ = first_guide(lambda k=k: bar(k), phi3(k), ab, dijkstra)
                assert rd.stats.cost == ra.stats.cost, (k, ab)
            fd = _fd(export_pddl(scene, dfa, abstraction=ab), fd_limit) if have_fd else None
            if fd is not None and fd.seconds < math.inf:  # not timed out
                assert fd.cost == ra.stats.cost, (k, ab, fd.cost, ra.stats.cost)
            print(
                f"| {k} | {ab} | {ra.stats.cost:g} | {_g(fd and fd.cost)} "
                f"| {_g(rd and rd.stats.generated)} | {ra.stats.generated} "
                f"| {_ratio(rd and rd.stats.generated, ra.stats.generated)} | {_s(td)} | {ta:.3f} "
                f"| {_s(fd and fd.seconds)} | {_ratio(td, ta)} | {_ratio(fd and fd.seconds, ta)} |",
                flush=True,
            )


def serving(n_objects: int, n_locations: int) -> Scene:
    """Table 5.2 layout built in code: T1 cus1, T2 cus2, T3 trash; can, snack, tipjar on T4-T6;
    extra objects on cus1, cus2 (as the bundled variants), then on T7, T8, ..."""
    labels = {0: "cus1", 1: "cus2", 2: "trash"}
    locations = tuple(
        Location(
            f"T{i + 1}", Pose((0.5, 0.1 * i, 0.06)), frozenset([labels[i]] if i in labels else [])
        )
        for i in range(n_locations)
    )
    spots = [3, 4, 5, 0, 1, *range(6, n_locations)]
    names = ["can", "snack", "tipjar"] + [f"extra{i}" for i in range(1, n_objects - 2)]
    objects = tuple(
        SceneObject(name, Cylinder(0.03, 0.12), f"T{spots[i] + 1}", Pose())
        for i, name in enumerate(names)
    )
    edges = tuple(("I", loc.name) for loc in locations)
    return Scene(
        f"serving_L{n_locations}_O{n_objects}", "", None, None, (), locations, objects,
        LocationGraph(("I",), edges), "I",
    )  # fmt: skip


PHI4 = ltl.parse("F(can@trash & F(snack@cus1 & F tipjar@cus1) & F(snack@cus2 & F tipjar@cus2))")


def bench_sweep(rows, dijkstra_rows, plot: Path | None) -> None:
    print("\n## Table 5.2 sweep (phi4), first guide, seconds from the scene in memory\n")
    print(
        "| objects | locations | abstr. | cost | thesis |P| | Dijkstra |P| | A* |P| | Dijkstra s "
        "| A* s | Dijkstra/A* |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    points = []
    for m, n in rows:
        for ab in ("manip", "naive"):
            ta, ra, _, _ = first_guide(lambda m=m, n=n: serving(m, n), PHI4, ab, astar)
            td = rd = None
            if (m, n) in dijkstra_rows:
                td, rd, _, _ = first_guide(lambda m=m, n=n: serving(m, n), PHI4, ab, dijkstra)
                assert rd.stats.cost == ra.stats.cost
            thesis = THESIS_52.get((m, n))
            tp = thesis and thesis[0 if ab == "manip" else 2]
            points.append((m, n, ab, ta))
            print(
                f"| {m} | {n} | {ab} | {ra.stats.cost:g} | {_g(tp)} "
                f"| {_g(rd and rd.stats.generated)} | {ra.stats.generated} | {_s(td)} "
                f"| {ta:.3f} | {_ratio(td, ta)} |",
                flush=True,
            )
    if plot is not None:
        _plot(points, plot)


def _plot(points, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5))
    for m in sorted({p[0] for p in points}):
        for ab, style in (("manip", "-o"), ("naive", "--s")):
            xs = [n for mm, n, a, _ in points if mm == m and a == ab]
            ys = [t for mm, _, a, t in points if mm == m and a == ab]
            if xs:
                ax.plot(xs, ys, style, label=f"{m} obj, {ab}")
    ax.set_xlabel("locations")
    ax.set_ylabel("A* first guide (s)")
    ax.set_yscale("log")
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    print(f"\nplot: {path}")


SYNERGY = [  # Table 5.1 scenarios
    ("serving", "serving_phi4"),
    ("bar_k3_occupied", "bar_phi1"),
    ("bar_k3_occupied", "bar_phi2"),
    ("bar_k2", "bar_phi3_k2"),
    ("bar_k3", "bar_phi3_k3"),
    ("bar_k4", "bar_phi3_k4"),
]


def bench_synergy(runs: int) -> None:
    """Weights change as the loop would change them; both searches see the same weights."""
    from ltlmanip.ltl import parse_file
    from ltlmanip.synergy._segments import Segment, cut_guide

    print("\n## Total task time over simulated synergy runs (same weight history for both)\n")
    print("| scene | spec | abstr. | iterations | Dijkstra total s | A* total s | ratio |")
    print("|---|---|---|---|---|---|---|")
    for scene_name, spec in SYNERGY:
        scene = load_scene(ROOT / "scenes" / f"{scene_name}.toml")
        dfa = build_dfa(parse_file(ROOT / "specs" / f"{spec}.ltl"))
        for ab in ("manip", "naive"):
            tot_d = tot_a = 0.0
            iters = 0
            for run in range(runs):
                rng = random.Random(run)
                graph = ABSTRACTIONS[ab](scene, dfa.propositions)
                weights = Weights(graph)
                context = SearchContext()  # the run owns it, as the loop's does
                for _ in range(40):
                    t0 = time.perf_counter()
                    ra = astar(graph, dfa, weights, context=context)
                    tot_a += time.perf_counter() - t0
                    t0 = time.perf_counter()
                    rd = dijkstra(graph, dfa, weights)
                    tot_d += time.perf_counter() - t0
                    assert math.isclose(ra.stats.cost, rd.stats.cost), (scene_name, ab)
                    iters += 1
                    if ra.guide is None or _simulate(
                        ra.guide, graph, weights, rng, cut_guide, Segment
                    ):
                        break
            print(
                f"| {scene_name} | {spec} | {ab} | {iters} | {tot_d:.3f} | {tot_a:.3f} "
                f"| {_ratio(tot_d, tot_a)} |",
                flush=True,
            )


def _simulate(guide, graph, weights, rng, cut_guide, segment_type) -> bool:
    """Plan the guide's segments in order as the loop does; False at the first failure."""
    for item in cut_guide(graph.object_names, guide.nodes, guide.states):
        if not isinstance(item, segment_type) or all(
            weights.weight(u, v) == 0 for u, v in item.transitions
        ):
            continue  # an action, or a segment already solved (cached)
        roll = rng.random()
        if roll < 0.6:
            weights.set_many(item.transitions, 0.0)
        elif roll < 0.95:
            for u, v in item.transitions:
                weights.add(u, v, rng.uniform(0.5, 2.0))
            return False
        else:
            weights.set_many(item.transitions, math.inf)
            return False
    return True


def _g(x) -> str:
    return "-" if x is None else f"{x:g}"


def _s(x) -> str:
    return "-" if x is None else "timeout" if x == math.inf else f"{x:.3f}"


def _ratio(a, b) -> str:
    if a == math.inf:
        return "inf"
    return "-" if a is None or not b else f"{a / b:.0f}x" if a / b >= 10 else f"{a / b:.1f}x"


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("what", choices=["bar", "sweep", "synergy", "all"])
    ap.add_argument("--k", type=int, nargs="+", default=[4, 5, 6, 7, 8])
    ap.add_argument("--abstraction", nargs="+", default=["naive", "manip"])
    ap.add_argument("--dijkstra-max-k", type=int, default=6)
    ap.add_argument("--fd-limit", type=float, default=600.0, help="seconds per FD run")
    ap.add_argument("--runs", type=int, default=3, help="simulated synergy runs per scenario")
    ap.add_argument("--plot", type=Path, default=None, help="PNG for the sweep (needs matplotlib)")
    args = ap.parse_args()
    if args.what in ("bar", "all"):
        bench_bar(args.k, args.abstraction, args.dijkstra_max_k, args.fd_limit)
    if args.what in ("sweep", "all"):
        rows = [(3, n) for n in (6, 8, 10, 12, 16, 20)] + [(m, 6) for m in (4, 5)]
        rows += [(m, n) for m in (6, 7, 8) for n in (10, 14, 20)]
        bench_sweep(rows, set(THESIS_52), args.plot)
    if args.what in ("synergy", "all"):
        bench_synergy(args.runs)


if __name__ == "__main__":
    main()
