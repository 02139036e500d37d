"""The limits on building A*'s heuristic: the search's deadline and memory budget hold there too."""

from __future__ import annotations

from pathlib import Path
from time import perf_counter

import pytest

from ltlmanip.abstraction import ABSTRACTIONS
from ltlmanip.errors import PlanningTimeoutError, SearchMemoryError
from ltlmanip.planning import SearchContext, Weights, astar
from ltlmanip.planning._budget import VALUE_BYTES, BuildLimits
from ltlmanip.planning._heuristic import ProductHeuristic
from ltlmanip.planning._relaxed import RelaxedGraph
from ltlmanip.problem import load_problem

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def bar():
    problem = load_problem(ROOT / "scenes/bar_k3_occupied.toml", ROOT / "specs/bar_phi2.ltl")
    return ABSTRACTIONS["manip"](problem.scene, problem.dfa.propositions), problem.dfa


def test_a_passed_deadline_stops_the_build_with_a_timeout():
    with pytest.raises(PlanningTimeoutError, match="building the search heuristic"):
        BuildLimits(deadline=perf_counter() - 1).check("a test", 0)
    BuildLimits(deadline=perf_counter() + 60, max_memory=None).check("a test", 10**15)


def test_the_relaxed_graph_is_held_to_the_budget_by_its_estimate(bar):
    graph, _ = bar
    size = RelaxedGraph(graph).bytes
    RelaxedGraph(graph, BuildLimits(max_memory=size, problem="bar"))  # exactly enough
    with pytest.raises(SearchMemoryError, match="relaxed graph of 2,220 nodes, on bar"):
        RelaxedGraph(graph, BuildLimits(max_memory=size - 1, problem="bar"))


def test_the_relaxed_product_is_held_to_the_budget_before_its_values_are_computed(bar):
    graph, dfa = bar
    h = ProductHeuristic(graph, dfa)
    needed = h.graph.bytes + len(h.states) * h.num_nodes * VALUE_BYTES
    ProductHeuristic(graph, dfa, BuildLimits(max_memory=needed))
    with pytest.raises(SearchMemoryError, match=r"relaxed product \(28 DFA states x 2,220"):
        ProductHeuristic(graph, dfa, BuildLimits(max_memory=needed - 1))


def test_astar_passes_its_deadline_and_budget_to_the_heuristic_it_builds(bar):
    graph, dfa = bar
    context = SearchContext()
    with pytest.raises(PlanningTimeoutError, match="building the search heuristic"):
        astar(graph, dfa, deadline=perf_counter(), context=context)
    with pytest.raises(SearchMemoryError, match="heuristic stopped") as err:
        astar(graph, dfa, max_memory=100_000, context=context)
    assert "4 objects, 8 locations (manip abstraction)" in str(err.value)
    assert context.shared is None  # nothing half-built is kept for the next search
    assert astar(graph, dfa, context=context).guide is not None


def test_a_rebuild_stopped_by_the_budget_is_redone_by_the_next_search(bar):
    """drink1 banned at both cus2 spots: phi2 is unsatisfiable, which the rebuilt values show
    at the start (one node). A rebuild that hit the budget must not leave the old values."""
    graph, dfa = bar
    context = SearchContext()
    weights = Weights(graph)
    assert astar(graph, dfa, weights, context=context).guide is not None
    for spot in ("C2a", "C2b"):
        weights.ban_pair("drink1", spot)
    with pytest.raises(SearchMemoryError, match="relaxed product"):
        astar(graph, dfa, weights, max_memory=100_000, context=context)
    result = astar(graph, dfa, weights, context=context)
    assert result.guide is None and result.stats.generated == 1
