"""The joint abstraction's rules written out again over names, and a brute-force search.

Shares no code with ``abstraction/_joint.py``: successors of a decoded
:class:`JointState` are enumerated from the rules of docs/two-arms.md (one
macro action per robot, not all waiting, no two robots at one location, one
letter change per step), costs recomputed from the scene's graph, and a
plain Dijkstra runs over the explicit (state, DFA state) graph.
"""

from __future__ import annotations

import heapq
import itertools
import math
import random
from collections import deque

from _joint_scene import random_two_arm_scene

from ltlmanip import ltl
from ltlmanip.abstraction import JointState, RobotPosition
from ltlmanip.automaton import build_dfa
from ltlmanip.scene import Scene


def hops(scene: Scene) -> dict[tuple[str, str], int]:
    """Shortest edge counts between graph nodes (breadth-first)."""
    nodes = [loc.name for loc in scene.locations] + list(scene.graph.areas)
    nbrs: dict[str, set[str]] = {x: set() for x in nodes}
    for a, b in scene.graph.edges:
        nbrs[a].add(b)
        nbrs[b].add(a)
    out = {}
    for src in nodes:
        dist = {src: 0}
        queue = deque([src])
        while queue:
            x = queue.popleft()
            for y in nbrs[x]:
                if y not in dist:
                    dist[y] = dist[x] + 1
                    queue.append(y)
        out.update({(src, dst): d for dst, d in dist.items()})
    return out


def letter_of(scene: Scene, propositions, objects) -> int:
    """Bit mask of the propositions true when the objects are where ``objects`` says."""
    labels = {loc.name: loc.labels for loc in scene.locations}
    true = {
        f"{o.name}@{lab}"
        for o, where in zip(scene.objects, objects, strict=True)
        if where in labels
        for lab in labels[where]
    }
    return sum(1 << i for i, p in enumerate(propositions) if p in true)


class Rules:
    """Successors of joint states by the written-out rules."""

    def __init__(self, scene, propositions, *, style, cost, c_m, robots):
        self.scene, self.props, self.style, self.cost, self.c_m = (
            scene,
            tuple(propositions),
            style,
            cost,
            c_m,
        )
        self.robots = tuple(robots)
        self.locations = [loc.name for loc in scene.locations]
        self.hops = hops(scene)
        self.labels = {loc.name: loc.labels for loc in scene.locations}
        names = [o.name for o in scene.objects]
        self.index = {n: i for i, n in enumerate(names)}
        parked = [r for r in scene.robots if r.name not in self.robots]
        self.parked = {scene.start_area_of(r) for r in parked} & set(self.locations)

    def start(self) -> JointState:
        return JointState(
            objects=tuple(o.initial for o in self.scene.objects),
            robots=tuple(
                RobotPosition(robot=name, at=self.scene.start_area_of(spec), held=None)
                for name in self.robots
                for spec in [self.scene.robot_named(name)]
            ),
        )

    def move_cost(self, a: str, b: str) -> float:
        if self.style == "naive":
            return 1.0
        return float(self.hops.get((a, b), math.inf))

    def labelled(self, obj: str, loc: str) -> bool:
        return any(f"{obj}@{lab}" in self.props for lab in self.labels[loc])

    def options(self, state: JointState, r: int):
        """(kind, obj, target, cost) of robot r's actions; kind None for a wait."""
        me = state.robots[r]
        others = {x.at for k, x in enumerate(state.robots) if k != r} | self.parked
        resting = {where: self.scene.objects[i].name for i, where in enumerate(state.objects)}
        out = [(None, None, me.at, 0.0)]
        for loc in self.locations:
            if loc == me.at or loc in others:
                continue
            c = self.move_cost(me.at, loc)
            if c == math.inf:
                continue
            if me.held is None and loc in resting:
                out.append(("move", None, loc, c))
            elif me.held is not None:
                out.append(("hold", me.held, loc, c))
        if me.at in self.locations:
            if me.held is None and me.at in resting:
                out.append(("grasp", resting[me.at], me.at, self.c_m))
            elif me.held is not None and me.at not in resting:
                out.append(("place", me.held, me.at, self.c_m))
        return out

    def successors(self, state: JointState):
        """(next state, step cost, ((robot, kind, obj, location), ...) of grasps/places)."""
        per_robot = [self.options(state, r) for r in range(len(self.robots))]
        out = []
        for combo in itertools.product(*per_robot):
            if all(kind is None for kind, *_ in combo):
                continue
            ends = [t for _, _, t, _ in combo if t in self.locations]
            if len(ends) != len(set(ends)):
                continue
            changes = [
                1
                for kind, obj, t, _ in combo
                if kind in ("grasp", "place") and self.labelled(obj, t)
            ]
            if len(changes) > 1:
                continue
            objects = list(state.objects)
            robots = list(state.robots)
            manip = []
            for r, (kind, obj, t, _) in enumerate(combo):
                me = robots[r]
                if kind in ("move", "hold"):
                    robots[r] = RobotPosition(robot=me.robot, at=t, held=me.held)
                elif kind == "grasp":
                    objects[self.index[obj]] = f"@{me.robot}"
                    robots[r] = RobotPosition(robot=me.robot, at=me.at, held=obj)
                    manip.append((me.robot, kind, obj, t))
                elif kind == "place":
                    objects[self.index[obj]] = t
                    robots[r] = RobotPosition(robot=me.robot, at=me.at, held=None)
                    manip.append((me.robot, kind, obj, t))
            costs = [c for *_, c in combo]
            step = max(costs) + sum(costs) / 64 if self.cost == "makespan" else sum(costs)
            out.append((JointState(objects=tuple(objects), robots=tuple(robots)), step, manip))
        return out

    def letter(self, state: JointState) -> int:
        return letter_of(self.scene, self.props, state.objects)


