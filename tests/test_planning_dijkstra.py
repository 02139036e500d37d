"""Dijkstra over abstraction x DFA: optimal, deterministic, unsatisfiable, weights."""

from __future__ import annotations

import math

import pytest
from _tiny_dfa import EventuallyAll, Never, Sequenced
from _tiny_scene import tiny_scene

from ltlmanip.abstraction import ABSTRACTIONS
from ltlmanip.planning import SEARCHES, SearchStatus, Weights, check_guide, dijkstra

SCENE = tiny_scene([["cus1"], ["cus2"], ["trash"], [], []], [("can", 3), ("snack", 4), ("tip", 0)])
DFAS = [
    EventuallyAll(("can@trash",)),
    EventuallyAll(("snack@cus1", "snack@cus2")),
    Sequenced(("can@trash", "snack@cus1", "tip@cus2")),
    Sequenced(("snack@cus2", "tip@cus2")),  # tip must wait for the snack to leave cus2
]


def reference_cost(graph, dfa) -> float:
    """Bellman-Ford style relaxation over the explicit product: independent of the search."""
    start = (graph.start(), dfa.step_mask(dfa.initial, graph.letter(graph.start())))
    dist, frontier = {start: 0.0}, [start]
    while frontier:
        nxt = []
        for u, q in frontier:
            for v, w in graph.successors(u):
                node = (v, dfa.step_mask(q, graph.letter(v)))
                if dist[(u, q)] + w < dist.get(node, math.inf):
                    dist[node] = dist[(u, q)] + w
                    nxt.append(node)
        frontier = nxt
    return min((d for (_, q), d in dist.items() if dfa.is_accepting(q)), default=math.inf)


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("dfa", DFAS, ids=lambda d: f"{type(d).__name__}{len(d.propositions)}")
def test_guide_is_accepted_and_of_minimum_cost(name, dfa):
    graph = ABSTRACTIONS[name](SCENE, dfa.propositions)
    result = dijkstra(graph, dfa)
    assert result.status is SearchStatus.FOUND and result.abstraction == name
    check_guide(SCENE, dfa, result.guide, abstraction=name)
    assert result.stats.cost == result.guide.cost == reference_cost(graph, dfa)
    assert result.stats.generated >= result.stats.expanded > 0
    assert Weights(graph).path_cost(result.guide.nodes) == result.guide.cost


@pytest.mark.parametrize("dfa", DFAS, ids=lambda d: f"{type(d).__name__}{len(d.propositions)}")
def test_both_abstractions_need_the_same_actions(dfa):
    counts = {}
    for name, cls in ABSTRACTIONS.items():
        guide = dijkstra(cls(SCENE, dfa.propositions), dfa).guide
        counts[name] = (
            guide.counts()["grasp"],
            guide.counts()["place"],
            guide.counts()["move"] + guide.counts()["hold"],
        )
    assert counts["manip"] == counts["naive"]


def test_runs_are_deterministic():
    dfa = DFAS[2]
    graph = ABSTRACTIONS["manip"](SCENE, dfa.propositions)
    first, second = dijkstra(graph, dfa), dijkstra(graph, dfa)
    assert first.guide.nodes == second.guide.nodes
    assert first.stats.generated == second.stats.generated


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
def test_unsatisfiable_generates_the_whole_reachable_product(name):
    dfa = Never(("can@trash", "can@cus1"))
    graph = ABSTRACTIONS[name](SCENE, dfa.propositions)
    result = dijkstra(graph, dfa)
    assert result.status is SearchStatus.UNSATISFIABLE and result.guide is None
    assert result.stats.generated == type(graph).reachable_size(SCENE)
    assert result.stats.cost == math.inf


def test_infinite_weight_forbids_a_transition_and_zero_makes_it_free():
    dfa = EventuallyAll(("can@trash",))
    graph = ABSTRACTIONS["manip"](SCENE, dfa.propositions)
    base = dijkstra(graph, dfa)
    weights = Weights(graph)
    first_move = base.guide.transitions[0]
    weights.set(*first_move, math.inf)
    detour = dijkstra(graph, dfa, weights)
    check_guide(SCENE, dfa, detour.guide, abstraction="manip")
    assert first_move not in detour.guide.transitions
    assert detour.stats.cost >= base.stats.cost
    solved = Weights(graph)
    solved.set_many(base.guide.transitions, 0.0)
    free = dijkstra(graph, dfa, solved)
    assert free.stats.cost == 0.0 and free.guide.nodes == base.guide.nodes


def test_forbidding_every_grasp_of_the_can_makes_the_task_unsatisfiable():
    dfa = EventuallyAll(("can@trash",))
    graph = ABSTRACTIONS["naive"](SCENE, dfa.propositions)
    weights = Weights(graph)
    from test_abstraction_manipulation import reachable

    for u, succ in reachable(graph).items():
        for v, _ in succ:
            a, b = graph.decode(u), graph.decode(v)
            if a.grasped is None and b.grasped == "can":
                weights.set(u, v, math.inf)
    assert dijkstra(graph, dfa, weights).status is SearchStatus.UNSATISFIABLE


def test_deadline_raises_timeout():
    from ltlmanip.errors import PlanningTimeoutError

    scene = tiny_scene([[]] * 8 + [["cus1"]], [(f"o{i}", i) for i in range(4)])
    dfa = Never(("o0@cus1", "o1@cus1"))
    with pytest.raises(PlanningTimeoutError):
        dijkstra(ABSTRACTIONS["naive"](scene, dfa.propositions), dfa, deadline=0.0)


def test_registry_and_weight_validation():
    assert SEARCHES["dijkstra"] is dijkstra
    graph = ABSTRACTIONS["manip"](SCENE, ())
    weights = Weights(graph)
    with pytest.raises(KeyError):
        weights.set(graph.start(), graph.start(), 1.0)
    v, w = graph.successors(graph.start())[0]
    assert weights.weight(graph.start(), v) == w == 1.0
    with pytest.raises(ValueError):
        weights.set(graph.start(), v, -1.0)
    assert weights.add(graph.start(), v, 2.5) == 3.5
    weights.reset(graph.start(), v)
    assert weights.weight(graph.start(), v) == 1.0
