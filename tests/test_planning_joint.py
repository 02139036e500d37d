"""The joint search: its minimum equals a brute-force Dijkstra over the written-out rules
(random two-arm problems, both styles and step costs, raised / inf weights and per-robot
bans); its bound is admissible and consistent on every edge; a handover is found; one acting
robot costs what the one-robot abstractions cost; deadline, memory and lowered weights."""

from __future__ import annotations

import heapq
import math
import random
from collections import deque
from time import perf_counter

import pytest
from _joint_rules import Rules, brute_force, random_joint_problem
from _joint_scene import two_arm_scene

from ltlmanip import ltl
from ltlmanip.abstraction import (
    ABSTRACTIONS,
    MANIPULATION_COST,
    TIE_BREAK,
    JointAbstraction,
    JointState,
    joint_steps,
)
from ltlmanip.automaton import LazyDfa, build_dfa
from ltlmanip.errors import PlanningTimeoutError, SearchMemoryError
from ltlmanip.planning import (
    JointBound,
    JointContext,
    SearchStatus,
    Weights,
    dijkstra,
    joint_search,
)

STYLES = ("manip", "naive")
COSTS = ("makespan", "sum")
RAISES = (0.5, 1.0, 2.5, math.inf)


HAND = {
    # o1 on o0's spot and o0 on o1's: one must wait on a free spot (T3 or T4)
    "swap": ([["a"], ["b"], [], []], [("o0", 1), ("o1", 0)], "F(o0@a & o1@b)"),
    # in order, three objects, the right arm starting at T4
    "order": (
        [["a"], [], ["b"], []],
        [("o0", 1), ("o1", 2), ("o2", 0)],
        "F(o0@a & F(o1@a & F o2@b))",
    ),
    # an object must leave a label and another come to it
    "leave": ([["a"], ["a"], [], ["b"]], [("o0", 0), ("o1", 2)], "F(!o0@a & o1@b) & F o0@b"),
}


def problem(key):
    """(scene, minimal DFA) of a random seed or a hand-written problem of :data:`HAND`."""
    if isinstance(key, int):
        scene, _, dfa = random_joint_problem(key)
        return scene, dfa
    labels, objects, spec = HAND[key]
    starts = ("I", "T4") if key == "order" else ("I", "I")
    return two_arm_scene(labels, objects, starts=starts), build_dfa(ltl.parse(spec))


PROBLEMS = [*range(2, 14), *HAND]


def rules_of(graph: JointAbstraction, scene, dfa) -> Rules:
    return Rules(
        scene,
        dfa.propositions,
        style=graph.style,
        cost=graph.cost,
        c_m=graph.manipulation_cost,
        robots=graph.robot_names,
    )


def reachable_transitions(graph, limit=400):
    seen, queue, out = {graph.start()}, deque([graph.start()]), []
    while queue and len(seen) < limit:
        u = queue.popleft()
        for v, w in graph.successors(u):
            out.append((u, v, w))
            if v not in seen:
                seen.add(v)
                queue.append(v)
    return out


def learn(rng: random.Random, graph, weights: Weights, count: int = 6) -> None:
    """What the loop does to joint weights: raise some, forbid some, ban a pair per robot."""
    edges = reachable_transitions(graph)
    for u, v, w in rng.sample(edges, min(count, len(edges))):
        weights.set(u, v, w + rng.choice(RAISES))
    lay = graph.layout
    obj = rng.choice(lay.object_names)
    weights.ban_pair(obj, rng.choice(lay.location_names), robot=rng.choice(graph.robot_names))


def brute(graph, scene, dfa, weights: Weights | None) -> float:
    if weights is None:
        return brute_force(rules_of(graph, scene, dfa), dfa)
    over, enc = weights.overrides, graph.encode
    return brute_force(
        rules_of(graph, scene, dfa),
        dfa,
        weight_of=lambda s, t, w: over.get((enc(s), enc(t)), w),
        banned=weights.banned_by_robot,
    )


