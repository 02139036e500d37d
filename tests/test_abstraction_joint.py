"""The joint abstraction: its successors are exactly the written-out rules' (random two-arm
scenes, both styles and step costs), every edge keeps robots apart and changes the letter at
most once, decode/encode round-trip, per-robot pair ids and bans, joint_steps."""

from __future__ import annotations

import math
from collections import deque

import pytest
from _joint_rules import Rules, letter_of, random_joint_problem
from _joint_scene import two_arm_scene, with_robots
from _tiny_scene import tiny_scene

from ltlmanip.abstraction import (
    MANIPULATION_COST,
    TIE_BREAK,
    JointAbstraction,
    JointState,
    NaiveAbstraction,
    RobotPosition,
    held_by,
    joint_steps,
)
from ltlmanip.errors import InputError, UnknownNameError
from ltlmanip.planning import Weights

STYLES = ("manip", "naive")
COSTS = ("makespan", "sum")


def reachable(graph, limit: int = 3000) -> list[int]:
    seen, queue = {graph.start()}, deque([graph.start()])
    while queue and len(seen) < limit:
        for v, _ in graph.successors(queue.popleft()):
            if v not in seen:
                seen.add(v)
                queue.append(v)
    return sorted(seen)


@pytest.mark.parametrize("style", STYLES)
@pytest.mark.parametrize("cost", COSTS)
@pytest.mark.parametrize("seed", range(12))
def test_successors_are_the_written_out_rules(seed, style, cost):
    scene, _, dfa = random_joint_problem(seed)
    graph = JointAbstraction(scene, tuple(dfa.propositions), style=style, cost=cost)
    rules = Rules(
        scene,
        dfa.propositions,
        style=style,
        cost=cost,
        c_m=MANIPULATION_COST[style],
        robots=graph.robot_names,
    )
    assert graph.decode(graph.start()) == rules.start()
    for u in reachable(graph, 600):
        state = graph.decode(u)
        assert graph.encode(state) == u
        assert graph.letter(u) == letter_of(scene, dfa.propositions, state.objects)
        ours = [(graph.decode(v), w) for v, w in graph.successors(u)]
        theirs = [(t, w) for t, w, _ in rules.successors(state)]
        assert len(ours) == len(set(ours)) and set(ours) == set(theirs), state


@pytest.mark.parametrize("style", STYLES)
@pytest.mark.parametrize("seed", range(12))
def test_every_edge_keeps_robots_apart_and_changes_the_letter_at_most_once(seed, style):
    scene, _, dfa = random_joint_problem(seed)
    graph = JointAbstraction(scene, tuple(dfa.propositions), style=style)
    masks, names = graph.layout.masks, graph.layout.location_names
    for u in reachable(graph, 600):
        for v, w, pairs in graph.transitions(u):
            after = graph.decode(v)
            at = [r.at for r in after.robots if r.at in names]
            assert len(at) == len(set(at)), after
            step = graph.step_of(u, v)
            assert step.actions, "a step where every robot waits"
            costs = [a.cost for a in step.actions]
            assert w == step.cost == max(costs) + TIE_BREAK * sum(costs)  # makespan, ties: work
            manip = [a for a in step.actions if a.kind in ("grasp", "place")]
            changing = [
                a for a in manip if masks[graph.object_names.index(a.obj)][names.index(a.location)]
            ]
            assert len(changing) <= 1
            assert (graph.letter(u) != graph.letter(v)) == bool(changing)
            assert len(pairs) == len(manip) and graph.pairs_of(u, v) == pairs


def test_sum_cost_adds_the_actions_and_makespan_takes_the_longest():
    scene = two_arm_scene([["a"], [], ["b"], []], [("o0", 0), ("o1", 1)])
    props = ("o0@b", "o1@a")

    def makespan(costs):  # the longest, then (a tie-break) the least work
        costs = list(costs)
        return max(costs) + TIE_BREAK * sum(costs)

    for cost, combine in (("makespan", makespan), ("sum", sum)):
        graph = JointAbstraction(scene, props, cost=cost)
        u = graph.start()
        for v, w in graph.successors(u):
            step = graph.step_of(u, v)
            assert w == combine(a.cost for a in step.actions)
            assert len(step.actions) in (1, 2)


