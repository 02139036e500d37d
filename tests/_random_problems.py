"""Random small task-planning problems built in code: scenes, co-safe specs, weight updates."""

from __future__ import annotations

import math
import random
from collections import deque

from _tiny_scene import tiny_scene

from ltlmanip import ltl
from ltlmanip.automaton import LazyDfa

LABELS = ("a", "b", "c")


def random_scene(rng: random.Random):
    """3-5 locations with random labels, 1-3 objects, a star graph or two joined areas."""
    n = rng.randint(3, 5)
    labels = [[lab for lab in LABELS if rng.random() < 0.3] for _ in range(n)]
    labels[rng.randrange(n)].append(rng.choice(LABELS[:2]))
    labels = [sorted(set(x)) for x in labels]
    m = rng.randint(1, min(3, n - 1))
    spots = rng.sample(range(n), m)
    objects = [(f"o{i}", spots[i]) for i in range(m)]
    names = [f"T{i + 1}" for i in range(n)]
    if rng.random() < 0.5:
        areas, edges = ("I",), None
    else:  # two areas; each location on one or both; the areas joined
        areas = ("I", "J")
        edges = [("I", "J")]
        for name in names:
            side = rng.choice(("I", "J", "IJ"))
            edges += [(area, name) for area in side]
        edges = tuple(edges)
    start = rng.choice(("I", "I", names[rng.randrange(n)]))
    return tiny_scene(labels, objects, areas=areas, edges=edges, start=start)


def random_formula(rng: random.Random, atoms: list[str], depth: int = 3) -> ltl.Formula:
    """A syntactically co-safe formula (NNF over F, U, X, &, |, literals)."""
    if depth == 0 or rng.random() < 0.25:
        atom = ltl.Atom(*rng.choice(atoms).split("@"))
        return ltl.Not(atom) if rng.random() < 0.2 else atom
    op = rng.choice(("F", "F", "&", "&", "|", "U", "X"))
    sub = lambda: random_formula(rng, atoms, depth - 1)  # noqa: E731
    if op == "F":
        return ltl.Finally(sub())
    if op == "X":
        return ltl.Next(sub())
    if op == "&":
        return ltl.And(sub(), sub())
    if op == "|":
        return ltl.Or(sub(), sub())
    return ltl.Until(sub(), sub())


def random_problem(seed: int):
    """(scene, dfa) for ``seed``; the spec mentions 1-4 propositions of the scene.

    The DFA is the lazy progression automaton (the minimal one is covered by
    the bundled specs).
    """
    rng = random.Random(seed)
    scene = random_scene(rng)
    labels = sorted(scene.labels)
    atoms = [f"{o.name}@{lab}" for o in scene.objects for lab in labels]
    start = {f"{o.name}@{lab}" for o in scene.objects for lab in scene.location(o.initial).labels}
    for _ in range(20):  # prefer specs the start does not already satisfy
        chosen = rng.sample(atoms, min(len(atoms), rng.randint(1, 4)))
        formula = ltl.Finally(random_formula(rng, chosen))
        dfa = LazyDfa(formula)
        letter = dfa.mask(start)
        if not dfa.is_accepting(dfa.step_mask(dfa.initial, letter)):
            break
    return scene, dfa


def reachable_edges(graph, limit: int = 4000) -> list[tuple[int, int, float]]:
    """Transitions (u, v, initial weight) of the abstraction reachable from its start."""
    seen, queue, out = {graph.start()}, deque([graph.start()]), []
    while queue and len(seen) < limit:
        u = queue.popleft()
        for v, w in graph.successors(u):
            out.append((u, v, w))
            if v not in seen:
                seen.add(v)
                queue.append(v)
    return out


WEIGHTS = (0.0, 0.0, 0.5, 2.0, 3.5, math.inf)


def perturb(rng: random.Random, weights, transitions, count: int) -> None:
    """Set ``count`` random transitions to random weights (zeros and infinities included)."""
    for u, v, _ in rng.sample(transitions, min(count, len(transitions))):
        weights.set(u, v, rng.choice(WEIGHTS))