@pytest.mark.parametrize("style", STYLES)
@pytest.mark.parametrize("cost", COSTS)
@pytest.mark.parametrize("key", PROBLEMS)
def test_joint_minimum_equals_brute_force(key, style, cost):
    scene, dfa = problem(key)
    graph = JointAbstraction(scene, tuple(dfa.propositions), style=style, cost=cost)
    rng = random.Random(str(key))
    context = JointContext()  # one per run, kept across the weight changes
    weights = None
    for _ in range(3):
        want = brute(graph, scene, dfa, weights)
        for mode in ("dijkstra", "astar"):
            got = joint_search(graph, dfa, weights, mode=mode, context=context)
            assert got.stats.cost == want, (mode, key)
            assert got.found == (want < math.inf)
        bounded = joint_search(graph, dfa, weights, mode="wastar", weight=1.5, context=context)
        assert want <= bounded.stats.cost <= 1.5 * want
        if weights is None:
            weights = Weights(graph)
        learn(rng, graph, weights)


def product_graph(graph, dfa, weights: Weights, limit=30_000):
    """Every reachable product edge ((u, q), (v, q'), current weight) under ``weights``."""
    q0 = dfa.step_mask(dfa.initial, graph.letter(graph.start()))
    start = (graph.start(), q0)
    seen, queue, edges = {start}, deque([start]), []
    while queue:
        u, q = queue.popleft()
        if dfa.is_accepting(q):
            continue
        for v, w, pairs in graph.transitions(u):
            w = weights.overrides.get((u, v), w)
            if w == math.inf or any(p in weights.banned_ids for p in pairs):
                continue
            q2 = dfa.step_mask(q, graph.letter(v))
            if dfa.is_rejecting(q2):
                continue
            edges.append(((u, q), (v, q2), w))
            if (v, q2) not in seen:
                assert len(seen) < limit, "product too large for the test"
                seen.add((v, q2))
                queue.append((v, q2))
    return seen, edges


def cost_to_go(nodes, edges, dfa) -> dict:
    back: dict = {}
    for a, b, w in edges:
        back.setdefault(b, []).append((a, w))
    dist = {x: (0.0 if dfa.is_accepting(x[1]) else math.inf) for x in nodes}
    heap = [(0.0, i, x) for i, x in enumerate(x for x in nodes if dist[x] == 0.0)]
    heapq.heapify(heap)
    tie = len(heap)
    while heap:
        d, _, x = heapq.heappop(heap)
        if d > dist[x]:
            continue
        for a, w in back.get(x, ()):
            if d + w < dist[a]:
                dist[a] = d + w
                tie += 1
                heapq.heappush(heap, (d + w, tie, a))
    return dist


@pytest.mark.parametrize("style", STYLES)
@pytest.mark.parametrize("cost", COSTS)
@pytest.mark.parametrize("c_m", [None, 0.0])
@pytest.mark.parametrize("key", PROBLEMS[:8] + list(HAND))
@pytest.mark.parametrize("learned", [False, True])
def test_bound_is_admissible_and_consistent(key, learned, style, cost, c_m):
    scene, dfa = problem(key)
    graph = JointAbstraction(
        scene, tuple(dfa.propositions), style=style, cost=cost, manipulation_cost=c_m
    )
    weights = Weights(graph)
    if learned:
        learn(random.Random(str(key)), graph, weights)
    nodes, edges = product_graph(graph, dfa, weights)
    exact = cost_to_go(nodes, edges, dfa)
    h = JointBound(graph, dfa, weights.banned_ids)
    for u, q in nodes:
        assert h(u, q) <= exact[(u, q)] + 1e-9, (graph.decode(u), q)
    for (u, q), (v, q2), w in edges:
        assert h(u, q) <= w + h(v, q2) + 1e-9, (graph.decode(u), graph.decode(v), w)


