"""The per-object bound: A* with it costs what Dijkstra costs (random rearrangements and random
specs, both abstractions, weights of every kind and pair bans); the bound never exceeds the true
cost-to-go and is consistent along every edge."""

from __future__ import annotations

import math
import random

import pytest
from _bound_checks import assert_consistent
from _random_problems import perturb, random_formula, random_scene, reachable_edges
from _tiny_scene import tiny_scene

from ltlmanip import ltl
from ltlmanip.abstraction import ABSTRACTIONS
from ltlmanip.automaton import build_dfa
from ltlmanip.planning import SearchContext, Weights, astar, check_guide, dijkstra
from ltlmanip.planning._objects import ObjectModel
from ltlmanip.planning._product import Q_BITS, Q_MASK, Product


def rearrangement(rng: random.Random, k: int, form: str):
    """k objects on a random derangement of k labelled bins, k free spots; a spec over them
    (as its minimal DFA)."""
    scene, formula = rearrangement_formula(rng, k, form)
    return scene, build_dfa(formula)


def rearrangement_formula(rng: random.Random, k: int, form: str):
    """The scene and formula of :func:`rearrangement`."""
    while True:
        start = list(range(k))
        rng.shuffle(start)
        if all(s != i for i, s in enumerate(start)):
            break
    labels = [[f"b{i + 1}"] for i in range(k)] + [[] for _ in range(k)]
    scene = tiny_scene(labels, [(f"o{i + 1}", s) for i, s in enumerate(start)])
    atoms = [ltl.Atom(f"o{i + 1}", f"b{i + 1}") for i in range(k)]
    if form == "final":
        formula: ltl.Formula = ltl.Finally(atoms[0])
        inner: ltl.Formula = atoms[0]
        for a in atoms[1:]:
            inner = ltl.And(inner, a)
        formula = ltl.Finally(inner)
    elif form == "each":
        formula = ltl.Finally(atoms[0])
        for a in atoms[1:]:
            formula = ltl.And(formula, ltl.Finally(a))
    else:  # in order
        formula = ltl.Finally(atoms[-1])
        for a in reversed(atoms[:-1]):
            formula = ltl.Finally(ltl.And(a, formula))
    return scene, formula


def random_spec_problem(seed: int):
    """A random small scene and a random co-safe spec, as its minimal DFA (with guards)."""
    scene, formula = random_spec_formula(seed)
    return scene, build_dfa(formula)


def random_spec_formula(seed: int):
    """The scene and formula of :func:`random_spec_problem`."""
    rng = random.Random(seed)
    scene = random_scene(rng)
    atoms = [f"{o.name}@{lab}" for o in scene.objects for lab in sorted(scene.labels)]
    chosen = rng.sample(atoms, min(len(atoms), rng.randint(1, 4)))
    return scene, ltl.Finally(random_formula(rng, chosen))


def _compare(scene, dfa, name: str, rng: random.Random, rounds: int = 4) -> None:
    """A* (per-object bound, one context for every round) equals Dijkstra, weights changing."""
    graph = ABSTRACTIONS[name](scene, tuple(dfa.propositions))
    weights = Weights(graph)
    context = SearchContext(heuristic="objects")
    edges = reachable_edges(graph, limit=3000)
    for r in range(rounds):
        want = dijkstra(graph, dfa, weights)
        got = astar(graph, dfa, weights, context=context)
        assert context.shared is not None and context.shared.objects is not None
        assert got.status is want.status
        assert got.stats.cost == pytest.approx(want.stats.cost)
        if got.guide is not None and r == 0:
            check_guide(scene, dfa, got.guide, abstraction=name)
        perturb(rng, weights, edges, 6)
        if got.guide is not None and rng.random() < 0.5:
            act = next((a for a in got.guide.actions if a.kind == "place"), None)
            if act is not None and act.obj is not None:
                weights.ban_pair(act.obj, act.location)


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("form", ["final", "each", "order"])
@pytest.mark.parametrize("seed", range(4))
def test_rearrangement_costs_what_dijkstra_costs(seed, form, name):
    rng = random.Random(seed)
    k = rng.randint(2, 3) if name == "naive" or form == "each" else rng.randint(2, 4)
    scene, dfa = rearrangement(rng, k, form)
    _compare(scene, dfa, name, rng, rounds=3)


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("seed", range(25))
def test_random_specs_cost_what_dijkstra_costs(seed, name):
    scene, dfa = random_spec_problem(seed)
    _compare(scene, dfa, name, random.Random(seed))


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("seed", range(12))
def test_bound_is_admissible_and_consistent(seed, name):
    """On every reachable product edge: h(s) <= w + h(s'), and h(s) <= Dijkstra's cost-to-go
    (checked at the start), under random weights."""
    rng = random.Random(100 + seed)
    scene, dfa = random_spec_problem(seed) if seed % 2 else rearrangement(rng, 2, "final")
    graph = ABSTRACTIONS[name](scene, tuple(dfa.propositions))
    weights = Weights(graph)
    perturb(rng, weights, reachable_edges(graph, limit=2000), 10)
    model = ObjectModel(graph, dfa)
    model.sync(weights.overrides)
    prod = Product(graph, dfa)
    start = prod.start()
    h = lambda pn: model.bound(pn >> Q_BITS, prod.states[pn & Q_MASK])  # noqa: E731
    want = dijkstra(graph, dfa, weights).stats.cost
    assert h(start) <= want + 1e-9
    assert_consistent(graph, prod, weights, h)


def test_a_cube_no_location_satisfies_gives_inf():
    """F(o1@a & o1@b) where no location carries both labels: no cube the scene can satisfy
    leads to acceptance, so the bound proves it unreachable."""
    scene = tiny_scene([["a"], ["b"], []], [("o1", 2)])
    dfa = build_dfa(ltl.Finally(ltl.And(ltl.Atom("o1", "a"), ltl.Atom("o1", "b"))))
    graph = ABSTRACTIONS["manip"](scene, tuple(dfa.propositions))
    model = ObjectModel(graph, dfa)
    assert model.cubes  # the DFA has the cube; the model dropped it as unsatisfiable
    assert model.bound(graph.start(), dfa.initial) == math.inf


def test_each_object_carry_adds_up():
    """Two objects each one carry from its bin: the bound is both carries plus the approaches
    (start area -> first object: 1; second object from another location: 2)."""
    scene = tiny_scene([["a"], ["b"], [], []], [("o1", 1), ("o2", 0)])
    formula = ltl.Finally(ltl.And(ltl.Atom("o1", "a"), ltl.Atom("o2", "b")))
    dfa = build_dfa(formula)
    graph = ABSTRACTIONS["manip"](scene, tuple(dfa.propositions))
    model = ObjectModel(graph, dfa)
    assert model.bound(graph.start(), dfa.initial) == 2 + 2 + 1 + 2
    # the swap needs a free spot: to o1 (1), o1 to T3 (2), to o2 (2), o2 to T2 (2), to o1 (2),
    # o1 to T1 (2)
    assert dijkstra(graph, dfa).stats.cost == 1 + 2 + 2 + 2 + 2 + 2
