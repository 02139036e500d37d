"""Weights: per-transition overrides and per-(object, location) bans seen by every search."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from ltlmanip.abstraction import ABSTRACTIONS
from ltlmanip.automaton import build_dfa
from ltlmanip.errors import UnknownNameError
from ltlmanip.ltl import parse_file
from ltlmanip.planning import (
    SEARCHES,
    SearchContext,
    SearchStatus,
    Weights,
    check_guide,
    dijkstra,
)

ROOT = Path(__file__).resolve().parents[1]


def _problem(scene_name: str, spec: str, abstraction: str):
    from ltlmanip.scene import load_scene

    scene = load_scene(ROOT / "scenes" / f"{scene_name}.toml")
    dfa = build_dfa(parse_file(ROOT / "specs" / f"{spec}.ltl"))
    return scene, dfa, ABSTRACTIONS[abstraction](scene, dfa.propositions)


def _pairs(guide) -> set[tuple[str, str]]:
    return {(a.obj, a.location) for a in guide.actions if a.kind in ("grasp", "place")}


def test_ban_pair_names_are_checked_and_recorded():
    _, _, graph = _problem("serving", "serving_phi4", "manip")
    weights = Weights(graph)
    weights.ban_pair("can", "T3")
    assert weights.banned_pairs == frozenset({("can", "T3")})
    with pytest.raises(UnknownNameError, match=r"unknown object 'cn'.*did you mean 'can'"):
        weights.ban_pair("cn", "T3")
    with pytest.raises(UnknownNameError, match="unknown location 'T99'"):
        weights.ban_pair("can", "T99")


@pytest.mark.parametrize("abstraction", sorted(ABSTRACTIONS))
def test_every_search_avoids_a_banned_pair(abstraction):
    scene, dfa, graph = _problem("bar_k3", "bar_phi3_k3", abstraction)
    weights = Weights(graph)
    first = dijkstra(graph, dfa, weights).guide
    place = next(a for a in first.actions if a.kind == "place")  # each label has two spots
    pair = (place.obj, place.location)
    weights.ban_pair(*pair)
    ref = dijkstra(graph, dfa, weights)
    assert ref.found and pair not in _pairs(ref.guide)
    assert ref.stats.cost >= first.cost
    for name, search in SEARCHES.items():
        got = search(graph, dfa, weights, context=SearchContext())
        bound = {"wastar": 2.0, "gbfs": math.inf}.get(name, 1.0)  # gbfs: satisficing
        assert ref.stats.cost <= got.stats.cost <= bound * ref.stats.cost, name
        assert pair not in _pairs(got.guide), name
        assert weights.path_cost(got.guide.nodes) == pytest.approx(got.guide.cost)
        check_guide(scene, dfa, got.guide, abstraction=abstraction)


@pytest.mark.parametrize("abstraction", sorted(ABSTRACTIONS))
def test_a_spec_needing_only_banned_pairs_is_unsatisfiable_at_the_start(abstraction):
    _, dfa, graph = _problem("serving", "serving_phi4", abstraction)
    weights = Weights(graph)
    weights.ban_pair("can", "T3")  # T3 is the only trash spot: F can@trash is impossible
    context = SearchContext()
    result = SEARCHES["astar"](graph, dfa, weights, context=context)
    assert result.status is SearchStatus.UNSATISFIABLE and result.stats.generated == 1
    shared = context.get(graph, dfa)
    start = shared.product.start()
    assert shared.heuristic(start >> 24, shared.product.states[start & ((1 << 24) - 1)]) == math.inf
    assert dijkstra(graph, dfa, weights).status is SearchStatus.UNSATISFIABLE


def test_a_ban_reaches_a_reused_context_and_weights_report_inf():
    _, dfa, graph = _problem("bar_k3_occupied", "bar_phi1", "manip")
    weights = Weights(graph)
    context = SearchContext()
    first = SEARCHES["astar"](graph, dfa, weights, context=context)
    grasp = next(a for a in first.guide.actions if a.kind == "grasp")
    u, v = first.guide.nodes[grasp.start], first.guide.nodes[grasp.end]
    assert weights.weight(u, v) == 0.0
    weights.ban_pair(grasp.obj, grasp.location)
    assert weights.weight(u, v) == math.inf
    again = SEARCHES["astar"](graph, dfa, weights, context=context)
    ref = dijkstra(graph, dfa, weights)
    assert again.status is ref.status
    assert again.stats.cost == ref.stats.cost
    if again.found:
        assert (grasp.obj, grasp.location) not in _pairs(again.guide)