def test_manip_moves_cost_the_graph_edges_of_a_shortest_path():
    # T1 - I - J - T3, T2 on I: a move T1 -> T3 takes 3 edges, T1 -> T2 two
    scene = tiny_scene(
        [[], [], []],
        [("o0", 2), ("o1", 1)],
        areas=("I", "J"),
        edges=(("I", "T1"), ("I", "T2"), ("I", "J"), ("J", "T3")),
    )
    scene = with_robots(scene, ("left", "T1"), ("right", "J"))
    graph = JointAbstraction(scene, (), style="manip", manipulation_cost=0.25)
    moves = {
        (a.robot, a.location): a.cost
        for v, _ in graph.successors(graph.start())
        for a in graph.step_of(graph.start(), v).actions
    }
    assert moves == {
        ("left", "T2"): 2.0,
        ("left", "T3"): 3.0,
        ("right", "T2"): 2.0,
        ("right", "T3"): 1.0,
    }
    assert graph.step == 2.0 and graph.manipulation_cost == 0.25


def test_decode_names_the_holder_and_start_areas():
    scene = two_arm_scene([[], [], []], [("o0", 0)], starts=("I", "T3"))
    graph = JointAbstraction(scene, ())
    start = graph.decode(graph.start())
    assert start.robots == (
        RobotPosition(robot="left", at="I", held=None),
        RobotPosition(robot="right", at="T3", held=None),
    )
    held = JointState(
        objects=(held_by("right"),),
        robots=(
            RobotPosition(robot="left", at="T2", held=None),
            RobotPosition(robot="right", at="T1", held="o0"),
        ),
    )
    assert graph.decode(graph.encode(held)) == held
    assert held.robot("right").held == "o0"


def test_acting_subset_parks_the_others_at_their_start():
    scene = two_arm_scene([[], [], []], [("o0", 0), ("o1", 2)], starts=("I", "T3"))
    graph = JointAbstraction(scene, (), robots=("left",))
    assert graph.robot_names == ("left",)
    targets = {
        a.location
        for v, _ in graph.successors(graph.start())
        for a in graph.step_of(graph.start(), v).actions
    }
    assert targets == {"T1"}  # T3 holds o1 but the parked right arm stands there


def test_pair_ids_are_per_robot_and_bans_apply_to_one_robot():
    scene = two_arm_scene([[], []], [("o0", 0)], starts=("T1", "T2"))
    graph = JointAbstraction(scene, ())
    u = graph.start()
    (grasp,) = [v for v, _ in graph.successors(u) if graph.pairs_of(u, v)]
    assert graph.pairs_of(u, grasp) == (0,)  # left (robot 0), o0, T1
    weights = Weights(graph)
    weights.ban_pair("o0", "T1", robot="right")
    assert not weights.banned(u, grasp)
    assert weights.banned_by_robot == {("right", "o0", "T1")}
    assert weights.banned_pairs == frozenset()
    weights.ban_pair("o0", "T1", robot="left")
    assert weights.banned(u, grasp) and weights.weight(u, grasp) == math.inf
    assert weights.banned_pairs == {("o0", "T1")}
    assert weights.banned_ids == {0, 1 * 1 * 2 + 0}
    with pytest.raises(UnknownNameError, match="valid robots"):
        weights.ban_pair("o0", "T1", robot="middle")


def test_one_robot_pair_ids_and_bans_are_unchanged():
    scene = tiny_scene([[], ["a"], []], [("o0", 0), ("o1", 1)])
    graph = NaiveAbstraction(scene, ("o0@a",))
    weights = Weights(graph)
    weights.ban_pair("o1", "T3")
    assert weights.banned_ids == {1 * 3 + 2}
    assert weights.banned_pairs == {("o1", "T3")}
    u = graph.start()
    v = next(v for v, _ in graph.successors(u))
    assert graph.pairs_of(u, v) == ()
    for a in reachable(graph, 200):
        for b, _ in graph.successors(a):
            p = graph.pair_of(a, b)
            assert graph.pairs_of(a, b) == (() if p < 0 else (p,))


