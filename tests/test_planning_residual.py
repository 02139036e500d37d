"""The residual bound of a lazily stepped DFA: 0 on accepting states, admissible and consistent
along every edge, A* with it costs what Dijkstra costs; gbfs on it plans each-eventually specs
near the minimum with words the formula accepts; unsatisfiable specs end, also through the CLI."""

from __future__ import annotations

import math
import random
import subprocess
import sys

import pytest
from _bound_checks import assert_consistent
from _random_problems import perturb, reachable_edges
from _rearrangement import eventually_spec, rearrangement_scene
from _tiny_scene import tiny_scene
from test_planning_objects import random_spec_formula, rearrangement_formula

from ltlmanip import ltl
from ltlmanip.abstraction import ABSTRACTIONS
from ltlmanip.automaton import LazyDfa, build_dfa
from ltlmanip.errors import EXIT_NO_PLAN
from ltlmanip.planning import (
    SearchContext,
    SearchStatus,
    Weights,
    astar,
    bind_search,
    check_guide,
    dijkstra,
    gbfs,
)
from ltlmanip.planning._objects import ObjectModel
from ltlmanip.planning._product import Q_BITS, Q_MASK, Product
from ltlmanip.planning._residual import ResidualBound


def _problem(seed: int):
    """A random spec or a small rearrangement, as a lazily stepped DFA."""
    rng = random.Random(seed)
    if seed % 3 == 0:
        form = rng.choice(["final", "each", "order"])
        scene, formula = rearrangement_formula(rng, rng.randint(2, 3), form)
    else:
        scene, formula = random_spec_formula(seed)
    return scene, formula, LazyDfa(formula)


def _word(scene, guide):
    return [
        {p for p in (f"{o.name}@{lab}" for o, where in zip(scene.objects, s.objects, strict=True)
                     if where != "@gripper" for lab in scene.location(where).labels)}
        for s in guide.states
    ]  # fmt: skip


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("seed", range(16))
def test_bound_is_admissible_consistent_and_zero_on_acceptance(seed, name):
    """On every reachable product edge: h(s) <= w + h(s'); h <= Dijkstra's cost at the start;
    h = 0 on every accepting node; random weights."""
    rng = random.Random(200 + seed)
    scene, _, dfa = _problem(seed)
    graph = ABSTRACTIONS[name](scene, tuple(dfa.propositions))
    weights = Weights(graph)
    perturb(rng, weights, reachable_edges(graph, limit=2000), 10)
    model = ResidualBound(graph, dfa)
    model.sync(weights.overrides)
    prod = Product(graph, dfa)
    start = prod.start()
    h = lambda pn: model.bound(pn >> Q_BITS, prod.states[pn & Q_MASK])  # noqa: E731
    assert h(start) <= dijkstra(graph, dfa, weights).stats.cost + 1e-9
    assert_consistent(graph, prod, weights, h)


def _free_to_accept(graph, prod, pn) -> bool:
    """Whether an accepting node is reachable from ``pn`` over weight-0 edges only."""
    seen, stack = {pn}, [pn]
    while stack:
        pn = stack.pop()
        u, q = pn >> Q_BITS, pn & Q_MASK
        if prod.accepting[q]:
            return True
        for v, w in graph.successors(u):
            pv = (v << Q_BITS) | prod.step(q, graph.letter(v))
            if w == 0.0 and pv not in seen and not prod.dead[pv & Q_MASK]:
                seen.add(pv)
                stack.append(pv)
    return False


