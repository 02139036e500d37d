"""The joint abstraction: several robots act at once, one macro action each per step.

Node fields, low bits first: for each acting robot its position (a location
index, or ``n`` while it is still at a start area that is not a location;
it never goes back there) and what it holds (an object index, ``m`` for
nothing); then each object's location (a location index, or ``n`` when a
robot holds it: the robot's held field says which); then the node's letter
above :attr:`JointAbstraction.letter_shift`, as in the one-robot
abstractions.

A step gives every acting robot one macro action, and not every robot
waits:

- ``move`` (empty gripper) to another location where an object rests at the
  step's start; ``hold`` (carrying) to any other location;
- ``grasp`` the object resting where the robot is; ``place`` the held object
  where the robot is, when no object rests there;
- ``wait``.

A move or hold never ends where another robot is at the step's start or
ends: after a step no two robots are at one location (start areas are
exempt). At most one grasp or place per step *changes the letter* (object i
at location l with ``layout.masks[i][l] != 0``). The letter is read once
per step, after it; the robots' actions inside a step run at times the
abstraction does not fix, so two letter changes in one step would show the
DFA an intermediate letter that depends on that timing (either change
first), which the search never checked. With at most one, the executed
word changes letter exactly where the abstraction's word does, whatever
the timing.

Stances that cannot be together (:class:`Stance` pairs, ``apart``): two robots
whose configurations collide where they rest; no node has both (computed from
the pre-images by the caller, e.g. ``ltlmanip._joint_api``).

Costs model time. A move or hold from p to l costs 1 (naive style) or the
number of location-graph edges of a shortest path from p to l, areas
included (manip style, thesis §4.1); a grasp or place costs
``manipulation_cost`` (about half a move: 0.5 naive, 1.0 manip); a wait 0.
A step costs the max of its actions' costs plus :data:`TIE_BREAK` times their sum
(``makespan``: among guides of one makespan the least work wins, so no robot makes
a move that only the makespan's slack hides), or their sum.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Iterable, Sequence
from itertools import pairwise
from typing import Literal

from ltlmanip.abstraction._joint_state import (
    JointState,
    JointStep,
    RobotAction,
    RobotActionKind,
    RobotPosition,
    Stance,
    held_by,
)
from ltlmanip.abstraction._layout import Layout, bits_for, build_layout
from ltlmanip.abstraction._protocol import Moves
from ltlmanip.scene import RobotSpec, Scene

JointStyle = Literal["manip", "naive"]
StepCost = Literal["makespan", "sum"]
STYLES: tuple[JointStyle, ...] = ("manip", "naive")
STEP_COSTS: tuple[StepCost, ...] = ("makespan", "sum")
MANIPULATION_COST: dict[str, float] = {"naive": 0.5, "manip": 1.0}
"""Default cost of a grasp or place, per style: about half a move's time."""
INF = math.inf
TIE_BREAK = 1 / 64
"""Share of a makespan step's summed costs added to its max: small against any action's
cost, and exact in binary floating point, so equal costs stay equal."""

Option = tuple[int, float, int, tuple[int, ...], bool, bool, int]
"""One robot's action out of a node: (node delta, cost, end location or -1 for a start area,
its pair id as a 1-tuple or (), whether it changes the letter, whether it is a wait, its
stance code after the action: see :attr:`JointAbstraction.apart`)."""
Transition = tuple[int, float, tuple[int, ...]]
"""(successor, initial step weight, pair ids of the step's grasps and places)."""


