"""The occupancy-aware relaxation on cluttered tables: exact costs, tight h, weights and bans."""

from __future__ import annotations

import math
import random
import tomllib
from pathlib import Path

import pytest
from _random_problems import perturb, reachable_edges

from ltlmanip.abstraction import ABSTRACTIONS
from ltlmanip.automaton import build_dfa
from ltlmanip.ltl import parse_file
from ltlmanip.planning import SearchContext, Weights, astar, check_guide, dijkstra, wastar
from ltlmanip.planning._relaxed import NONE, OTHER
from ltlmanip.scene import parse_scene
from ltlmanip.scene._generate import clutter_scene

ROOT = Path(__file__).resolve().parents[1]
CLUTTER = [  # (task, objects, locations, spec): boxes on the labelled spots first
    ("serving", 4, 6, "serving_phi4"),
    pytest.param(("serving", 5, 7, "serving_phi4"), marks=pytest.mark.slow),
    ("bar", 5, 10, "bar_phi1"),
    ("bar", 6, 10, "bar_phi1"),
]


def _clutter(task: str, m: int, n: int, spec: str):
    text = clutter_scene(m, n, task=task)
    scene = parse_scene(tomllib.loads(text), file=Path(f"{task}.toml"), check_files=False)
    return scene, build_dfa(parse_file(ROOT / "specs" / f"{spec}.ltl"))


def test_clutter_scene_puts_boxes_on_labelled_spots_first():
    scene, _ = _clutter("serving", 8, 20, "serving_phi4")
    where = {o.name: o.initial for o in scene.objects}
    assert [where[f"box{i}"] for i in range(1, 6)] == ["T1", "T2", "T3", "T7", "T8"]
    assert scene.robot is None and len(scene.locations) == 20
    with pytest.raises(ValueError, match="unknown clutter task"):
        clutter_scene(5, 12, task="kitchen")


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize(
    "case", CLUTTER, ids=["serving-4-6", "serving-5-7", "bar-5-10", "bar-6-10"]
)
def test_exact_on_clutter_under_weight_updates_and_bans(case, name):
    """One context through rounds of zeros, raises, infinities and a pair ban, as the loop."""
    scene, dfa = _clutter(*case)
    graph = ABSTRACTIONS[name](scene, dfa.propositions)
    weights = Weights(graph)
    context = SearchContext()
    rng = random.Random(len(case[0]) * case[1] + case[2])
    transitions = reachable_edges(graph, limit=3000)
    for round_ in range(3):
        ref = dijkstra(graph, dfa, weights)
        got = astar(graph, dfa, weights, context=context)
        bounded = wastar(graph, dfa, weights, weight=1.25, context=context)
        assert got.status is ref.status is bounded.status
        assert got.stats.cost == pytest.approx(ref.stats.cost)
        if ref.guide is None:
            break
        assert bounded.stats.cost <= 1.25 * ref.stats.cost + 1e-9
        for result in (got, bounded):
            check_guide(scene, dfa, result.guide, abstraction=name)
        assert got.stats.generated * 5 < ref.stats.generated or ref.stats.generated < 5000
        run = rng.sample(got.guide.transitions, rng.randint(1, len(got.guide.transitions)))
        weights.set_many(run, (0.0, 2.5, math.inf)[round_])
        perturb(rng, weights, transitions, 4)
        if round_ == 1:
            place = next(a for a in got.guide.actions if a.kind == "place")
            weights.ban_pair(place.obj, place.location)


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
def test_h_at_the_start_is_the_optimum_with_blockers(name):
    """Serving 5/7: boxes on cus1 and cus2 must be cleared; h(start) counts those moves."""
    scene, dfa = _clutter("serving", 5, 7, "serving_phi4")
    graph = ABSTRACTIONS[name](scene, dfa.propositions)
    context = SearchContext()
    result = astar(graph, dfa, context=context)
    shared = context.get(graph, dfa)
    start = shared.product.start()
    h0 = shared.heuristic(start >> 24, shared.product.states[start & ((1 << 24) - 1)])
    assert h0 == result.stats.cost == dijkstra(graph, dfa).stats.cost


