"""A small relaxed abstraction that every concrete abstraction node maps onto.

The map ``alpha`` keeps what decides the letter and what costs: the *class*
of the end effector's graph node, what is held (a relevant object, some
irrelevant one, nothing), the class of each relevant object's location
and, for the few classes that can fill up, how many irrelevant objects
stand there (the *occupants*). An object is relevant when some proposition
mentions it. Two locations are in one class when every relevant object
gets the same letter bits at either, except that a letter-free location a
relevant object starts on gets a class of its own (so reaching that
object from elsewhere costs a move). Intermediate areas keep a class each
(manipulation abstraction); the naive abstraction's start area too. The
manipulation abstraction's action field is dropped: its grasp and place
nodes map onto the move and hold nodes next to them, and the 0-weight
move -> grasp and hold -> place transitions stay inside one relaxed node.

Occupants are counted in the *tracked* classes: those where a relevant
object has a letter bit and that hold no more locations than there are
objects (a class that can never fill needs no count). So a relevant
object can only be put into a tracked class that has a free spot, and an
occupant blocking the only trash spot must be grasped and carried away
first, at the price of the moves that takes.

The relaxed rules keep every concrete edge: each concrete transition u -> v
is either a relaxed edge alpha(u) -> alpha(v) or stays inside one relaxed
node (a move between two locations of one class, a move -> grasp or
hold -> place step). They drop what only restricts: the robot may move from
any node of a class, a grasp needs the object's class equal to the
robot's, a place checks only that the class is not full by the objects it
counts (relevant objects, and occupants where tracked), irrelevant objects
are grasped from any untracked class. So a shortest relaxed path is never
longer than a concrete one (see ``docs/search.md``).
"""

from __future__ import annotations

from collections import deque

import numpy as np

from ltlmanip.abstraction import GRIPPER, AbstractState

NONE, OTHER = -1, -2
"""``held`` values besides a relevant object's index: nothing, an irrelevant object."""
GRIP = -1
"""Class of a relevant object that is in the gripper."""

RelaxedNode = tuple[int, int, tuple[int, ...], tuple[int, ...]]
"""(robot class, held, class of each relevant object, occupants of each tracked class)."""
Config = tuple[int, tuple[int, ...], tuple[int, ...]]
"""A relaxed node without its robot class."""


