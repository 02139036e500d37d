"""The relaxed-product heuristic: consistent, zero at goals under any weights, repaired exactly."""

from __future__ import annotations

import math
import random
from collections import deque
from pathlib import Path

import pytest
from _random_problems import perturb, random_problem, reachable_edges
from _tiny_dfa import EventuallyAll, Sequenced
from _tiny_scene import tiny_scene

from ltlmanip import ltl
from ltlmanip.abstraction import ABSTRACTIONS
from ltlmanip.api import load_problem
from ltlmanip.automaton import build_dfa
from ltlmanip.planning import Weights, dijkstra
from ltlmanip.planning import _heuristic as heuristic_module
from ltlmanip.planning._heuristic import ProductHeuristic

ROOT = Path(__file__).resolve().parent.parent


def product_edges(graph, dfa, weights, limit=6000):
    """Every edge ((u, q), (v, q'), w) of the reachable product under ``weights``."""
    v0 = graph.start()
    start = (v0, dfa.step_mask(dfa.initial, graph.letter(v0)))
    seen, queue, out = {start}, deque([start]), []
    while queue and len(seen) < limit:
        u, q = queue.popleft()
        if dfa.is_accepting(q):
            continue
        for v, _ in graph.successors(u):
            node = (v, dfa.step_mask(q, graph.letter(v)))
            out.append(((u, q), node, weights.weight(u, v)))
            if node not in seen:
                seen.add(node)
                queue.append(node)
    return seen, out


def assert_consistent(h, graph, dfa, weights):
    nodes, edges = product_edges(graph, dfa, weights)
    for (u, q), (v, q2), w in edges:
        if w < math.inf:
            assert h(u, q) <= w + h(v, q2) + 1e-9, (graph.decode(u), q, graph.decode(v), q2, w)
    for u, q in nodes:
        if dfa.is_accepting(q):
            assert h(u, q) == 0.0


def reference_values(h):
    """Value iteration over the relaxed product with the heuristic's current edge costs."""
    n, li = h.num_nodes, h._node_letter
    values = [0.0 if acc else math.inf for acc in h._accepting for _ in range(n)]
    edges = [(a, b, h.cost[e]) for e, (a, b, _) in enumerate(h.graph.edges)]
    edges += [(a, a, 0.0) for a in range(n)]  # stutter: read the own letter again
    changed = True
    while changed:
        changed = False
        for qi, row in enumerate(h._table):
            for a, b, c in edges:
                nd = c + values[row[li[b]] * n + b]
                if nd < values[qi * n + a]:
                    values[qi * n + a] = nd
                    changed = True
    return values


@pytest.mark.parametrize("seed", range(60))
@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
def test_consistent_under_random_weight_updates(seed, name):
    scene, dfa = random_problem(seed)
    graph = ABSTRACTIONS[name](scene, dfa.propositions)
    h = ProductHeuristic(graph, dfa)
    weights = Weights(graph)
    rng = random.Random(seed)
    transitions = reachable_edges(graph)
    for _ in range(3):
        h.sync(weights.overrides)
        assert_consistent(h, graph, dfa, weights)
        v0 = graph.start()
        q0 = dfa.step_mask(dfa.initial, graph.letter(v0))
        assert h(v0, q0) <= dijkstra(graph, dfa, weights).stats.cost
        perturb(rng, weights, transitions, rng.randint(1, 12))


@pytest.mark.parametrize("seed", range(15))
def test_repair_after_lowered_costs_equals_recomputing(seed):
    scene, dfa = random_problem(100 + seed)
    graph = ABSTRACTIONS["manip"](scene, dfa.propositions)
    h = ProductHeuristic(graph, dfa)
    weights = Weights(graph)
    rng = random.Random(seed)
    transitions = reachable_edges(graph)
    assert h.values == reference_values(h)  # the initial build, too
    for _ in range(3):
        for u, v, _ in rng.sample(transitions, min(8, len(transitions))):
            weights.set(u, v, rng.choice((0.0, 0.25)))
        h.sync(weights.overrides)
        assert h.values == reference_values(h)


