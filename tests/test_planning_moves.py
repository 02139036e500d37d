"""The move distances of the per-object bounds: breadth-first at the start and updated in place
when the loop lowers a move's cost, they equal a Floyd-Warshall over the lowest costs seen
(both abstractions, random scenes, weights of every kind)."""

from __future__ import annotations

import math
import random

import pytest
from _random_problems import WEIGHTS, random_scene, reachable_edges

from ltlmanip.abstraction import ABSTRACTIONS, Moves
from ltlmanip.planning import Weights
from ltlmanip.planning._moves import MoveCosts

INF = math.inf


def floyd_warshall(costs: list[list[float]]) -> list[list[float]]:
    """All-pairs distances of a cost matrix, the textbook triple loop."""
    d = [row[:] for row in costs]
    size = len(d)
    for k in range(size):
        for i in range(size):
            for j in range(size):
                if d[i][k] + d[k][j] < d[i][j]:
                    d[i][j] = d[i][k] + d[k][j]
    return d


def initial_costs(graph) -> list[list[float]]:
    """Each move's cost before any weight: 1 along the abstraction's moves, 0 to stay."""
    lay = graph.layout
    size, n = len(lay.node_names), len(lay.location_names)
    c = [[0.0 if a == b else INF for b in range(size)] for a in range(size)]
    for a in range(size):
        targets = lay.neighbours[a] if graph.moves is Moves.GRAPH else range(n)
        for b in targets:
            if b != a:
                c[a][b] = 1.0
    return c


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("seed", range(15))
def test_distances_equal_floyd_warshall_as_weights_fall(seed, name):
    rng = random.Random(seed)
    scene = random_scene(rng)
    graph = ABSTRACTIONS[name](scene, ())
    moves = MoveCosts(graph)
    lay = graph.layout
    node = {x: i for i, x in enumerate(lay.node_names)}
    costs = initial_costs(graph)
    assert moves.d == floyd_warshall(costs)
    weights = Weights(graph)
    edges = reachable_edges(graph, limit=2000)
    for _ in range(4):
        for u, v, _ in rng.sample(edges, min(8, len(edges))):
            w = rng.choice(WEIGHTS)
            weights.set(u, v, w)
            a, b = graph.decode(u), graph.decode(v)
            if a.ee != b.ee and a.objects == b.objects:  # a move: the lowest cost counts
                i, j = node[a.ee], node[b.ee]
                costs[i][j] = min(costs[i][j], w)
        before = [row[:] for row in moves.d]
        changed = moves.sync(weights.overrides)
        want = floyd_warshall(costs)
        assert moves.d == want
        assert changed == (want != before)
        n = moves.n_loc
        step = min((want[a][b] for a in range(n) for b in range(n) if a != b), default=INF)
        assert moves.step == step


def test_a_raised_weight_keeps_the_lower_cost():
    """Weights going back up (or to inf) never raise the distances: still lower bounds."""
    rng = random.Random(3)
    scene = random_scene(rng)
    graph = ABSTRACTIONS["manip"](scene, ())
    moves = MoveCosts(graph)
    weights = Weights(graph)
    u, v, _ = next(
        e for e in reachable_edges(graph) if graph.decode(e[0]).ee != graph.decode(e[1]).ee
    )
    weights.set(u, v, 0.0)
    assert moves.sync(weights.overrides)
    lowered = [row[:] for row in moves.d]
    weights.set(u, v, INF)
    assert not moves.sync(weights.overrides)
    assert moves.d == lowered
