"""gbfs: checked guides, never cheaper than Dijkstra's, a lower bound never above it; the bounded
search within its weight on the per-object bound; unsatisfiable problems proven so."""

from __future__ import annotations

import random

import pytest
from _random_problems import perturb, reachable_edges
from test_planning_objects import random_spec_problem, rearrangement

from ltlmanip import ltl
from ltlmanip.abstraction import ABSTRACTIONS
from ltlmanip.automaton import build_dfa
from ltlmanip.planning import (
    SEARCHES,
    SearchContext,
    SearchStatus,
    Weights,
    bind_search,
    check_guide,
    dijkstra,
    gbfs,
    wastar,
)


def test_registered():
    assert SEARCHES["gbfs"] is gbfs


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("seed", range(30))
def test_greedy_guides_are_checked_and_bounded(seed, name):
    rng = random.Random(seed)
    if seed % 3 == 0:
        scene, dfa = rearrangement(rng, rng.randint(2, 3), rng.choice(["final", "each", "order"]))
    else:
        scene, dfa = random_spec_problem(seed)
    graph = ABSTRACTIONS[name](scene, tuple(dfa.propositions))
    weights = Weights(graph)
    context = SearchContext()
    edges = reachable_edges(graph, limit=2000)
    for _ in range(3):
        want = dijkstra(graph, dfa, weights)
        got = gbfs(graph, dfa, weights, context=context)
        assert got.status is want.status
        if got.guide is not None:
            check_guide(scene, dfa, got.guide, abstraction=name)
            assert got.stats.cost >= want.stats.cost - 1e-9
            assert got.stats.lower_bound is not None
            assert got.stats.lower_bound <= want.stats.cost + 1e-9
            assert got.guide.cost == pytest.approx(weights.path_cost(got.guide.nodes))
        perturb(rng, weights, edges, 5)


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("seed", range(8))
def test_bounded_search_on_the_object_bound_keeps_its_weight(seed, name):
    rng = random.Random(seed)
    scene, dfa = rearrangement(rng, 3, rng.choice(["final", "order"]))
    graph = ABSTRACTIONS[name](scene, tuple(dfa.propositions))
    best = dijkstra(graph, dfa).stats.cost
    got = wastar(graph, dfa, weight=1.25, context=SearchContext(heuristic="objects"))
    assert best <= got.stats.cost <= 1.25 * best + 1e-9


def test_unsatisfiable_is_proven():
    """The only trash spot is where nothing can go twice: F(o1@a & o2@a) on one 'a' spot."""
    from _tiny_scene import tiny_scene

    scene = tiny_scene([["a"], [], []], [("o1", 1), ("o2", 2)])
    dfa = build_dfa(ltl.Finally(ltl.And(ltl.Atom("o1", "a"), ltl.Atom("o2", "a"))))
    graph = ABSTRACTIONS["manip"](scene, tuple(dfa.propositions))
    assert gbfs(graph, dfa).status is SearchStatus.UNSATISFIABLE


def test_rearrangement_k8_is_quick_and_near_the_bound():
    """Eight objects on each other's bins: the greedy guide within 1.5x its proven bound."""
    scene, dfa = rearrangement(random.Random(0), 8, "final")
    graph = ABSTRACTIONS["manip"](scene, tuple(dfa.propositions))
    got = bind_search("gbfs")(graph, dfa)
    assert got.guide is not None and got.stats.lower_bound is not None
    assert got.stats.cost <= 1.5 * got.stats.lower_bound
    check_guide(scene, dfa, got.guide, abstraction="manip")