def _blocked_over_bin(state) -> bool:
    """The held object is over its own bin (``oi`` over ``Ti``), and another object is there."""
    held = state.grasped
    return held is not None and state.ee == f"T{held[1:]}" and state.ee in state.objects


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("k", [2, 3])
def test_zero_exactly_where_nothing_is_left_to_pay(k, name):
    """Each-eventually at initial weights: h = 0 on accepting nodes and wherever acceptance is
    free (admissible: the held object over its bin, a place costs 0); on any other node h = 0
    only with the held object over its bin while another object stands there (the bound, like
    the guarded one, does not see occupancy). Other specs may get 0 short of acceptance too:
    ``F !o1@b1`` with o1 off b1 needs one more letter, at no cost."""
    scene, formula = rearrangement_formula(random.Random(k), k, "each")
    dfa = LazyDfa(formula)
    graph = ABSTRACTIONS[name](scene, tuple(dfa.propositions))
    model = ResidualBound(graph, dfa)
    prod = Product(graph, dfa)
    seen, stack = {prod.start()}, [prod.start()]
    while stack:
        pn = stack.pop()
        u, q = pn >> Q_BITS, pn & Q_MASK
        zero = model.bound(u, prod.states[q]) == 0.0
        assert (
            zero == prod.accepting[q]
            or zero == _free_to_accept(graph, prod, pn)
            or (_blocked_over_bin(graph.decode(u)))
        ), graph.decode(u)
        if prod.accepting[q]:
            continue
        for v, _ in graph.successors(u):
            pv = (v << Q_BITS) | prod.step(q, graph.letter(v))
            if pv not in seen and not prod.dead[pv & Q_MASK]:
                seen.add(pv)
                stack.append(pv)
    free = tiny_scene([["b1"], []], [("o1", 1)])
    lazy = LazyDfa(ltl.Finally(ltl.Not(ltl.Atom("o1", "b1"))))
    graph = ABSTRACTIONS["manip"](free, tuple(lazy.propositions))
    assert ResidualBound(graph, lazy).bound(graph.start(), lazy.initial) == 0.0


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("k", [2, 3])
def test_equals_the_guarded_bound_on_each_eventually(k, name):
    """F o1@b1 & ... & F ok@bk: its residuals ask what the minimal DFA's guards ask, on every
    reachable product node (the two DFAs stepped side by side)."""
    scene, formula = rearrangement_formula(random.Random(10 + k), k, "each")
    lazy, full = LazyDfa(formula), build_dfa(formula)
    graph = ABSTRACTIONS[name](scene, tuple(lazy.propositions))
    residual, guarded = ResidualBound(graph, lazy), ObjectModel(graph, full)
    v0 = graph.start()
    start = (v0, lazy.step_mask(lazy.initial, graph.letter(v0)),
             full.step_mask(full.initial, graph.letter(v0)))  # fmt: skip
    seen, stack = {start}, [start]
    while stack and len(seen) < 5000:
        u, a, b = stack.pop()
        assert residual.bound(u, a) == guarded.bound(u, b), graph.decode(u)
        for v, _ in graph.successors(u):
            nxt = (v, lazy.step_mask(a, graph.letter(v)), full.step_mask(b, graph.letter(v)))
            if nxt not in seen:
                seen.add(nxt)
                stack.append(nxt)


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("seed", range(18))
def test_astar_on_it_costs_what_dijkstra_costs(seed, name):
    """A* on the residual bound (forced), one context across weight changes and bans."""
    rng = random.Random(seed)
    scene, _, dfa = _problem(seed)
    graph = ABSTRACTIONS[name](scene, tuple(dfa.propositions))
    weights = Weights(graph)
    context = SearchContext(heuristic="objects")
    edges = reachable_edges(graph, limit=3000)
    for r in range(3):
        want = dijkstra(graph, dfa, weights)
        got = astar(graph, dfa, weights, context=context)
        assert isinstance(context.shared.objects, ResidualBound)  # type: ignore[union-attr]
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
@pytest.mark.parametrize("seed", range(12))
def test_gbfs_on_a_lazy_dfa_is_checked_and_bounded(seed, name):
    scene, formula, dfa = _problem(seed)
    graph = ABSTRACTIONS[name](scene, tuple(dfa.propositions))
    want = dijkstra(graph, dfa)
    got = gbfs(graph, dfa)
    assert got.status is want.status
    if got.guide is not None:
        check_guide(scene, dfa, got.guide, abstraction=name)
        assert ltl.evaluate(formula, _word(scene, got.guide))
        assert got.stats.lower_bound is not None
        assert got.stats.lower_bound <= want.stats.cost + 1e-9 <= got.stats.cost + 2e-9


GBFS_FACTOR = 1.25
"""gbfs's cost on each-eventually k = 6 is within this factor of the minimum (measured: equal
to it, one cycle and one derangement, both abstractions)."""
LAZY_STATES = 2 * (6 + 1)
"""Lazy DFA states gbfs touches on each-eventually k = 6, of the 2^6 (measured: 7, a run's)."""