@pytest.mark.parametrize("seed", [2, 3, 5, 6, 9])
def test_lazy_dfa_gets_the_letter_change_bound_only(seed):
    scene, formula, _ = random_joint_problem(seed)
    dfa = LazyDfa(formula)
    graph = JointAbstraction(scene, tuple(dfa.propositions))
    weights = Weights(graph)
    nodes, edges = product_graph(graph, dfa, weights)
    exact = cost_to_go(nodes, edges, dfa)
    h = JointBound(graph, dfa, frozenset())
    assert all(h(u, q) <= exact[(u, q)] for u, q in nodes)
    assert all(h(u, q) <= w + h(v, q2) for (u, q), (v, q2), w in edges)
    assert all(h(u, q) == graph.manipulation_cost * h.letters(q, graph.letter(u)) for u, q in nodes)
    want = brute_force(rules_of(graph, scene, dfa), dfa)
    assert joint_search(graph, dfa).stats.cost == want


def test_the_bound_counts_both_legs_of_a_handover():
    """At the start of the handover: the left arm's approach, grasp, hold and place, the right
    arm's approach, grasp, hold and place (approaches at step = 2, less the first moves' saving
    of 1 each from the start areas): 12 - 2; the minimum is 12 (the left arm must also leave)."""
    scene = handover_scene()
    dfa = build_dfa(ltl.parse("F cup@g"))
    graph = JointAbstraction(scene, tuple(dfa.propositions), style="manip")
    weights = Weights(graph)
    weights.ban_pair("cup", "T1", robot="right")
    weights.ban_pair("cup", "T3", robot="left")
    h = JointBound(graph, dfa, weights.banned_ids)
    start = graph.start()
    q0 = dfa.step_mask(dfa.initial, graph.letter(start))
    assert h.carry(start, q0) == [12.0, 0.0]
    assert h(start, q0) == 10.0
    found = joint_search(graph, dfa, weights)
    steps = joint_steps(graph, found.guide.nodes)
    assert sum(max(a.cost for a in step.actions) for step in steps) == 12.0  # the makespan
    assert found.stats.cost == 12.0 + TIE_BREAK * sum(a.cost for s in steps for a in s.actions)


def handover_scene():
    """T1 (the cup), T2 (between the arms), T3 (labelled g), T4 (a plate); the tests ban
    the cup for right at T1 and for left at T3.

    The plate gives the arm that put the cup down somewhere to go: an empty move ends at a
    resting object (its pre-image), so with the cup alone the left arm could not leave T2
    for the right arm to come.
    """
    return two_arm_scene([[], [], ["g"], []], [("cup", 0), ("plate", 3)], starts=("I", "I"))


@pytest.mark.parametrize("style", STYLES)
@pytest.mark.parametrize("cost", COSTS)
def test_a_handover_through_a_location_is_found(style, cost):
    scene = handover_scene()
    dfa = build_dfa(ltl.parse("F cup@g"))
    graph = JointAbstraction(scene, tuple(dfa.propositions), style=style, cost=cost)
    weights = Weights(graph)
    weights.ban_pair("cup", "T1", robot="right")
    weights.ban_pair("cup", "T3", robot="left")
    result = joint_search(graph, dfa, weights)
    assert result.found and result.guide is not None
    done = [(a.robot, a.kind, a.location) for s in result.guide.steps for a in s.actions]
    manip = [x for x in done if x[1] in ("grasp", "place")]
    assert manip == [
        ("left", "grasp", "T1"),
        ("left", "place", "T2"),
        ("right", "grasp", "T2"),
        ("right", "place", "T3"),
    ]
    assert result.stats.cost == brute(graph, scene, dfa, weights)
    for spot in ("T2", "T4"):  # no spot left to hand over at: no guide
        weights.ban_pair("cup", spot, robot="right")
    assert joint_search(graph, dfa, weights).status is SearchStatus.UNSATISFIABLE


