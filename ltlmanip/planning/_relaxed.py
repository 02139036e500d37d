"""A small relaxed abstraction that every concrete abstraction node maps onto.

The map ``alpha`` keeps what decides the letter and what costs: the *class*
of the end effector's graph node, what is held (a relevant object, some
irrelevant one, nothing), the class of each relevant object's location,
for the few classes blocked at the start how many irrelevant objects stand
there (the *occupants*), and then also what stands at the robot's own spot
(so reaching another object of the same class costs a move). An object is
relevant when some proposition mentions it. Two locations are in one class
when every relevant object gets the same letter bits at either.
Intermediate areas keep a class each
(manipulation abstraction); the naive abstraction's start area too. The
manipulation abstraction's action field is dropped: its grasp and place
nodes map onto the move and hold nodes next to them, and the 0-weight
move -> grasp and hold -> place transitions stay inside one relaxed node.

Occupants are counted in the *tracked* classes: those where a relevant
object has a letter bit and that are full at the start with occupants
among the objects there (elsewhere occupants are not counted and may be
taken for free). Only when some class is tracked do nodes also record
what stands at the robot's spot. So a relevant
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
from typing import NamedTuple

import numpy as np

from ltlmanip.abstraction import GRIPPER, AbstractState, Moves
from ltlmanip.planning._budget import (
    CHECK_EVERY,
    NO_LIMITS,
    RELAXED_EDGE_BYTES,
    RELAXED_NODE_BYTES,
    BuildLimits,
)

NONE, OTHER = -1, -2
"""``held`` values besides a relevant object's index: nothing, an irrelevant object."""
GRIP = -1
"""Class of a relevant object that is in the gripper."""

RelaxedNode = tuple[int, int, tuple[int, ...], tuple[int, ...], int]
"""(robot class, held, class of each relevant object, occupants of each tracked class, what
stands at the robot's spot: NONE, OTHER or a relevant index)."""
Config = tuple[int, tuple[int, ...], tuple[int, ...]]
"""A relaxed node without its robot class."""


class Manipulation(NamedTuple):
    """One relaxed grasp or place: from (config, robot class, at) to (config_after, robot
    class, at_after)."""

    config: int
    """Index of the config before."""
    robot: int
    """Robot class (a location class: grasps and places happen at locations)."""
    at: int
    """What stands at the robot's spot before: NONE, OTHER or a relevant index."""
    config_after: int
    """Index of the config after."""
    at_after: int
    """What stands at the robot's spot after."""
    moved: tuple[int, int]
    """(held, class) moved: a relevant index or OTHER, and the class it leaves or enters."""


