"""The cycle term: objects standing on each other's goals need one relocation per cycle.

The per-object bound (:func:`~ltlmanip.planning._moves.object_bound`)
counts each object's carry and one approach per object to grasp. It does
not see that objects standing on each other's only goals (o1 on o2's bin,
o2 on o1's) cannot go there directly: with one location per object, the
first of them to leave its place goes somewhere else first. This module
adds what that costs, from each object's *must-rest set* at the node's DFA
state: a set of locations the object must rest at, at some later instant,
on every accepted continuation (None when there is no such set: the spec
does not insist, or insists on something else).

For a product node, the *candidates* are the resting objects whose must
set is non-empty, does not contain their own location, and is occupied
entirely by other candidates (a fixpoint). Candidate a points at the
occupants of its must set; a terminal strongly connected component S of
that graph is closed: every member's must set is held by members of S.
For each such S, and for a held object whose must set is entirely
occupied by resting objects, the bound is raised by

    min over a in S of (max(carry_a, H_a) - carry_a) + step

with H_a the cheapest carry from a's position through a location outside
S's spots (for a held object: through a free location) into its must set,
and ``step`` the least move between two distinct locations. The proof
(``docs/search.md``, "The cycle term"): the first member placed away from
its own spot lands outside every member's must set, so its hold moves are
at least H_a, and it must be grasped again after the occupant of its goal
left, from a location another object was just placed at: one more empty
approach of at least ``step``, before a grasp the per-object bound does
not count. Different components name different objects, so their terms
add up.

The term makes the bound admissible but not consistent (grasping a
member breaks the component while its detour is still ahead), so only the
searches that stay exact with an admissible h take it: A* with reopening
and greedy search (:meth:`~ltlmanip.planning._moves.ProductBound.cycle_bound`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ltlmanip.planning._moves import MoveCosts

INF = math.inf

Musts = Sequence[frozenset[int] | None]
"""Per object (scene order): the locations it must rest at, at some later instant, on every
accepted continuation; None where no such set is known."""


def cycle_extra(
    moves: MoveCosts, node: int, carries: Sequence[Sequence[float]], musts: Musts
) -> float:
    """What objects blocking each other's must sets add to the per-object bound of
    abstraction node ``node`` (see the module), given each object's carry row."""
    ee, held, locs = moves.world(node)
    n = moves.n_loc
    occupant = {loc: i for i, loc in enumerate(locs) if loc >= 0}
    step = moves.step if moves.step < INF else 0.0
    d = moves.d
    extra = 0.0
    if held:
        h = locs.index(-1)
        must = musts[h]
        if must and all(loc in occupant for loc in must):
            into = moves.carry(must)
            via = min((d[ee][y] + into[y] for y in range(n) if y not in occupant), default=INF)
            extra += max(carries[h][n + ee], via) - carries[h][n + ee] + step
    for group in _closed_groups(locs, occupant, musts):
        spots = {locs[a] for a in group}
        best = INF
        for a in group:
            must = musts[a]
            assert must is not None
            p, into = locs[a], moves.carry(must)
            via = min((d[p][y] + into[y] for y in range(n) if y not in spots), default=INF)
            best = min(best, max(carries[a][p], via) - carries[a][p])
        extra += best + step
    return extra


def _closed_groups(locs: list[int], occupant: dict[int, int], musts: Musts) -> list[list[int]]:
    """The terminal strongly connected components of the candidates' blocking graph."""
    want: dict[int, frozenset[int]] = {}
    for i, loc in enumerate(locs):
        must = musts[i]
        if loc >= 0 and must and loc not in must:
            want[i] = must
    changed = True
    while changed:  # drop candidates whose must set is not held by candidates
        changed = False
        for i in list(want):
            if any(occupant.get(loc) not in want for loc in want[i]):
                del want[i]
                changed = True
    if not want:
        return []
    succ = {i: sorted({occupant[loc] for loc in must}) for i, must in want.items()}
    comp = _components(succ)
    groups: dict[int, list[int]] = {}
    for i, c in comp.items():
        groups.setdefault(c, []).append(i)
    leaves = {c for c in groups if all(comp[j] == c for i in groups[c] for j in succ[i])}
    return [sorted(groups[c]) for c in sorted(leaves)]


def _components(succ: dict[int, list[int]]) -> dict[int, int]:
    """Strongly connected component id of every vertex (Tarjan's algorithm, iteratively)."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    comp: dict[int, int] = {}
    stack: list[int] = []
    on: set[int] = set()
    counter = 0
    for root in sorted(succ):
        if root in index:
            continue
        work = [(root, 0)]
        while work:
            v, k = work.pop()
            if k == 0:
                index[v] = low[v] = counter
                counter += 1
                stack.append(v)
                on.add(v)
            nbs = succ[v]
            if k < len(nbs):
                work.append((v, k + 1))
                w = nbs[k]
                if w not in index:
                    work.append((w, 0))
                elif w in on:
                    low[v] = min(low[v], index[w])
                continue
            if low[v] == index[v]:
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp[w] = v
                    if w == v:
                        break
            if work:
                u = work[-1][0]
                low[u] = min(low[u], low[v])
    return comp