class JointAbstraction:
    """Nodes (each robot's position and held object, each object's location); steps of one
    macro action per robot."""

    def __init__(
        self,
        scene: Scene,
        propositions: tuple[str, ...],
        *,
        style: JointStyle = "manip",
        cost: StepCost = "makespan",
        robots: Sequence[str] | None = None,
        manipulation_cost: float | None = None,
        apart: Iterable[tuple[Stance, Stance]] = (),
        unreachable: Iterable[Stance] = (),
    ):
        from ltlmanip.errors import UnknownNameError

        if style not in STYLES:
            raise UnknownNameError("abstraction style", style, STYLES, where="JointAbstraction")
        if cost not in STEP_COSTS:
            raise UnknownNameError("step cost", cost, STEP_COSTS, where="JointAbstraction")
        c_m = MANIPULATION_COST[style] if manipulation_cost is None else manipulation_cost
        if not 0.0 <= c_m < INF:
            raise ValueError(f"manipulation_cost must be >= 0 and finite, got {c_m!r}")
        self.scene = scene
        self.propositions = tuple(propositions)
        self.layout: Layout = build_layout(scene, self.propositions)
        self.object_names = self.layout.object_names
        self.style: JointStyle = style
        self.cost: StepCost = cost
        self.name = f"joint-{style}"
        """Registry-like name ('joint-manip', 'joint-naive')."""
        self.moves = Moves.GRAPH if style == "manip" else Moves.COMPLETE
        self.manipulation_cost = float(c_m)
        """Cost of one grasp or place."""
        acting = _acting(scene, robots)
        self.robot_names = tuple(r.name for r in acting)
        """The acting robots, in scene order; pair ids and node fields follow this order."""
        nodes = self.layout.node_names
        self.start_nodes = tuple(nodes.index(scene.start_area_of(r)) for r in acting)
        """Graph-node index of each acting robot's start area."""
        self.move_costs = _move_costs(self.layout, style)
        """``move_costs[a][l]``: cost of a move or hold from graph node a to location l
        (inf when l == a or unreachable)."""
        n = len(self.layout.location_names)
        self.step = min((self.move_costs[a][b] for a in range(n) for b in range(n)), default=INF)
        """Least cost of a move between two distinct locations."""
        self._init_packing(scene, acting)
        acting_names = set(self.robot_names)
        pairs = list(apart)
        # a robot that does not act stays at its start: what meets it there is out of reach
        blocked = [
            b if a.robot not in acting_names else a
            for a, b in pairs
            if (a.robot in acting_names) != (b.robot in acting_names)
            and (a if a.robot not in acting_names else b).at is None
        ]
        unreachable = [*unreachable, *blocked]
        self.apart = frozenset(
            self._stance_key(a, b)
            for a, b in pairs
            if a.robot in acting_names and b.robot in acting_names
        )
        """Pairs of robots' stances no node has, as keys (robot, location, code, robot,
        location, code): location -1 at the start; code -1 there, the object index with an
        empty gripper, ``n_objects`` + index holding it."""
        self.unreachable = frozenset(
            self._stance_key(u, u)[:3] for u in unreachable if u.robot in acting_names
        )
        """Stances (robot, location, code) a robot cannot take (no pre-image there): no
        action ends in one."""

    # -- packing ------------------------------------------------------------

    def _init_packing(self, scene: Scene, acting: tuple[RobotSpec, ...]) -> None:
        lay = self.layout
        n, m, k = len(lay.location_names), len(lay.object_names), len(acting)
        self._n, self._m, self._k = n, m, k
        pb, hb, ob = bits_for(n + 1), bits_for(m + 1), bits_for(n + 1)
        self._p_shift = tuple(r * (pb + hb) for r in range(k))
        self.position_shifts = self._p_shift
        """Per robot, the shift of its position field (``n_locations``: at its start area)."""
        self.position_mask = (1 << pb) - 1
        """Mask of a position field."""
        self._h_shift = tuple(r * (pb + hb) + pb for r in range(k))
        self._p_mask, self._h_mask, self._o_mask = (1 << pb) - 1, (1 << hb) - 1, (1 << ob) - 1
        self._o_shift = tuple(k * (pb + hb) + i * ob for i in range(m))
        self.letter_shift = k * (pb + hb) + m * ob
        """Bits below the letter; ``letter(node) == node >> letter_shift``."""
        self._start = tuple(s if s < n else n for s in self.start_nodes)
        ends = [s for s in self._start if s < n]
        if len(set(ends)) < len(ends):
            from ltlmanip.errors import InputError

            raise InputError(f"two acting robots start at one location: {self.robot_names}")
        parked = {r.name for r in scene.robots} - set(self.robot_names)
        self._blocked = frozenset(
            i
            for r in scene.robots
            if r.name in parked
            for i in [lay.node_names.index(scene.start_area_of(r))]
            if i < n
        )
        """Locations where a robot that does not act rests (never landed on)."""
        rows = []
        for r in range(k):
            starts = [*range(n), self.start_nodes[r]]  # position value -> graph node
            rows.append(tuple(tuple(self.move_costs[a]) for a in starts))
        self._from = tuple(rows)
        """``_from[r][p][l]``: cost for robot r at position value p to go to location l."""

    def _stance_key(self, a: Stance, b: Stance) -> tuple[int, ...]:
        keys = []
        lay = self.layout
        for st in (a, b):
            r = self.robot_names.index(st.robot)
            if st.at is None or st.obj is None:
                keys.append((r, -1, -1))
            else:
                i = lay.object_names.index(st.obj)
                keys.append(
                    (r, lay.location_names.index(st.at), i + (self._m if st.holding else 0))
                )
        keys.sort()
        return (*keys[0], *keys[1])

    def fields(self, node: int) -> tuple[list[int], list[int], list[int]]:
        """(position of each robot: a location index, or ``n_locations`` at its start area;
        held object of each robot: an object index, or ``n_objects``; location of each
        object: a location index, or ``n_locations`` when held)."""
        pm, hm, om = self._p_mask, self._h_mask, self._o_mask
        pos = [(node >> s) & pm for s in self._p_shift]
        held = [(node >> s) & hm for s in self._h_shift]
        locs = [(node >> s) & om for s in self._o_shift]
        return pos, held, locs

    def _pack(self, pos: Iterable[int], held: Iterable[int], locs: Sequence[int]) -> int:
        masks, n = self.layout.masks, self._n
        node = 0
        for s, p in zip(self._p_shift, pos, strict=True):
            node |= p << s
        for s, h in zip(self._h_shift, held, strict=True):
            node |= h << s
        letter = 0
        for i, (s, v) in enumerate(zip(self._o_shift, locs, strict=True)):
            node |= v << s
            if v != n:
                letter |= masks[i][v]
        return node | (letter << self.letter_shift)

    # -- the protocol -------------------------------------------------------

    def start(self) -> int:
        return self._pack(self._start, [self._m] * self._k, self.layout.initial)

    def letter(self, node: int) -> int:
        return node >> self.letter_shift

    def successors(self, node: int) -> list[tuple[int, float]]:
        return [(v, w) for v, w, _ in self.transitions(node)]

    def transitions(self, node: int) -> list[Transition]:
        """Successors with their initial step weight and the pair ids of their grasps and
        places (what the joint search expands)."""
        options = self._options(node)
        if len(options) == 2:
            return self._two(node, *options)
        combos: list[tuple] = [(node, 0.0, (), (), False, True, ())]
        makespan = self.cost == "makespan"
        apart = self.apart
        # v: successor so far, c: its cost, ends: locations taken, pairs: grasps/places,
        # lc: a letter change done, idle: every robot so far waits, st: (robot, end, stance)
        for r, opts in enumerate(options):
            grown = []
            for v, c, ends, pairs, lc, idle, st in combos:
                for d, w, end, pid, changes, wait, code in opts:
                    if (changes and lc) or (end >= 0 and end in ends):
                        continue
                    if apart and any((*x, r, end, code) in apart for x in st):
                        continue
                    cost = c + w  # the sum; the max is taken below for a makespan
                    taken = (*ends, end) if end >= 0 else ends
                    grown.append(
                        (
                            v + d,
                            cost,
                            taken,
                            pairs + pid,
                            lc or changes,
                            idle and wait,
                            (*st, (r, end, code)),
                        )
                    )
            combos = grown
        if not makespan:
            return [(v, c, pairs) for v, c, _, pairs, _, idle, _ in combos if not idle]
        out = []
        for v, c, _, pairs, _, idle, st in combos:
            if not idle:
                top = max(self._cost_of(node, v, r) for r, _, _ in st)
                out.append((v, top + TIE_BREAK * c, pairs))
        return out

    def _cost_of(self, u: int, v: int, r: int) -> float:
        """The cost of robot r's action in the step u -> v (0 for a wait)."""
        pu, hu, _ = self.fields(u)
        pv, hv, _ = self.fields(v)
        if hu[r] != hv[r]:
            return self.manipulation_cost
        if pu[r] != pv[r]:
            return self._from[r][pu[r]][pv[r]]
        return 0.0

    def _two(self, node: int, first: list[Option], second: list[Option]) -> list[Transition]:
        """:meth:`transitions` for two robots (the common case, without partial combos)."""
        makespan = self.cost == "makespan"
        apart = self.apart
        out = []
        # d, w, e, p, c, z, s: node delta, cost, end, pair ids, changes the letter, waits,
        # stance code
        for d0, w0, e0, p0, c0, z0, s0 in first:
            for d1, w1, e1, p1, c1, z1, s1 in second:
                if (z0 and z1) or (c0 and c1) or (e0 >= 0 and e0 == e1):
                    continue
                if apart and (0, e0, s0, 1, e1, s1) in apart:
                    continue
                w = w0 + w1
                if makespan:
                    w = (w0 if w0 > w1 else w1) + TIE_BREAK * w
                out.append((node + d0 + d1, w, p0 + p1))
        return out

    def _options(self, node: int) -> list[list[Option]]:
        """Each robot's actions out of ``node`` (before the robots are combined)."""
        n, m, masks, ls = self._n, self._m, self.layout.masks, self.letter_shift
        pos, held, locs = self.fields(node)
        occ = [-1] * n
        for i, v in enumerate(locs):
            if v < n:
                occ[v] = i
        taken = self._blocked.union(p for p in pos if p < n)
        unreachable = self.unreachable
        out = []
        for r in range(self._k):
            p, h, row, ps = pos[r], held[r], self._from[r][pos[r]], self._p_shift[r]
            # stance code where the robot waits: what it holds, or what rests where it is
            here = -1 if p >= n else (m + h if h < m else occ[p])
            opts: list[Option] = [(0, 0.0, p if p < n else -1, (), False, True, here)]
            for loc in range(n):
                if loc in taken or row[loc] == INF or (h == m and occ[loc] < 0):
                    continue
                code = m + h if h < m else occ[loc]
                if unreachable and (r, loc, code) in unreachable:
                    continue
                opts.append(((loc - p) << ps, row[loc], loc, (), False, False, code))  # move/hold
            c_m = self.manipulation_cost
            if p < n and h == m and occ[p] >= 0 and (r, p, m + occ[p]) not in unreachable:
                i = occ[p]  # grasp
                mask = masks[i][p]
                d = ((i - m) << self._h_shift[r]) + ((n - p) << self._o_shift[i]) - (mask << ls)
                opts.append((d, c_m, p, (self._pid(r, i, p),), mask != 0, False, m + i))
            elif p < n and h < m and occ[p] < 0 and (r, p, h) not in unreachable:
                mask = masks[h][p]  # place
                d = ((m - h) << self._h_shift[r]) - ((n - p) << self._o_shift[h]) + (mask << ls)
                opts.append((d, c_m, p, (self._pid(r, h, p),), mask != 0, False, h))
            out.append(opts)
        return out

    def _pid(self, r: int, i: int, loc: int) -> int:
        return (r * self._m + i) * self._n + loc

    def pairs_of(self, u: int, v: int) -> tuple[int, ...]:
        """Pair ids ``robot * (n_objects * n_locations) + obj * n_locations + loc`` of every
        grasp and place the step u -> v does, in robot order."""
        pos, held_u, _ = self.fields(u)
        _, held_v, _ = self.fields(v)
        out = []
        for r, (a, b) in enumerate(zip(held_u, held_v, strict=True)):
            if a != b:
                out.append(self._pid(r, b if a == self._m else a, pos[r]))
        return tuple(out)

    def pair_of(self, u: int, v: int) -> int:
        """The one grasp or place of u -> v (-1 for none); ValueError when the step has
        several (see :meth:`pairs_of`)."""
        pairs = self.pairs_of(u, v)
        if len(pairs) > 1:
            raise ValueError("a joint step with several grasps/places: use pairs_of")
        return pairs[0] if pairs else -1

    def decode(self, node: int) -> JointState:
        lay, n, m = self.layout, self._n, self._m
        pos, held, locs = self.fields(node)
        holder = {h: name for h, name in zip(held, self.robot_names, strict=True) if h < m}
        robots = tuple(
            RobotPosition(
                robot=name,
                at=lay.location_names[p] if p < n else lay.node_names[self.start_nodes[r]],
                held=lay.object_names[h] if h < m else None,
            )
            for r, (name, p, h) in enumerate(zip(self.robot_names, pos, held, strict=True))
        )
        objects = tuple(
            lay.location_names[v] if v < n else held_by(holder[i]) for i, v in enumerate(locs)
        )
        return JointState(objects=objects, robots=robots)

    def encode(self, state: JointState) -> int:
        """Inverse of :meth:`decode`."""
        lay, n = self.layout, self._n
        names = lay.location_names
        if tuple(r.robot for r in state.robots) != self.robot_names:
            raise ValueError(f"robots {state.robots} are not {self.robot_names}")
        pos = [names.index(r.at) if r.at in names else n for r in state.robots]
        held = [self._m if r.held is None else lay.object_names.index(r.held) for r in state.robots]
        locs = [names.index(s) if s in names else n for s in state.objects]
        return self._pack(pos, held, locs)

    # -- what a step does ---------------------------------------------------

    def step_of(self, u: int, v: int) -> JointStep:
        """The actions of transition u -> v (waits left out) and its initial weight."""
        a, b = self.decode(u), self.decode(v)
        pos_u = self.fields(u)[0]
        actions = []
        kind: RobotActionKind
        for r, (x, y) in enumerate(zip(a.robots, b.robots, strict=True)):
            if x.held != y.held:
                kind = "grasp" if x.held is None else "place"
                obj, source, cost = x.held or y.held, None, self.manipulation_cost
            elif x.at != y.at:
                kind = "move" if x.held is None else "hold"
                obj, source = x.held, x.at
                cost = self._from[r][pos_u[r]][self.layout.location_names.index(y.at)]
            else:
                continue
            actions.append(
                RobotAction(
                    robot=x.robot, kind=kind, obj=obj, source=source, location=y.at, cost=cost
                )
            )
        costs = [act.cost for act in actions]
        total = sum(costs)
        if self.cost == "makespan":
            total = max(costs, default=0.0) + TIE_BREAK * total
        return JointStep(transition=(u, v), actions=tuple(actions), cost=total)


