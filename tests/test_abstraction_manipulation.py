"""The manipulation abstraction: reachable part, consistency, rules 1-6, letters."""

from __future__ import annotations

from collections import deque
from math import perm

import pytest
from _tiny_scene import tiny_scene

from ltlmanip.abstraction import GRIPPER, AbstractState, Action, ManipulationAbstraction
from ltlmanip.planning._checker import _check_consistent, _manip_step, letter_mask


def reachable(graph) -> dict[int, list[tuple[int, float]]]:
    seen = {graph.start(): None}
    todo = deque(seen)
    out = {}
    while todo:
        u = todo.popleft()
        out[u] = list(graph.successors(u))
        for v, _ in out[u]:
            if v not in seen:
                seen[v] = None
                todo.append(v)
    return out


SIZES = [(3, 1), (3, 2), (4, 2), (4, 3), (5, 2), (6, 3)]


@pytest.mark.parametrize(("n", "m"), SIZES)
def test_reachable_count_matches_the_formula(n, m):
    scene = tiny_scene([[]] * n, [(f"o{i}", i) for i in range(m)])
    graph = ManipulationAbstraction(scene, ())
    nodes = reachable(graph)
    assert len(nodes) == (2 * n + 1) * perm(n + 1, m)
    assert len(nodes) == ManipulationAbstraction.reachable_size(scene)


def test_count_with_two_areas_and_a_chain_graph():
    edges = (("A", "T1"), ("A", "T2"), ("A", "B"), ("B", "T3"), ("B", "T4"))
    scene = tiny_scene([[]] * 4, [("a", 0), ("b", 2)], areas=("A", "B"), edges=edges, start="B")
    graph = ManipulationAbstraction(scene, ())
    assert len(reachable(graph)) == (6 + 4) * perm(5, 2)


def test_every_reachable_node_is_consistent_and_every_edge_follows_the_rules():
    scene = tiny_scene([["cus1"], [], ["trash"], []], [("can", 0), ("snack", 1)])
    props = ("can@cus1", "can@trash", "snack@trash")
    graph = ManipulationAbstraction(scene, props)
    nodes = reachable(graph)
    for u, succ in nodes.items():
        a = graph.decode(u)
        _check_consistent(scene, a, 0)
        assert graph.encode(a) == u
        assert graph.letter(u) == letter_mask(scene, a, props)
        for v, w in succ:
            b = graph.decode(v)
            assert _manip_step(scene, a, b) == "", (a, b)
            moving = a.action is b.action
            assert w == (1.0 if moving else 0.0)


def test_start_node_and_rule_details():
    scene = tiny_scene([["cus1"], []], [("can", 0)])
    graph = ManipulationAbstraction(scene, ("can@cus1",))
    start = graph.decode(graph.start())
    assert start == AbstractState(("T1",), "I", None, Action.MOVE)
    assert graph.letter(graph.start()) == 1
    # from I: move to T1 or T2; no grasp at an area
    succ = {graph.decode(v) for v, _ in graph.successors(graph.start())}
    assert succ == {AbstractState(("T1",), t, None, Action.MOVE) for t in ("T1", "T2")}
    # a grasp at an empty location has no successor; at the object it holds it
    empty = graph.encode(AbstractState(("T1",), "T2", None, Action.GRASP))
    assert graph.successors(empty) == []
    full = graph.encode(AbstractState(("T1",), "T1", None, Action.GRASP))
    [(held, w)] = graph.successors(full)
    assert graph.decode(held) == AbstractState((GRIPPER,), "T1", "can", Action.HOLD)
    assert graph.letter(held) == 0 and w == 0.0
    # a place at an occupied location has no successor
    two = tiny_scene([[], []], [("a", 0), ("b", 1)])
    g2 = ManipulationAbstraction(two, ())
    blocked = g2.encode(AbstractState((GRIPPER, "T2"), "T2", "a", Action.PLACE))
    assert g2.successors(blocked) == []


def test_proposition_over_unknown_names_is_rejected():
    from ltlmanip.errors import UnknownNameError

    scene = tiny_scene([["cus1"]], [("can", 0)])
    with pytest.raises(UnknownNameError, match="did you mean 'can'"):
        ManipulationAbstraction(scene, ("cann@cus1",))
    with pytest.raises(UnknownNameError, match="unknown label 'cus2'"):
        ManipulationAbstraction(scene, ("can@cus2",))
