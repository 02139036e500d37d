"""The cycle term: the raised bound never exceeds the true cost-to-go of any reachable product
node (computed by a backward Dijkstra over the explicit product), under weights of every kind
and pair bans, from the minimal DFA's guards and from a lazy DFA's residuals; it is exact at
the start of cyclic rearrangements, and A* with it costs what Dijkstra costs."""

from __future__ import annotations

import math
import random
from heapq import heappop, heappush

import pytest
from _random_problems import perturb, reachable_edges
from _tiny_scene import tiny_scene
from test_planning_objects import (
    random_spec_formula,
    random_spec_problem,
    rearrangement,
    rearrangement_formula,
)

from ltlmanip import ltl
from ltlmanip.abstraction import ABSTRACTIONS, GRIPPER, AbstractState
from ltlmanip.automaton import LazyDfa, build_dfa
from ltlmanip.planning import SearchContext, Weights, astar, dijkstra, gbfs
from ltlmanip.planning._cycles import _components
from ltlmanip.planning._expand import product_step, successors_of
from ltlmanip.planning._objects import ObjectModel
from ltlmanip.planning._product import Q_BITS, Q_MASK, Product
from ltlmanip.planning._residual import ResidualBound

LIMIT = 40_000
"""Most product nodes a problem may have for the exhaustive check."""


def cost_to_go(graph, dfa, weights) -> tuple[Product, dict[int, float]]:
    """Every reachable product node's least cost to an accepting node (absent: none)."""
    prod = Product(graph, dfa)
    over, bans = weights.overrides, weights.banned_ids
    edges = product_step(prod, over, bans)
    start = prod.start()
    back: dict[int, list[tuple[int, float]]] = {}
    seen, stack = {start}, [start]
    while stack:
        pn = stack.pop()
        assert len(seen) < LIMIT, "problem too large for the exhaustive check"
        u, q = pn >> Q_BITS, pn & Q_MASK
        if prod.accepting[q]:
            continue
        for pv, w, _, _ in edges(u, q, successors_of(graph, u, bool(bans))):
            back.setdefault(pv, []).append((pn, w))
            if pv not in seen:
                seen.add(pv)
                stack.append(pv)
    dist = {pn: 0.0 for pn in seen if prod.accepting[pn & Q_MASK]}
    heap = [(0.0, pn) for pn in dist]
    while heap:
        c, pv = heappop(heap)
        if c > dist[pv]:
            continue
        for pn, w in back.get(pv, ()):
            if c + w < dist.get(pn, math.inf):
                dist[pn] = c + w
                heappush(heap, (c + w, pn))
    return prod, dist | {pn: math.inf for pn in seen if pn not in dist}


def _check(graph, dfa, bound, weights) -> int:
    """Assert bound <= cycle bound <= cost-to-go on every reachable node; the nodes where
    the cycle term raised the bound."""
    bound.sync(weights.overrides)
    prod, dist = cost_to_go(graph, dfa, weights)
    raised = 0
    for pn, want in dist.items():
        u, q = pn >> Q_BITS, prod.states[pn & Q_MASK]
        h, hc = bound.bound(u, q), bound.cycle_bound(u, q)
        assert h <= hc, graph.decode(u)
        assert hc <= want + 1e-9, (graph.decode(u), h, hc, want)
        raised += hc > h
    return raised