def joint_steps(abstraction: JointAbstraction, nodes: Sequence[int]) -> tuple[JointStep, ...]:
    """What each step of a joint node path does (a guide's ``nodes``)."""
    return tuple(abstraction.step_of(u, v) for u, v in pairwise(nodes))


def _acting(scene: Scene, robots: Sequence[str] | None) -> tuple[RobotSpec, ...]:
    from ltlmanip.errors import InputError, UnknownNameError

    if not scene.robots:
        raise InputError(f"scene {scene.name!r} has no robot for the joint abstraction")
    if robots is None:
        return scene.robots
    names = scene.robot_names
    for name in robots:
        if name not in names:
            raise UnknownNameError("robot", name, names, where="JointAbstraction robots")
    if not robots or len(set(robots)) < len(robots):
        raise InputError(f"acting robots must be distinct and at least one, got {list(robots)}")
    return tuple(r for r in scene.robots if r.name in set(robots))


def _move_costs(layout: Layout, style: JointStyle) -> tuple[tuple[float, ...], ...]:
    """Per graph node a, per location l: the cost of a move or hold from a to l."""
    n, size = len(layout.location_names), len(layout.node_names)
    if style == "naive":
        return tuple(tuple(INF if a == b else 1.0 for b in range(n)) for a in range(size))
    rows = []
    for a in range(size):  # breadth-first hops over the location graph, areas included
        hops = [INF] * size
        hops[a] = 0.0
        queue = deque([a])
        while queue:
            x = queue.popleft()
            for y in layout.neighbours[x]:
                if hops[y] == INF:
                    hops[y] = hops[x] + 1.0
                    queue.append(y)
        rows.append(tuple(INF if b == a else hops[b] for b in range(n)))
    return tuple(rows)