@pytest.mark.parametrize("style", STYLES)
@pytest.mark.parametrize("seed", range(10))
def test_one_acting_robot_costs_what_the_one_robot_abstraction_costs(seed, style):
    """With manipulation_cost 0 and the sum of costs, a joint step of one robot costs what
    the one-robot abstraction's moves along it cost (grasps and places are free there), and
    on specs without X (stutter-invariant) the extra nodes of a one-robot path change no
    acceptance: the minima agree."""
    scene, _, dfa = random_joint_problem(seed, stutter_free=True)
    one = ABSTRACTIONS[style](scene, tuple(dfa.propositions))
    joint = JointAbstraction(
        scene,
        tuple(dfa.propositions),
        style=style,
        cost="sum",
        robots=("left",),
        manipulation_cost=0.0,
    )
    assert joint_search(joint, dfa).stats.cost == dijkstra(one, dfa).stats.cost


def test_guide_holds_joint_states_and_steps():
    scene = handover_scene()
    dfa = build_dfa(ltl.parse("F cup@g"))
    graph = JointAbstraction(scene, tuple(dfa.propositions), cost="sum")
    result = joint_search(graph, dfa)
    guide = result.guide
    assert guide is not None and result.search == "joint-astar"
    assert result.abstraction == "joint-manip"
    assert all(isinstance(s, JointState) for s in guide.states)
    assert guide.steps == joint_steps(graph, guide.nodes)
    assert guide.cost == sum(s.cost for s in guide.steps) == result.stats.cost
    assert guide.states[-1].objects[0] == "T3"


def big_problem():
    """Four objects on six locations, a spec the bans make unreachable: the search has to
    generate the whole product (more than one budget check's worth of expansions)."""
    scene = two_arm_scene([[], [], [], [], [], ["g"]], [("a", 0), ("b", 1), ("c", 2), ("d", 3)])
    dfa = build_dfa(ltl.parse("F a@g"))
    graph = JointAbstraction(scene, tuple(dfa.propositions), style="naive")
    weights = Weights(graph)
    weights.ban_pair("a", "T6")
    return graph, dfa, weights


def test_deadline_and_memory_budget_stop_the_search():
    graph, dfa, weights = big_problem()
    with pytest.raises(PlanningTimeoutError):
        joint_search(graph, dfa, weights, mode="dijkstra", deadline=perf_counter() - 1.0)
    with pytest.raises(SearchMemoryError, match="joint-dijkstra"):
        joint_search(graph, dfa, weights, mode="dijkstra", max_memory=1)
    # A* proves it at once: no robot may place a on g
    result = joint_search(graph, dfa, weights)
    assert result.status is SearchStatus.UNSATISFIABLE and result.stats.generated == 1


def test_astar_refuses_a_weight_below_its_initial_value():
    scene = handover_scene()
    dfa = build_dfa(ltl.parse("F cup@g"))
    graph = JointAbstraction(scene, tuple(dfa.propositions))
    u = graph.start()
    v, w = graph.successors(u)[0]
    weights = Weights(graph)
    weights.set(u, v, w / 2)
    with pytest.raises(ValueError, match="initial value"):
        joint_search(graph, dfa, weights)
    assert joint_search(graph, dfa, weights, mode="dijkstra").found


def test_bad_options_are_refused():
    scene = handover_scene()
    dfa = build_dfa(ltl.parse("F cup@g"))
    graph = JointAbstraction(scene, tuple(dfa.propositions))
    with pytest.raises(ValueError, match="mode='wastar'"):
        joint_search(graph, dfa, weight=2.0)
    with pytest.raises(ValueError, match=">= 1"):
        joint_search(graph, dfa, mode="wastar", weight=0.5)
    from ltlmanip.errors import UnknownNameError

    with pytest.raises(UnknownNameError, match="valid joint search modes"):
        joint_search(graph, dfa, mode="greedy")  # type: ignore[arg-type]
    assert MANIPULATION_COST == {"naive": 0.5, "manip": 1.0}