def _weights(graph, rng: random.Random, rounds: int) -> Weights:
    weights = Weights(graph)
    edges = reachable_edges(graph, limit=3000)
    for _ in range(rounds):
        perturb(rng, weights, edges, 6)
    if rounds and rng.random() < 0.5:
        layout = graph.layout
        weights.ban_pair(rng.choice(layout.object_names), rng.choice(layout.location_names))
    return weights


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("form", ["final", "each", "order"])
@pytest.mark.parametrize("seed", range(4))
def test_never_above_the_cost_to_go_on_rearrangements(seed, form, name):
    rng = random.Random(seed)
    k = 3 if name == "manip" and form != "each" else 2 + seed % 2
    scene, formula = rearrangement_formula(rng, k, form)
    for dfa, make in ((build_dfa(formula), ObjectModel), (LazyDfa(formula), ResidualBound)):
        graph = ABSTRACTIONS[name](scene, tuple(dfa.propositions))
        raised = _check(graph, dfa, make(graph, dfa), Weights(graph))
        assert raised > 0  # objects on each other's bins: the term must say something
        _check(graph, dfa, make(graph, dfa), _weights(graph, rng, 2))


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("seed", range(30))
def test_never_above_the_cost_to_go_on_random_specs(seed, name):
    scene, dfa = random_spec_problem(seed)
    graph = ABSTRACTIONS[name](scene, tuple(dfa.propositions))
    rng = random.Random(seed)
    _check(graph, dfa, ObjectModel(graph, dfa), _weights(graph, rng, seed % 3))
    lazy = LazyDfa(random_spec_formula(seed)[1])
    graph = ABSTRACTIONS[name](scene, tuple(lazy.propositions))
    _check(graph, lazy, ResidualBound(graph, lazy), _weights(graph, rng, seed % 3))


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("seed", range(6))
def test_exact_at_the_start_of_a_rearrangement(seed, name):
    """Objects on a random derangement of their bins, k free spots, the final arrangement:
    the cycle bound at the start is the minimum (one extra relocation and approach per
    cycle), where the plain bound is below it."""
    rng = random.Random(seed)
    scene, dfa = rearrangement(rng, 3 + seed % 2, "final")
    graph = ABSTRACTIONS[name](scene, tuple(dfa.propositions))
    model = ObjectModel(graph, dfa)
    want = dijkstra(graph, dfa).stats.cost
    assert model.bound(graph.start(), dfa.initial) < want
    assert model.cycle_bound(graph.start(), dfa.initial) == want


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("form", ["final", "each"])
@pytest.mark.parametrize("seed", range(3))
def test_astar_and_gbfs_under_changing_weights(seed, form, name):
    """A* with the term costs what Dijkstra costs, and gbfs's proven lower bound stays at
    most the minimum, over rounds of weight changes and bans with one context."""
    rng = random.Random(seed)
    scene, dfa = rearrangement(rng, 3, form)
    graph = ABSTRACTIONS[name](scene, tuple(dfa.propositions))
    weights = Weights(graph)
    context, greedy = SearchContext(heuristic="objects"), SearchContext()
    edges = reachable_edges(graph, limit=3000)
    for _ in range(3):
        want = dijkstra(graph, dfa, weights)
        got = astar(graph, dfa, weights, context=context)
        assert got.status is want.status
        assert got.stats.cost == pytest.approx(want.stats.cost)
        fast = gbfs(graph, dfa, weights, context=greedy)
        if want.guide is not None:
            assert fast.stats.lower_bound <= want.stats.cost + 1e-9
            assert fast.stats.cost >= want.stats.cost - 1e-9
        perturb(rng, weights, edges, 6)
        weights.ban_pair(rng.choice(graph.layout.object_names), "T1")


def test_a_held_object_whose_goal_is_taken_pays_its_detour():
    """o1 held, its bin taken by o2, whose own bin is free: o1 must be put down elsewhere
    first and fetched again (one carry and one approach more), though o2 is in no cycle."""
    scene = tiny_scene([["a"], ["b"], [], []], [("o1", 2), ("o2", 0)])
    formula = ltl.Finally(ltl.And(ltl.Atom("o1", "a"), ltl.Atom("o2", "b")))
    dfa = build_dfa(formula)
    graph = ABSTRACTIONS["naive"](scene, tuple(dfa.propositions))
    model = ObjectModel(graph, dfa)
    held = graph.encode(AbstractState(objects=(GRIPPER, "T1"), ee="T3", grasped="o1", action=None))
    # put o1 down where it is (0), o2 to T2 (approach 1, carry 1), o1 (approach 1, carry 1)
    assert model.bound(held, dfa.initial) == 3.0
    assert model.cycle_bound(held, dfa.initial) == 4.0
    _check(graph, dfa, model, Weights(graph))


def test_components_are_strongly_connected_and_maximal():
    succ = {0: [1], 1: [2], 2: [0], 3: [4], 4: [3, 0], 5: [5]}
    comp = _components(succ)
    assert comp[0] == comp[1] == comp[2]
    assert comp[3] == comp[4] != comp[0]
    assert comp[5] not in (comp[0], comp[3])


def test_no_term_without_a_closed_group():
    """o1 on o2's bin, o2 on a bin no one wants: a chain, not a cycle (o2 can go home first),
    so the term adds nothing."""
    scene = tiny_scene([["a"], ["b"], ["c"], []], [("o1", 1), ("o2", 2)])
    formula = ltl.Finally(ltl.And(ltl.Atom("o1", "a"), ltl.Atom("o2", "b")))
    dfa = build_dfa(formula)
    graph = ABSTRACTIONS["naive"](scene, tuple(dfa.propositions))
    model = ObjectModel(graph, dfa)
    start = graph.start()
    assert model.cycle_bound(start, dfa.initial) == model.bound(start, dfa.initial)
    assert model.bound(start, dfa.initial) == dijkstra(graph, dfa).stats.cost