class RelaxedGraph:
    """The relaxed graph reachable from the image of the abstraction's start.

    Built once per (abstraction, propositions). A node is a *config* (held,
    classes, occupants) reachable by grasps and places, with the robot in
    any of its classes (moves reach them all; an unreachable robot class
    only adds nodes that no concrete node maps onto). Node index: ``config *
    n_robot + robot class``. Edges are numpy arrays, moves first.
    """

    def __init__(self, abstraction, limits: BuildLimits = NO_LIMITS):
        self.limits = limits
        """Deadline and memory budget of the build (checked every few thousand configs)."""
        lay = abstraction.layout
        self.along_graph = abstraction.moves is Moves.GRAPH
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
        blocked = [False] * n_classes
        for i in self.irrelevant:
            blocked[self.loc_class[lay.initial[i]]] = True
        full = [0] * n_classes
        for i in range(m):
            full[self.loc_class[lay.initial[i]]] += 1
        self.tracked = tuple(
            c for c in range(n_classes) if labelled[c] and blocked[c] and full[c] >= size[c]
        )
        """Classes whose occupants are counted: labelled, and full at the start with occupants
        among the objects there (blockers a relevant object may need to clear away)."""
        self._slot = [-1] * n_classes
        for k, c in enumerate(self.tracked):
            self._slot[c] = k
        self._robot_class = self._robot_classes(lay, n_loc)
        self.robot_adj = self._adjacency(lay, n_loc)
        """Robot class -> the other robot classes one move away."""
        self._rel_index = {lay.object_names[i]: j for j, i in enumerate(self.relevant)}
        self._loc_index = dict(zip(lay.location_names, self.loc_class, strict=True))
        self._names = lay.object_names
        self._node_class = dict(zip(lay.node_names, self._robot_class, strict=False))
        if not self.along_graph and lay.start_node >= n_loc:
            self._node_class[lay.node_names[lay.start_node]] = self.n_loc_classes
        self.spot = bool(self.tracked)
        """Whether nodes record what stands at the robot's spot: only when there are blockers
        to clear (tracked classes), where it pays; elsewhere the extra nodes and edges (many
        with the naive abstraction's any-to-any moves) cost more than they save."""
        self.n_robot = len(self.robot_adj)
        """Robot classes: location classes, then areas (naive: the start area)."""
        self._internal = self._internal_moves(lay, n_loc)
        self.configs: list[Config] = []
        """What the nodes hold besides the robot: (held, classes, occupants)."""
        self.config_index: dict[Config, int] = {}
        self._config_letters: list[int] = []
        self._manip_ints: list[int] = []
        """Every relaxed grasp and place found while building: the first five fields of its
        :class:`Manipulation`, five ints in a row (a flat list: a build makes hundreds of
        thousands, and a record each costs several times the appends)."""
        self.edge_pairs: list[tuple[int, int]] = []
        """Per grasp/place edge (after the moves): the (held, class) it moves, the
        :attr:`Manipulation.moved` of :attr:`manipulations`."""
        start = self.alpha_state(abstraction.decode(abstraction.start()))
        self._build(start[1:4])
        self._lay_out()
        self.bytes = self.num_nodes * RELAXED_NODE_BYTES + len(self.src) * RELAXED_EDGE_BYTES
        """Estimated memory of the graph."""
        limits.check(f"a relaxed graph of {self.num_nodes:,} nodes", self.bytes)

    def _lay_out(self) -> None:
        """Number the nodes (config, robot class, at) and write the edge arrays, with numpy.

        ``allowed[k, r, c]`` says whether config k with the robot in class r
        has a node whose ``at`` is column c: NONE, OTHER, then relevant object
        j at column 2 + j. Nodes are numbered in (k, r, c) order; a move joins
        every node of (k, r) to every node of (k, r2) for a neighbouring class
        r2, and two nodes of (k, r) when the class has an internal move.
        """
        allowed = self._allowed()
        n_robot = allowed.shape[1]
        numbers = np.full(allowed.size, -1, dtype=np.int64)
        numbers[allowed.ravel()] = np.arange(int(allowed.sum()))
        ids = numbers.reshape(allowed.shape)
        ks, rs, cols = np.nonzero(allowed)  # in (k, r, c) order: the numbering's
        ats = np.where(cols == 0, NONE, np.where(cols == 1, OTHER, cols - 2))
        keys = zip(ks.tolist(), rs.tolist(), ats.tolist(), strict=True)
        self.keys: list[tuple[int, int, int]] = list(keys)
        """(config, robot class, at) of each node."""
        self.index: dict[tuple[int, int, int], int] = {key: i for i, key in enumerate(self.keys)}
        """(config, robot class, at) -> node index."""
        some = np.logical_or.reduce(allowed, axis=0)  # (r, c) columns with a node at all
        src: list[np.ndarray] = []
        dst: list[np.ndarray] = []
        for r in range(n_robot):
            for r2 in (*self.robot_adj[r], *((r,) if self._internal[r] else ())):
                for c in np.flatnonzero(some[r]):
                    for c2 in np.flatnonzero(some[r2]):
                        if r2 == r and c2 == c:
                            continue
                        both = np.flatnonzero(allowed[:, r, c] & allowed[:, r2, c2])
                        src.append(ids[both, r, c])
                        dst.append(ids[both, r2, c2])
        moves = sum(len(x) for x in src)
        self.n_moves = moves
        """Edges 0..n_moves-1 are moves (initial cost 1), the rest grasps and places (0)."""
        if self.edge_pairs:
            # columns: config, robot, at, config_after, at_after (Manipulation's first five)
            cols5 = np.asarray(self._manip_ints, dtype=np.int64).reshape(-1, 5).T
            cfg, rob, at, cfg2, at2 = cols5
            src.append(ids[cfg, rob, _column(at)])
            dst.append(ids[cfg2, rob, _column(at2)])
        self.src = np.concatenate(src) if src else np.zeros(0, dtype=np.int64)
        """Source node of each edge."""
        self.dst = np.concatenate(dst) if dst else np.zeros(0, dtype=np.int64)
        """Target node of each edge."""
        if (self.src < 0).any() or (self.dst < 0).any():  # a grasp/place to a node not laid out
            raise AssertionError("relaxed graph: an edge ends at a node that was not laid out")
        self.num_nodes = len(self.keys)
        self.letters = np.asarray(self._config_letters, dtype=np.int64)[ks]
        """Letter of each relaxed node (equal to the letter of every node mapped onto it)."""

    def _allowed(self) -> np.ndarray:
        """``allowed[k, r, c]``: config k, robot class r, at column c (see :meth:`_lay_out`).

        What may stand at the robot's spot in class r: NONE if the counted
        objects leave a spot free, OTHER (an occupant) if the class is
        tracked with occupants or untracked with a spot not taken by a
        relevant object, relevant j if it rests in r; at an area, or when
        spots are not recorded, only NONE.
        """
        n_configs, n_rel = len(self.configs), len(self.relevant)
        cls = np.asarray([c[1] for c in self.configs], dtype=np.int64).reshape(n_configs, n_rel)
        occ = np.asarray([c[2] for c in self.configs], dtype=np.int64)
        occ = occ.reshape(n_configs, len(self.tracked))
        allowed = np.zeros((n_configs, self.n_robot, 2 + n_rel), dtype=bool)
        for r in range(self.n_robot):
            if r >= self.n_loc_classes or not self.spot:
                allowed[:, r, 0] = True
                continue
            k = self._slot[r]
            used = (cls == r).sum(axis=1) + (occ[:, k] if k >= 0 else 0)
            free = used < self.capacity[r]
            allowed[:, r, 0] = free
            if self.irrelevant:
                allowed[:, r, 1] = occ[:, k] > 0 if k >= 0 else free
            allowed[:, r, 2:] = cls == r
        return allowed

    def _internal_moves(self, lay, n_loc: int) -> list[bool]:
        """Per robot class: whether the robot moves between two of its locations directly."""
        out = [False] * self.n_robot
        if self.spot and not self.along_graph:  # naive: any location to any other
            for c in range(self.n_loc_classes):
                out[c] = self.capacity[c] > 1
        elif self.spot:
            for a, nbs in enumerate(lay.neighbours):
                for b in nbs:
                    if a < n_loc and b < n_loc and self.loc_class[a] == self.loc_class[b]:
                        out[self.loc_class[a]] = True
        return out

    @property
    def manipulations(self) -> list[Manipulation]:
        """Every relaxed grasp and place as a record (for tests and inspection)."""
        ints, out = self._manip_ints, []
        for e, moved in enumerate(self.edge_pairs):
            k, r, at, k2, at2 = ints[5 * e : 5 * e + 5]
            out.append(
                Manipulation(config=k, robot=r, at=at, config_after=k2, at_after=at2, moved=moved)
            )
        return out

    @property
    def edges(self) -> list[tuple[int, int, float]]:
        """(source, target, initial cost) of every edge (for tests and inspection)."""
        cost = [1.0] * self.n_moves + [0.0] * (len(self.src) - self.n_moves)
        return list(zip(self.src.tolist(), self.dst.tolist(), cost, strict=True))

    def index_of(self, node: RelaxedNode) -> int:
        """The index of a relaxed node (KeyError if unreachable)."""
        return self.index[(self.config_index[node[1:4]], node[0], node[4])]

    # -- classes ------------------------------------------------------------

    def _classes(self, lay, n_loc: int) -> tuple[int, ...]:
        """Letter classes: locations where every relevant object gets the same letter bits."""
        masks = lay.masks
        keys: list[tuple] = [tuple(masks[i][loc] for i in self.relevant) for loc in range(n_loc)]
        class_of_key: dict[tuple, int] = {}
        return tuple(class_of_key.setdefault(k, len(class_of_key)) for k in keys)

    def _robot_classes(self, lay, n_loc: int) -> tuple[int, ...]:
        """Class of each location-graph node: its location class, or one per area."""
        out = list(self.loc_class)
        out += [self.n_loc_classes + a for a in range(len(lay.node_names) - n_loc)]
        return tuple(out)

    def _adjacency(self, lay, n_loc: int) -> tuple[tuple[int, ...], ...]:
        if self.along_graph:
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
        at = NONE
        if self.spot:
            for i, where in enumerate(state.objects):
                if where == state.ee:
                    at = self._rel_index.get(self._names[i], OTHER)
        return (self._node_class[state.ee], held, classes, tuple(occ), at)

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

    def _build(self, start: Config) -> None:
        """Configs reachable by grasps and places (the robot reaches every class by moves)."""
        queue: deque[int] = deque()
        self._add(start, queue)
        configs, add = self.configs, self._add
        ints, moved = self._manip_ints, self.edge_pairs
        per_config = 2 * self.n_robot * RELAXED_NODE_BYTES  # about 2 `at` values per class
        while queue:
            k = queue.popleft()
            if k % CHECK_EVERY == 0:
                self.limits.check(f"{len(configs):,} relaxed configs", len(configs) * per_config)
            held, cls, occ = configs[k]
            for r in range(self.n_loc_classes):
                for target, key in self._manipulations((r, held, cls, occ)):
                    k2 = add(target[1:4], queue)
                    if not self.spot:
                        ints.extend((k, r, NONE, k2, NONE))
                    elif held == NONE:  # grasp: the spot held the object, then is free
                        ints.extend((k, r, key[0], k2, NONE))
                    else:  # place: the spot was free, then holds it
                        ints.extend((k, r, NONE, k2, key[0]))
                    moved.append(key)

    def _manipulations(self, node) -> list[tuple[tuple, tuple[int, int]]]:
        """Grasps and places from (r, held, classes, occupants), with the (held, class) moved."""
        r, held, cls, occ = node
        if r >= self.n_loc_classes:  # an area: no grasp or place
            return []
        k = self._slot[r]
        out: list[tuple[tuple, tuple[int, int]]] = []
        used = sum(1 for c in cls if c == r) + (occ[k] if k >= 0 else 0)
        if held == NONE:
            for j, c in enumerate(cls):
                if c == r:
                    out.append(((r, j, _with(cls, j, GRIP), occ), (j, r)))
            if self.irrelevant and (occ[k] > 0 if k >= 0 else used < self.capacity[r]):
                taken = occ if k < 0 else _with(occ, k, occ[k] - 1)
                out.append(((r, OTHER, cls, taken), (OTHER, r)))
            return out
        if used >= self.capacity[r]:
            return out
        if held == OTHER:
            out.append(((r, NONE, cls, occ if k < 0 else _with(occ, k, occ[k] + 1)), (OTHER, r)))
        else:
            out.append(((r, NONE, _with(cls, held, r), occ), (held, r)))
        return out


def _column(at: np.ndarray) -> np.ndarray:
    """Column of an ``at`` value in :meth:`RelaxedGraph._allowed`: NONE 0, OTHER 1, j 2 + j."""
    return np.where(at == NONE, 0, np.where(at == OTHER, 1, at + 2))


def _with(values: tuple[int, ...], j: int, value: int) -> tuple[int, ...]:
    return (*values[:j], value, *values[j + 1 :])
