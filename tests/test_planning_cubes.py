"""The bottleneck paths of the per-object bounds: per row, object and position, the least over
paths to acceptance of the largest value asked on the path, against an enumeration of every
simple path (random graphs with cycles, shared and distinct rows)."""

from __future__ import annotations

import math
import random

import pytest

from ltlmanip.planning._cubes import bottleneck

INF = math.inf


def simple_paths(edges, src: int, accepting: set[int], seen: frozenset[int]):
    """Every simple path (as edge indices) from ``src`` to an accepting row."""
    if src in accepting:
        yield []
    for e, (a, b, _) in enumerate(edges):
        if a == src and b not in seen:
            for rest in simple_paths(edges, b, accepting, seen | {b}):
                yield [e, *rest]


def enumerated(rows, accepting, edges, asks, bounds, m):
    """The bottleneck values by enumeration: cycles never lower a max, so simple paths do."""
    out = []
    for k, (least, top) in enumerate(bounds):
        per_row = []
        for r in range(rows):
            best = [list(top) for _ in range(m)]
            for path in simple_paths(edges, r, set(accepting), frozenset({r})):
                for i in range(m):
                    worst = list(least)
                    for e in path:
                        if i in asks[e]:
                            worst = [max(x, y) for x, y in zip(worst, asks[e][i][k], strict=True)]
                    best[i] = [min(x, y) for x, y in zip(best[i], worst, strict=True)]
            per_row.append([tuple(b) for b in best])
        out.append(per_row)
    return out


@pytest.mark.parametrize("seed", range(40))
def test_bottleneck_equals_path_enumeration(seed):
    rng = random.Random(seed)
    rows, m, width = rng.randint(1, 5), rng.randint(1, 3), rng.randint(1, 4)
    accepting = rng.sample(range(rows), rng.randint(0, min(2, rows)))
    edges = []
    for _ in range(rng.randint(0, 9)):
        a, b = rng.randrange(rows), rng.randrange(rows)
        if a != b:
            edges.append((a, b, ()))
    pool = [tuple(rng.choice((0.0, 1.0, 2.0, 3.0, INF)) for _ in range(width)) for _ in range(3)]
    flags = [tuple(rng.random() < 0.5 for _ in range(width)) for _ in range(2)]
    asks = [
        {i: (rng.choice(pool), rng.choice(flags)) for i in range(m) if rng.random() < 0.6}
        for _ in edges
    ]
    bounds = [((0.0,) * width, (INF,) * width), ((False,) * width, (True,) * width)]
    got = bottleneck(rows, accepting, edges, asks, bounds, m)
    assert got == enumerated(rows, accepting, edges, asks, bounds, m)