def test_exact_on_a_serving_task_and_raised_weights_keep_the_old_bound():
    scene = tiny_scene([["cus1"], ["cus2"], []], [("snack", 2)])
    dfa = EventuallyAll(("snack@cus1", "snack@cus2"))
    graph = ABSTRACTIONS["manip"](scene, dfa.propositions)
    h = ProductHeuristic(graph, dfa)
    v0 = graph.start()
    q0 = dfa.step_mask(dfa.initial, graph.letter(v0))
    # move I->T3, grasp, hold T3->I->T1, place, grasp, hold T1->I->T2, place: 5 unit moves
    assert h(v0, q0) == dijkstra(graph, dfa).stats.cost == 5.0
    (v1,) = [v for v, _ in graph.successors(v0) if graph.decode(v).ee == "T3"]
    weights = Weights(graph)
    weights.set(v0, v1, 10.0)
    assert h.sync(weights.overrides) == 0
    assert h(v0, q0) == 5.0
    weights.set(v0, v1, 0.0)
    assert h.sync(weights.overrides) == 1
    assert h(v0, q0) == dijkstra(graph, dfa, weights).stats.cost == 4.0


def test_a_letter_no_location_gives_is_proved_unreachable_by_the_relaxation():
    scene = tiny_scene([["cus1"], ["cus2"], []], [("snack", 2)])
    dfa = Sequenced(("snack@cus1",))
    both = build_dfa(ltl.parse("F(snack@cus1 & snack@cus2)"))
    for name, cls in ABSTRACTIONS.items():
        graph = cls(scene, both.propositions)
        h = ProductHeuristic(graph, both)
        v0 = graph.start()
        assert h(v0, both.step_mask(both.initial, graph.letter(v0))) == math.inf, name
        easy = ProductHeuristic(cls(scene, dfa.propositions), dfa)
        assert easy(v0, dfa.step_mask(dfa.initial, 0)) < math.inf


def test_initial_labels_equal_the_heap_dijkstra_labels(monkeypatch):
    """The initial build (scipy's Dijkstra, one SCC at a time) equals the heap Dijkstra's labels."""
    monkeypatch.setattr(heuristic_module, "SMALL_PRODUCT", 0)
    monkeypatch.setattr(heuristic_module, "COLD_SMALL_PRODUCT", 0)
    for scene, spec in [("bar_k3_occupied", "bar_phi2"), ("serving", "serving_phi4")]:
        problem = load_problem(ROOT / f"scenes/{scene}.toml", ROOT / f"specs/{spec}.ltl")
        for cls in ABSTRACTIONS.values():
            h = ProductHeuristic(cls(problem.scene, problem.dfa.propositions), problem.dfa)
            bfs = list(h.values)
            h.values = [math.inf] * len(bfs)
            seeds = []
            for qi, acc in enumerate(h._accepting):
                if acc:
                    for a in range(h.num_nodes):
                        h.values[qi * h.num_nodes + a] = 0.0
                        seeds.append((0.0, qi * h.num_nodes + a))
            h._propagate(seeds)
            assert h.values == bfs


def test_a_ban_that_leaves_every_relaxed_edge_finite_keeps_the_values():
    """Banning one spot of a class of several keeps its relaxed grasp/place finite: no rebuild;
    banning every spot raises it to inf and rebuilds; lifting the bans repairs exactly."""
    scene = tiny_scene([["cus1"], [], [], []], [("snack", 2)])
    dfa = Sequenced(("snack@cus1",))
    graph = ABSTRACTIONS["manip"](scene, dfa.propositions)
    h = ProductHeuristic(graph, dfa)
    free = [loc for loc in graph.layout.location_names if loc not in ("T1",)]
    weights = Weights(graph)
    weights.ban_pair("snack", free[0])
    before = h.values
    h.sync(weights.overrides, weights.banned_ids)
    assert h.values is before and h.values == reference_values(h)
    for loc in free:
        weights.ban_pair("snack", loc)
    h.sync(weights.overrides, weights.banned_ids)
    assert h.values is not before and h.values == reference_values(h)
    assert any(c == math.inf for c in h.cost)
    h.sync(weights.overrides, frozenset())  # a search with other weights: the bans lifted
    assert h.values == reference_values(h) == before