class RelaxedGraph:
    """The relaxed graph reachable from the image of the abstraction's start.

    Built once per (abstraction, propositions). A node is a *config* (held,
    classes, occupants) reachable by grasps and places, with the robot in
    any of its classes (moves reach them all; an unreachable robot class
    only adds nodes that no concrete node maps onto). Node index: ``config *
    n_robot + robot class``. Edges are numpy arrays, moves first.
    """

    def __init__(self, abstraction):
        lay = abstraction.layout
        self.manip = abstraction.name == "manip"
        """Whether moves follow the location graph (else: any location to any other)."""
        n_loc = len(lay.location_names)
        masks = lay.masks
        self.relevant = tuple(i for i in range(len(masks)) if any(masks[i]))
        """Indices of the objects some proposition mentions."""
        self.irrelevant = tuple(i for i in range(len(masks)) if not any(masks[i]))
        """Indices of the other objects (occupants)."""
        self.loc_class = self._classes(lay, n_loc)
        """Class of each location (index into ``layout.location_names``)."""
        self.n_loc_classes = n_classes = max(self.loc_class, default=-1) + 1
        size = [0] * n_classes
        first = [0] * n_classes
        for loc in reversed(range(n_loc)):
            size[self.loc_class[loc]] += 1
            first[self.loc_class[loc]] = loc
        self.capacity = tuple(size)
        """Locations in each class."""
        self.class_masks = tuple(
            tuple(masks[i][first[c]] for c in range(n_classes)) for i in self.relevant
        )
        """``class_masks[j][c]``: letter bits of relevant object j resting in class c."""
        m = len(lay.object_names)
        labelled = [any(cm[c] for cm in self.class_masks) for c in range(n_classes)]
        self.tracked = tuple(
            c for c in range(n_classes) if self.irrelevant and labelled[c] and size[c] <= m
        )
        """Classes whose occupants are counted (labelled, and small enough to fill up)."""
        self._slot = [-1] * n_classes
        for k, c in enumerate(self.tracked):
            self._slot[c] = k
        self._robot_class = self._robot_classes(lay, n_loc)
        self.robot_adj = self._adjacency(lay, n_loc)
        """Robot class -> the other robot classes one move away."""
        self._rel_index = {lay.object_names[i]: j for j, i in enumerate(self.relevant)}
        self._loc_index = dict(zip(lay.location_names, self.loc_class, strict=True))
        self._irrelevant_names = frozenset(lay.object_names[i] for i in self.irrelevant)
        self._node_class = dict(zip(lay.node_names, self._robot_class, strict=False))
        if not self.manip and lay.start_node >= n_loc:
            self._node_class[lay.node_names[lay.start_node]] = self.n_loc_classes
        self.n_robot = n_robot = len(lay.node_names) - n_loc + n_classes + (not self.manip)
        """Robot classes: location classes, then areas (the naive start area)."""
        self.configs: list[Config] = []
        """What the nodes hold besides the robot class: (held, classes, occupants)."""
        self.config_index: dict[Config, int] = {}
        self._config_letters: list[int] = []
        src: list[int] = []
        dst: list[int] = []
        self.edge_pairs: list[tuple[int, int]] = []
        """Per grasp/place edge (after the moves): the (held, class) it moves."""
        start = self.alpha_state(abstraction.decode(abstraction.start()))
        self._build(start[1:], src, dst)
        moves = [(a, b) for a, nbs in enumerate(self.robot_adj) for b in nbs]
        k = np.arange(len(self.configs), dtype=np.int64)[:, None] * n_robot
        ends = np.asarray(moves, dtype=np.int64).reshape(-1, 2)
        self.n_moves = len(moves) * len(self.configs)
        """Edges 0..n_moves-1 are moves (initial cost 1), the rest grasps and places (0)."""
        self.src = np.concatenate([(k + ends[:, 0]).ravel(), np.asarray(src, dtype=np.int64)])
        """Source node of each edge; node ``config * n_robot + robot class``."""
        self.dst = np.concatenate([(k + ends[:, 1]).ravel(), np.asarray(dst, dtype=np.int64)])
        """Target node of each edge."""
        self.num_nodes = len(self.configs) * n_robot
        self.letters = np.repeat(np.asarray(self._config_letters, dtype=np.int64), n_robot)
        """Letter of each relaxed node (equal to the letter of every node mapped onto it)."""

    @property
    def edges(self) -> list[tuple[int, int, float]]:
        """(source, target, initial cost) of every edge (for tests and inspection)."""
        cost = [1.0] * self.n_moves + [0.0] * (len(self.src) - self.n_moves)
        return list(zip(self.src.tolist(), self.dst.tolist(), cost, strict=True))

    def node(self, index: int) -> RelaxedNode:
        """The relaxed node of an index."""
        k, r = divmod(index, self.n_robot)
        return (r, *self.configs[k])

    def index_of(self, node: RelaxedNode) -> int:
        """The index of a relaxed node (KeyError if unreachable)."""
        return self.config_index[node[1:]] * self.n_robot + node[0]

    # -- classes ------------------------------------------------------------

    def _classes(self, lay, n_loc: int) -> tuple[int, ...]:
        """Letter classes; a letter-free location a relevant object starts on on its own."""
        masks = lay.masks
        keys: list[tuple] = [tuple(masks[i][loc] for i in self.relevant) for loc in range(n_loc)]
        for i in self.relevant:
            loc = lay.initial[i]
            if not any(keys[loc]):
                keys[loc] = ("start", loc)
        class_of_key: dict[tuple, int] = {}
        return tuple(class_of_key.setdefault(k, len(class_of_key)) for k in keys)

    def _robot_classes(self, lay, n_loc: int) -> tuple[int, ...]:
        """Class of each location-graph node: its location class, or one per area."""
        out = list(self.loc_class)
        out += [self.n_loc_classes + a for a in range(len(lay.node_names) - n_loc)]
        return tuple(out)

    def _adjacency(self, lay, n_loc: int) -> tuple[tuple[int, ...], ...]:
        if self.manip:
            size = len(lay.node_names) - n_loc + self.n_loc_classes
            adj: list[set[int]] = [set() for _ in range(size)]
            for a, nbs in enumerate(lay.neighbours):
                for b in nbs:
                    ca, cb = self._robot_class[a], self._robot_class[b]
                    if ca != cb:
                        adj[ca].add(cb)
            return tuple(tuple(sorted(s)) for s in adj)
        # naive: from any location (or the start area) to any other location
        size = self.n_loc_classes + 1
        adj = [set() for _ in range(size)]
        for x in range(n_loc):
            for y in range(n_loc):
                if x != y and self.loc_class[x] != self.loc_class[y]:
                    adj[self.loc_class[x]].add(self.loc_class[y])
        adj[self.n_loc_classes] = set(self.loc_class)
        return tuple(tuple(sorted(s)) for s in adj)

    def pair_ids(self, key: tuple[int, int], lay) -> frozenset[int]:
        """Pair ids (``obj * n_locations + loc``) of the concrete grasps/places of edge ``key``."""
        held, r = key
        n = len(lay.location_names)
        objs = self.irrelevant if held == OTHER else (self.relevant[held],)
        locs = [loc for loc in range(n) if self.loc_class[loc] == r]
        return frozenset(i * n + loc for i in objs for loc in locs)

    # -- the map ------------------------------------------------------------

    def alpha_state(self, state: AbstractState) -> RelaxedNode:
        """The relaxed node of a decoded abstraction node."""
        loc_index = self._loc_index
        classes = tuple(
            GRIP if state.objects[i] == GRIPPER else loc_index[state.objects[i]]
            for i in self.relevant
        )
        occ = [0] * len(self.tracked)
        slot = self._slot
        for i in self.irrelevant:
            where = state.objects[i]
            if where != GRIPPER and slot[loc_index[where]] >= 0:
                occ[slot[loc_index[where]]] += 1
        held = NONE if state.grasped is None else self._rel_index.get(state.grasped, OTHER)
        return (self._node_class[state.ee], held, classes, tuple(occ))

    # -- building -----------------------------------------------------------

    def _letter(self, classes: tuple[int, ...]) -> int:
        out = 0
        for j, c in enumerate(classes):
            if c != GRIP:
                out |= self.class_masks[j][c]
        return out

    def _add(self, config: Config, queue: deque) -> int:
        found = self.config_index.get(config)
        if found is None:
            found = self.config_index[config] = len(self.configs)
            self.configs.append(config)
            self._config_letters.append(self._letter(config[1]))
            queue.append(found)
        return found

    def _build(self, start: Config, src: list[int], dst: list[int]) -> None:
        """Configs reachable by grasps and places (the robot reaches every class by moves)."""
        queue: deque[int] = deque()
        self._add(start, queue)
        n_robot, pairs, configs, add = self.n_robot, self.edge_pairs, self.configs, self._add
        while queue:
            k = queue.popleft()
            held, cls, occ = configs[k]
            for r in range(self.n_loc_classes):
                for target, key in self._manipulations((r, held, cls, occ)):
                    src.append(k * n_robot + r)
                    dst.append(add(target[1:], queue) * n_robot + r)
                    pairs.append(key)

    def _manipulations(self, node: RelaxedNode) -> list[tuple[RelaxedNode, tuple[int, int]]]:
        """Grasps and places from ``node``, with the (held, class) they move."""
        r, held, cls, occ = node
        if r >= self.n_loc_classes:  # an area: no grasp or place
            return []
        k = self._slot[r]
        out: list[tuple[RelaxedNode, tuple[int, int]]] = []
        if held == NONE:
            for j, c in enumerate(cls):
                if c == r:
                    out.append(((r, j, _with(cls, j, GRIP), occ), (j, r)))
            if self.irrelevant and (k < 0 or occ[k] > 0):
                taken = occ if k < 0 else _with(occ, k, occ[k] - 1)
                out.append(((r, OTHER, cls, taken), (OTHER, r)))
            return out
        used = sum(1 for c in cls if c == r) + (occ[k] if k >= 0 else 0)
        if used >= self.capacity[r]:
            return out
        if held == OTHER:
            out.append(((r, NONE, cls, occ if k < 0 else _with(occ, k, occ[k] + 1)), (OTHER, r)))
        else:
            out.append(((r, NONE, _with(cls, held, r), occ), (held, r)))
        return out

    def successors(self, node: RelaxedNode) -> list[tuple[RelaxedNode, float]]:
        """Relaxed successors with their initial cost."""
        out = [((r2, node[1], node[2], node[3]), 1.0) for r2 in self.robot_adj[node[0]]]
        return out + [(target, 0.0) for target, _ in self._manipulations(node)]


def _with(values: tuple[int, ...], j: int, value: int) -> tuple[int, ...]:
    return (*values[:j], value, *values[j + 1 :])