def test_joint_steps_list_what_each_robot_does():
    scene = two_arm_scene([["a"], [], []], [("o0", 1)], starts=("T1", "I"))
    graph = JointAbstraction(scene, ("o0@a",), style="naive")
    u = graph.start()
    v = next(
        v
        for v, _ in graph.successors(u)
        if graph.decode(v).robots[1].at == "T2" and graph.decode(v).robots[0].at == "T1"
    )
    w = next(v2 for v2, _ in graph.successors(v) if graph.pairs_of(v, v2))
    steps = joint_steps(graph, [u, v, w])
    assert [s.transition for s in steps] == [(u, v), (v, w)]
    (move,) = steps[0].actions
    assert (move.robot, move.kind, move.source, move.location, move.cost) == (
        "right",
        "move",
        "I",
        "T2",
        1.0,
    )
    (grasp,) = steps[1].actions
    assert (grasp.kind, grasp.obj, grasp.location, grasp.cost) == ("grasp", "o0", "T2", 0.5)


def test_bad_options_name_the_valid_choices():
    scene = two_arm_scene([[], []], [("o0", 0)])
    with pytest.raises(UnknownNameError, match="valid abstraction styles"):
        JointAbstraction(scene, (), style="fast")  # type: ignore[arg-type]
    with pytest.raises(UnknownNameError, match="valid step costs"):
        JointAbstraction(scene, (), cost="energy")  # type: ignore[arg-type]
    with pytest.raises(UnknownNameError, match="valid robots"):
        JointAbstraction(scene, (), robots=("middle",))
    with pytest.raises(InputError, match="no robot"):
        JointAbstraction(tiny_scene([[], []], [("o0", 0)]), ())
    with pytest.raises(InputError, match="one location"):
        JointAbstraction(two_arm_scene([[], []], [("o0", 0)], starts=("T2", "T2")), ())
    with pytest.raises(ValueError, match="manipulation_cost"):
        JointAbstraction(scene, (), manipulation_cost=-1.0)


# -- stances: what the pre-images say before the search ----------------------------------------
def _stance(graph, state: JointState, robot: str):
    """The stance a decoded node puts ``robot`` in (None at its start area)."""
    pos = state.robot(robot)
    if pos.at not in graph.layout.location_names:
        return None
    if pos.held is not None:
        return (pos.at, pos.held, True)
    resting = [o for o, at in zip(graph.object_names, state.objects, strict=True) if at == pos.at]
    return (pos.at, resting[0], False) if resting else (pos.at, None, False)


@pytest.mark.parametrize("seed", range(6))
def test_no_node_has_two_stances_kept_apart_nor_an_unreachable_one(seed):
    from ltlmanip.abstraction import Stance

    scene, _, dfa = random_joint_problem(seed)
    plain = JointAbstraction(scene, tuple(dfa.propositions))
    rng = __import__("random").Random(seed)
    seen = [plain.decode(u) for u in reachable(plain, 400)]
    pairs = set()
    for state in seen:
        a, b = _stance(plain, state, "left"), _stance(plain, state, "right")
        if a and b and a[1] and b[1]:
            pairs.add((a, b))
    apart = rng.sample(sorted(pairs), min(3, len(pairs)))
    singles = sorted({_stance(plain, s, "left") for s in seen} - {None})
    singles = [s for s in singles if s[1]]
    lonely = rng.sample(singles, min(2, len(singles)))
    graph = JointAbstraction(
        scene,
        tuple(dfa.propositions),
        apart=[(Stance("left", *a), Stance("right", *b)) for a, b in apart],
        unreachable=[Stance("left", *s) for s in lonely],
    )
    start = graph.decode(graph.start())
    given = (_stance(graph, start, "left"), _stance(graph, start, "right"))  # where they begin
    for u in reachable(graph, 3000):
        state = graph.decode(u)
        pair = (_stance(graph, state, "left"), _stance(graph, state, "right"))
        if pair[0] != given[0] and pair[1] != given[1]:
            assert pair not in set(apart), (seed, state)
        if pair[0] != given[0]:
            assert pair[0] not in set(lonely), (seed, state)
    # the plain graph's nodes with such stances are exactly the ones gone
    kept = {graph.decode(u) for u in reachable(graph, 100_000)}
    for state in seen:
        pair = (_stance(plain, state, "left"), _stance(plain, state, "right"))
        moved = pair[0] != given[0] and pair[1] != given[1]
        if (moved and pair in set(apart)) or (pair[0] != given[0] and pair[0] in set(lonely)):
            assert state not in kept
