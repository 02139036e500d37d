"""The relaxed product's values, one SCC of DFA states at a time, against a product Dijkstra."""

from __future__ import annotations

import math
from heapq import heappop, heappush
from pathlib import Path

import numpy as np
import pytest

from ltlmanip import ltl
from ltlmanip.abstraction import ABSTRACTIONS
from ltlmanip.api import load_problem
from ltlmanip.automaton import build_dfa
from ltlmanip.planning._heuristic import ProductHeuristic
from ltlmanip.planning._layers import _sccs_sinks_first, relaxed_values

ROOT = Path(__file__).resolve().parent.parent


def product_dijkstra(src, dst, cost, node_letter, table, accepting) -> np.ndarray:
    """The values the direct way: the whole product built as adjacency lists, one heap Dijkstra
    backwards from every accepting (a, q)."""
    n_states, n = len(table), len(node_letter)
    preds: dict[tuple[int, int], list[tuple[tuple[int, int], float]]] = {}
    for q in range(n_states):
        for a, b, c in zip(src.tolist(), dst.tolist(), cost.tolist(), strict=True):
            preds.setdefault((b, int(table[q][node_letter[b]])), []).append(((a, q), c))
        for a in range(n):
            preds.setdefault((a, int(table[q][node_letter[a]])), []).append(((a, q), 0.0))
    dist = {(a, q): 0.0 for q in range(n_states) if accepting[q] for a in range(n)}
    heap = [(0.0, key) for key in dist]
    while heap:
        d, key = heappop(heap)
        if d > dist[key]:
            continue
        for before, c in preds.get(key, []):
            if d + c < dist.get(before, math.inf):
                dist[before] = d + c
                heappush(heap, (d + c, before))
    out = np.full((n_states, n), math.inf)
    for (a, q), d in dist.items():
        out[q, a] = d
    return out


def heuristic_instance(h: ProductHeuristic):
    """The arguments of ``relaxed_values`` for a heuristic's relaxed product."""
    return (
        h.graph.src,
        h.graph.dst,
        np.asarray(h.cost),
        np.asarray(h._node_letter),
        np.asarray(h._table),
        np.asarray(h._accepting),
    )


def random_instance(rng: np.random.Generator):
    n, n_states, n_letters = rng.integers(2, 25), rng.integers(1, 7), rng.integers(1, 5)
    pairs = {(int(a), int(b)) for a, b in rng.integers(0, n, size=(rng.integers(0, 3 * n), 2))}
    pairs = sorted((a, b) for a, b in pairs if a != b)  # relaxed edges: distinct, no loops
    src = np.array([a for a, _ in pairs], dtype=np.int64)
    dst = np.array([b for _, b in pairs], dtype=np.int64)
    cost = rng.choice([0.0, 1.0, 1.0, 2.5, math.inf], size=len(pairs))
    node_letter = rng.integers(0, n_letters, size=n)
    # any table: cycles between states included, not only a co-safe chain
    table = rng.integers(0, n_states, size=(n_states, n_letters))
    accepting = rng.random(n_states) < 0.3
    return src, dst, cost, node_letter, table, accepting


@pytest.mark.parametrize("seed", range(60))
def test_random_products_equal_the_plain_product_dijkstra(seed):
    instance = random_instance(np.random.default_rng(seed))
    assert np.array_equal(relaxed_values(*instance), product_dijkstra(*instance))


def test_sccs_come_sinks_first_and_cover_every_state():
    rng = np.random.default_rng(7)
    for _ in range(50):
        n_states = int(rng.integers(1, 12))
        table = rng.integers(0, n_states, size=(n_states, int(rng.integers(1, 4))))
        sccs = _sccs_sinks_first(table)
        assert sorted(q for scc in sccs for q in scc) == list(range(n_states))
        done: set[int] = set()
        for scc in sccs:
            later = {int(r) for q in scc for r in table[q]} - set(scc)
            assert later <= done  # every SCC it leads to came before it
            done |= set(scc)


def test_a_dfa_with_a_cycle_between_states_is_solved_as_one_scc():
    """F(a & X b): after a, a letter without a or b goes back to the start state."""
    problem = load_problem(ROOT / "scenes/serving.toml", ROOT / "specs/serving_phi4.ltl")
    dfa = build_dfa(ltl.parse("F(can@cus1 & X snack@cus1)"))
    for cls in ABSTRACTIONS.values():
        h = ProductHeuristic(cls(problem.scene, dfa.propositions), dfa)
        table = np.asarray(h._table)
        assert any(len(scc) > 1 for scc in _sccs_sinks_first(table))
        instance = heuristic_instance(h)
        assert np.array_equal(relaxed_values(*instance), product_dijkstra(*instance))


def test_bundled_pairs_equal_the_plain_product_dijkstra():
    for scene, spec in [("bar_k3_occupied", "bar_phi2"), ("serving", "serving_phi4")]:
        problem = load_problem(ROOT / f"scenes/{scene}.toml", ROOT / f"specs/{spec}.ltl")
        for cls in ABSTRACTIONS.values():
            h = ProductHeuristic(cls(problem.scene, problem.dfa.propositions), problem.dfa)
            instance = heuristic_instance(h)
            assert np.array_equal(relaxed_values(*instance), product_dijkstra(*instance))