def test_alpha_sees_blockers_and_what_stands_at_the_robot():
    scene, dfa = _clutter("serving", 5, 7, "serving_phi4")
    graph = ABSTRACTIONS["manip"](scene, dfa.propositions)
    context = SearchContext()
    astar(graph, dfa, context=context)
    relaxed = context.get(graph, dfa).heuristic.graph
    names = [o.name for o in scene.objects]
    assert [names[i] for i in relaxed.irrelevant] == ["box1", "box2"]
    cls = relaxed.loc_class
    assert sorted(relaxed.tracked) == sorted({cls[0], cls[1]})  # cus1, cus2 hold boxes
    start = graph.decode(graph.start())
    _, held, _, occ, at = relaxed.alpha_state(start)
    assert held == NONE and at == NONE and sorted(occ) == [1, 1]  # robot at the area I
    on_box = start.__class__(start.objects, "T1", None, start.action)
    assert relaxed.alpha_state(on_box)[4] == OTHER
    on_can = start.__class__(start.objects, "T4", None, start.action)
    assert relaxed.alpha_state(on_can)[4] == relaxed.relevant.index(names.index("can"))


def _reference_layout(graph):
    """Nodes and edges the direct way: each config's `at` values by the rule, nested loops."""

    def at_values(r, config):
        if r >= graph.n_loc_classes or not graph.spot:
            return [NONE]
        _, cls, occ = config
        k = graph._slot[r]
        used = sum(1 for c in cls if c == r) + (occ[k] if k >= 0 else 0)
        out = [NONE] if used < graph.capacity[r] else []
        if graph.irrelevant and (occ[k] > 0 if k >= 0 else used < graph.capacity[r]):
            out.append(OTHER)
        return out + [j for j, c in enumerate(cls) if c == r]

    keys = []
    blocks = [[at_values(r, config) for r in range(graph.n_robot)] for config in graph.configs]
    for k, block in enumerate(blocks):
        keys += [(k, r, at) for r, ats in enumerate(block) for at in ats]
    index = {key: i for i, key in enumerate(keys)}
    moves = []
    for k, block in enumerate(blocks):
        for r, ats in enumerate(block):
            for at in ats:
                for r2 in graph.robot_adj[r]:
                    moves += [(index[(k, r, at)], index[(k, r2, at2)]) for at2 in block[r2]]
                if graph._internal[r]:
                    moves += [(index[(k, r, at)], index[(k, r, b)]) for b in ats if b != at]
    manips = [(index[(k, r, at)], index[(k2, r, at2)], key)
              for k, r, at, k2, at2, key in graph.manipulations]  # fmt: skip
    return keys, moves, manips


@pytest.mark.parametrize(
    "task, m, n, spec",
    [("serving", 8, 12, "serving_phi4"), ("bar", 7, 12, "bar_phi2"), ("bar", 5, 10, "bar_phi1")],
)
@pytest.mark.parametrize("name", ["manip", "naive"])
def test_the_numpy_layout_equals_the_nested_loops(task, m, n, spec, name):
    from ltlmanip.planning._relaxed import RelaxedGraph

    scene, dfa = _clutter(task, m, n, spec)
    graph = RelaxedGraph(ABSTRACTIONS[name](scene, dfa.propositions))
    keys, moves, manips = _reference_layout(graph)
    assert graph.keys == keys and graph.index == {key: i for i, key in enumerate(keys)}
    edges = list(zip(graph.src.tolist(), graph.dst.tolist(), strict=True))
    assert graph.n_moves == len(moves) and sorted(edges[: graph.n_moves]) == sorted(moves)
    got = [
        (a, b, key) for (a, b), key in zip(edges[graph.n_moves :], graph.edge_pairs, strict=True)
    ]
    assert got == manips
    assert graph.letters.tolist() == [graph._config_letters[k] for k, _, _ in keys]