def brute_force(rules: Rules, dfa, *, weight_of=None, banned=frozenset(), limit=200_000):
    """Least cost over the explicit (state, DFA state) graph, or inf; ``weight_of(a, b, w)``
    gives a step's current weight, ``banned`` holds (robot, obj, location) triples."""
    s0 = rules.start()
    q0 = dfa.step_mask(dfa.initial, rules.letter(s0))
    best = {(s0, q0): 0.0}
    heap = [(0.0, 0, s0, q0)]
    tie = itertools.count(1)
    while heap:
        cost, _, s, q = heapq.heappop(heap)
        if cost > best[(s, q)]:
            continue
        if dfa.is_accepting(q):
            return cost
        assert len(best) < limit, "brute force too large"
        for t, w, manip in rules.successors(s):
            if any((r, o, loc) in banned for r, _, o, loc in manip):
                continue
            if weight_of is not None:
                w = weight_of(s, t, w)
            if w == math.inf:
                continue
            q2 = dfa.step_mask(q, rules.letter(t))
            if dfa.is_rejecting(q2):
                continue
            if cost + w < best.get((t, q2), math.inf):
                best[(t, q2)] = cost + w
                heapq.heappush(heap, (cost + w, next(tie), t, q2))
    return math.inf


def has_next(formula) -> bool:
    return any(isinstance(f, ltl.Next) for f in ltl.postorder(formula))


def random_joint_problem(seed: int, *, stutter_free: bool = False):
    """(scene with two robots, formula, minimal DFA) for ``seed``; the spec names 1-4
    propositions and is not satisfied at the start (when one of 20 draws allows)."""
    from _random_problems import random_formula

    rng = random.Random(seed)
    scene = random_two_arm_scene(rng)
    labels = sorted(scene.labels)
    atoms = [f"{o.name}@{lab}" for o in scene.objects for lab in labels]
    start = {f"{o.name}@{lab}" for o in scene.objects for lab in scene.location(o.initial).labels}
    formula = dfa = None
    for _ in range(20):
        chosen = rng.sample(atoms, min(len(atoms), rng.randint(1, 4)))
        formula = ltl.Finally(random_formula(rng, chosen))
        if stutter_free and has_next(formula):
            continue
        dfa = build_dfa(formula)
        letter = sum(1 << i for i, p in enumerate(dfa.propositions) if p in start)
        if not dfa.is_accepting(dfa.step_mask(dfa.initial, letter)):
            break
    if dfa is None:  # every draw had X: take F of the first atom
        formula = ltl.Finally(ltl.Atom(*atoms[0].split("@")))
        dfa = build_dfa(formula)
    return scene, formula, dfa
