"""A* and weighted A*: Dijkstra's cost on bundled and random problems, under changing weights."""

from __future__ import annotations

import math
import random
from pathlib import Path

import pytest
from _random_problems import perturb, random_problem, reachable_edges
from _tiny_dfa import EventuallyAll

from ltlmanip.abstraction import ABSTRACTIONS
from ltlmanip.automaton import build_dfa
from ltlmanip.ltl import parse_file
from ltlmanip.planning import (
    SEARCHES,
    SearchContext,
    SearchStatus,
    Weights,
    astar,
    check_guide,
    dijkstra,
    wastar,
)
from ltlmanip.scene import load_scene

ROOT = Path(__file__).resolve().parents[1]
SLOW = pytest.mark.slow
BUNDLED = [
    ("bar_k3_occupied", "bar_phi1"),
    pytest.param("bar_k3_occupied", "bar_phi2", marks=SLOW),
    pytest.param("bar_k3", "bar_phi2", marks=SLOW),
    ("bar_k2", "bar_phi3_k2"),
    ("bar_k3", "bar_phi3_k3"),
    ("bar_k4", "bar_phi3_k4"),
    pytest.param("bar_k5", "bar_phi3_k5", marks=SLOW),
    ("serving", "serving_phi4"),
    ("serving_L8_O3", "serving_phi4"),
    pytest.param("serving_L10_O3", "serving_phi4", marks=SLOW),
    pytest.param("serving_L12_O3", "serving_phi4", marks=SLOW),
    ("serving_L6_O4", "serving_phi4"),
    pytest.param("serving_L6_O5", "serving_phi4", marks=SLOW),
    ("serving", "serving_unsat"),
]


def _load(scene: str, spec: str):
    return load_scene(ROOT / "scenes" / f"{scene}.toml"), build_dfa(
        parse_file(ROOT / "specs" / f"{spec}.ltl")
    )


def test_registered():
    assert SEARCHES["astar"] is astar and SEARCHES["wastar"] is wastar


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize(("scene_name", "spec"), BUNDLED)
def test_bundled_pairs_cost_what_dijkstra_costs(scene_name, spec, name):
    scene, dfa = _load(scene_name, spec)
    graph = ABSTRACTIONS[name](scene, dfa.propositions)
    ref, got = dijkstra(graph, dfa), astar(graph, dfa)
    assert got.status is ref.status and got.search == "astar"
    assert got.stats.cost == ref.stats.cost
    if got.guide is not None:
        check_guide(scene, dfa, got.guide, abstraction=name)
        assert got.guide.cost == Weights(graph).path_cost(got.guide.nodes)
        assert got.stats.generated < ref.stats.generated


def _synergy_rounds(seed: int, name: str, rounds: int = 4):
    """Search, change weights on and off the guide (zeros, infinities), search again."""
    scene, dfa = random_problem(seed)
    graph = ABSTRACTIONS[name](scene, dfa.propositions)
    weights = Weights(graph)
    rng = random.Random(seed)
    transitions = reachable_edges(graph)
    context = SearchContext()  # one per run, as the loop owns one
    for _ in range(rounds):
        ref = dijkstra(graph, dfa, weights)
        got = astar(graph, dfa, weights, context=context)
        factor = rng.choice((1.25, 2.0))
        bounded = wastar(graph, dfa, weights, weight=factor, context=context)
        yield scene, dfa, graph, weights, ref, got, (bounded, factor)
        guide = got.guide
        if guide is not None and guide.transitions:  # as the loop does: solve or fail a run
            run = rng.sample(guide.transitions, rng.randint(1, len(guide.transitions)))
            weights.set_many(run, rng.choice((0.0, 0.0, 1.5, math.inf)))
        perturb(rng, weights, transitions, rng.randint(0, 6))
        if rng.random() < 0.3:  # per-pair learning: ban a pair the guide used, or any pair
            lay = graph.layout
            weights.ban_pair(rng.choice(lay.object_names), rng.choice(lay.location_names))


@pytest.mark.parametrize("seed", range(150))
@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
def test_random_problems_under_weight_updates(seed, name):
    for scene, dfa, _, weights, ref, got, (bounded, factor) in _synergy_rounds(seed, name):
        assert got.status is ref.status is bounded.status
        assert got.stats.cost == pytest.approx(ref.stats.cost)
        if ref.guide is None:
            continue
        assert ref.stats.cost <= bounded.stats.cost <= factor * ref.stats.cost + 1e-9
        for result in (got, bounded):
            check_guide(scene, dfa, result.guide, abstraction=name)
            assert result.guide.cost == pytest.approx(weights.path_cost(result.guide.nodes))


def test_the_context_is_built_once_and_reused():
    scene, dfa = _load("bar_k4", "bar_phi3_k4")
    graph = ABSTRACTIONS["manip"](scene, dfa.propositions)
    weights = Weights(graph)
    ctx = SearchContext()
    first = astar(graph, dfa, weights, context=ctx)
    shared = ctx.get(graph, dfa)
    weights.set_many(first.guide.transitions[:4], 0.0)
    second = astar(graph, dfa, weights, context=ctx)
    assert ctx.get(graph, dfa) is shared and ctx.searches == 2
    assert second.stats.cost == dijkstra(graph, dfa, weights).stats.cost < first.stats.cost
    other = build_dfa(parse_file(ROOT / "specs" / "bar_phi3_k4.ltl"))
    assert ctx.get(graph, other) is not shared  # another DFA object gets its own
    assert SearchContext().get(graph, dfa) is not shared  # nothing shared between runs


def test_deterministic():
    scene, dfa = _load("serving", "serving_phi4")
    runs = [astar(ABSTRACTIONS["manip"](scene, dfa.propositions), dfa) for _ in range(2)]
    assert runs[0].guide == runs[1].guide
    assert runs[0].stats.generated == runs[1].stats.generated


def test_unsatisfiable_is_reported_without_search():
    scene, dfa = _load("serving", "serving_unsat")
    result = astar(ABSTRACTIONS["manip"](scene, dfa.propositions), dfa)
    assert result.status is SearchStatus.UNSATISFIABLE and result.guide is None
    assert result.stats.cost == math.inf and result.stats.generated == 1


def test_weight_below_one_is_refused():
    scene, _ = _load("serving", "serving_phi4")
    dfa = EventuallyAll(("can@trash",))
    with pytest.raises(ValueError, match=">= 1"):
        astar(ABSTRACTIONS["naive"](scene, dfa.propositions), dfa, weight=0.5)