@pytest.mark.parametrize("name", sorted(ABSTRACTIONS))
@pytest.mark.parametrize("order", ["cycle", "perm"])
def test_gbfs_plans_each_eventually_k6_near_the_minimum(order, name):
    """F o1@b1 & ... & F o6@b6 stepped lazily: gbfs's guide is checked, its word satisfies the
    formula, and it costs at most GBFS_FACTOR x the minimum (A* on the minimal DFA)."""
    import tomllib
    from pathlib import Path

    from ltlmanip.scene import parse_scene

    k = 6
    start = [(i + 1) % k for i in range(k)] if order == "cycle" else [3, 0, 5, 4, 1, 2]
    data = tomllib.loads(rearrangement_scene(k, start))
    scene = parse_scene(data, file=Path("rearrange.toml"), check_files=False)
    formula = ltl.check_cosafe(ltl.parse(eventually_spec(k)))
    lazy, full = LazyDfa(formula), build_dfa(formula)
    graph = ABSTRACTIONS[name](scene, tuple(lazy.propositions))
    got = bind_search("gbfs")(graph, lazy)
    best = bind_search("astar")(graph, full).stats.cost
    assert got.guide is not None
    check_guide(scene, lazy, got.guide, abstraction=name)
    assert ltl.evaluate(formula, _word(scene, got.guide))
    assert got.stats.lower_bound is not None
    assert got.stats.lower_bound <= best <= got.stats.cost <= GBFS_FACTOR * best
    assert lazy.size <= LAZY_STATES  # of the 2^k
    print(f"{order} {name}: gbfs {got.stats.cost:g}, minimum {best:g}, lazy states {lazy.size}")


def test_unsatisfiable_in_the_scene_is_proven_on_a_lazy_dfa():
    """Two objects on the only 'a' spot at once: the cube asks inf (no matching), and without
    that the whole reachable product is searched and found empty of acceptance."""
    scene = tiny_scene([["a"], [], []], [("o1", 1), ("o2", 2)])
    formula = ltl.Finally(ltl.And(ltl.Atom("o1", "a"), ltl.Atom("o2", "a")))
    dfa = LazyDfa(formula)
    graph = ABSTRACTIONS["manip"](scene, tuple(dfa.propositions))
    assert ResidualBound(graph, dfa).bound(graph.start(), dfa.initial) == math.inf
    got = gbfs(graph, dfa)
    assert got.status is SearchStatus.UNSATISFIABLE and got.stats.generated == 1
    # o1 on 'a' two letters from now: a matter of time the bound does not see (finite at
    # the start), so the search runs out of nodes instead
    soon = ltl.And(ltl.Next(ltl.Next(ltl.Atom("o1", "a"))), ltl.Finally(ltl.Atom("o2", "a")))
    dfa2 = LazyDfa(soon)
    graph2 = ABSTRACTIONS["manip"](scene, tuple(dfa2.propositions))
    assert ResidualBound(graph2, dfa2).bound(graph2.start(), dfa2.initial) < math.inf
    got = gbfs(graph2, dfa2)
    assert got.status is dijkstra(graph2, dfa2).status is SearchStatus.UNSATISFIABLE
    assert got.stats.generated > 1


def test_cli_unsatisfiable_lazy_spec_exits_3_in_time(tmp_path):
    """Each-eventually over 12 objects (stepped lazily: past the minimal DFA's budget) and a
    conjunct no location can satisfy: ``plan --task-only --search gbfs`` says "no plan" (exit
    3) well inside the deadline, without searching the product."""
    k = 12
    scene = tmp_path / "scene.toml"
    scene.write_text(rearrangement_scene(k))
    spec = tmp_path / "unsat.ltl"
    spec.write_text(eventually_spec(k) + " & F(o1@b2 & o2@b2)\n")
    cmd = [sys.executable, "-m", "ltlmanip", "plan", str(scene), str(spec), "--task-only",
           "--search", "gbfs"]  # fmt: skip
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False, timeout=60)
    assert proc.returncode == EXIT_NO_PLAN, proc.stderr
    assert "unsatisfiable in this scene" in proc.stderr and "Traceback" not in proc.stderr


def test_cli_plans_each_eventually_past_the_dfa_budget(tmp_path):
    """k = 12: the minimal DFA (4,096 states) is not built; gbfs plans, the guide is checked."""
    k = 12
    scene = tmp_path / "scene.toml"
    scene.write_text(rearrangement_scene(k))
    spec = tmp_path / "each.ltl"
    spec.write_text(eventually_spec(k) + "\n")
    cmd = [sys.executable, "-m", "ltlmanip", "plan", str(scene), str(spec), "--task-only",
           "--search", "gbfs"]  # fmt: skip
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False, timeout=120)
    assert proc.returncode == 0, proc.stderr
    last = proc.stdout.splitlines()[-1]
    assert "checked" in last and f"cost {4 * k + 3};" in last and "minimum >=" in last
