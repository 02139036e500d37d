"""The naive abstraction: reachable part, consistency, move/grasp/place rules."""

from __future__ import annotations

from math import perm

import pytest
from _tiny_scene import tiny_scene
from test_abstraction_manipulation import reachable

from ltlmanip.abstraction import ABSTRACTIONS, GRIPPER, AbstractState, NaiveAbstraction
from ltlmanip.planning._checker import _check_consistent, _naive_step, letter_mask


@pytest.mark.parametrize(("n", "m"), [(3, 1), (3, 2), (4, 3), (5, 2), (6, 3)])
def test_reachable_count_matches_the_formula(n, m):
    scene = tiny_scene([[]] * n, [(f"o{i}", i) for i in range(m)])
    nodes = reachable(NaiveAbstraction(scene, ()))
    assert len(nodes) == n * perm(n + 1, m) + 1
    assert len(nodes) == NaiveAbstraction.reachable_size(scene)


def test_start_at_a_location_has_no_extra_start_node():
    scene = tiny_scene([[]] * 4, [("a", 0), ("b", 1)], start="T3")
    assert len(reachable(NaiveAbstraction(scene, ()))) == 4 * perm(5, 2)


def test_every_reachable_node_is_consistent_and_every_edge_follows_the_rules():
    scene = tiny_scene([["cus1"], [], ["trash"], []], [("can", 0), ("snack", 1)])
    props = ("can@cus1", "snack@trash")
    graph = NaiveAbstraction(scene, props)
    for u, succ in reachable(graph).items():
        a = graph.decode(u)
        _check_consistent(scene, a, 0)
        assert graph.encode(a) == u and a.action is None
        assert graph.letter(u) == letter_mask(scene, a, props)
        for v, w in succ:
            b = graph.decode(v)
            assert _naive_step(scene, a, b) == ""
            assert w == (1.0 if a.ee != b.ee else 0.0)


def test_degree_is_higher_than_the_manipulation_abstraction():
    scene = tiny_scene([[]] * 6, [("a", 0), ("b", 1), ("c", 2)])
    degrees = {}
    for name, cls in ABSTRACTIONS.items():
        nodes = reachable(cls(scene, ()))
        degrees[name] = sum(len(s) for s in nodes.values()) / len(nodes)
    assert degrees["naive"] > 2 * degrees["manip"]


def test_grasp_and_place_edges():
    scene = tiny_scene([[], []], [("can", 0)])
    graph = NaiveAbstraction(scene, ())
    at = graph.encode(AbstractState(("T1",), "T1", None, None))
    kinds = {graph.decode(v) for v, _ in graph.successors(at)}
    assert AbstractState((GRIPPER,), "T1", "can", None) in kinds
    assert AbstractState(("T1",), "T2", None, None) in kinds
    holding = graph.encode(AbstractState((GRIPPER,), "T2", "can", None))
    assert AbstractState(("T2",), "T2", None, None) in {
        graph.decode(v) for v, _ in graph.successors(holding)
    }
