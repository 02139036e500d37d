"""A small relaxed abstraction that every concrete abstraction node maps onto.

The map ``alpha`` keeps what decides the letter and what costs: the *class*
of the end effector's graph node, what is held (a relevant object, some
irrelevant one, nothing) and the class of each relevant object's location.
An object is relevant when some proposition mentions it; two locations are
in one class when every relevant object gets the same letter bits at
either. Intermediate areas keep a class each (manipulation abstraction);
the naive abstraction's start area too. The manipulation abstraction's
action field is dropped: its grasp and place nodes map onto the move and
hold nodes next to them, and the 0-weight move -> grasp and hold -> place
transitions stay inside one relaxed node.

The relaxed rules keep every concrete edge: each concrete transition u -> v
is either a relaxed edge alpha(u) -> alpha(v) or stays inside one relaxed
node (a move between two locations of one class, a move -> grasp or
hold -> place step). They drop what only restricts: the robot may move from
any node, a grasp needs the object's class equal to the robot's, a place
never checks that the location is free, irrelevant objects are grasped and
placed anywhere. So a shortest relaxed path is never longer than a concrete
one (see ``docs/search.md``).
"""

from __future__ import annotations

from collections import deque

from ltlmanip.abstraction import GRIPPER, AbstractState

NONE, OTHER = -1, -2
"""``held`` values besides a relevant object's index: nothing, an irrelevant object."""
GRIP = -1
"""Class of a relevant object that is in the gripper."""

RelaxedNode = tuple[int, int, tuple[int, ...]]
"""(robot class, held, class of each relevant object)."""


class RelaxedGraph:
    """The relaxed graph reachable from the image of the abstraction's start.

    Built once per (abstraction, propositions); nodes are numbered 0..n-1.
    """

    def __init__(self, abstraction):
        lay = abstraction.layout
        self.manip = abstraction.name == "manip"
        """Whether moves follow the location graph (else: any location to any other)."""
        n_loc = len(lay.location_names)
        masks = lay.masks
        self.relevant = tuple(i for i in range(len(masks)) if any(masks[i]))
        """Indices of the objects some proposition mentions."""
        self._has_other = len(self.relevant) < len(lay.object_names)
        keys = [tuple(masks[i][loc] for i in self.relevant) for loc in range(n_loc)]
        class_of_key: dict[tuple[int, ...], int] = {}
        self.loc_class = tuple(class_of_key.setdefault(k, len(class_of_key)) for k in keys)
        """Class of each location (index into ``layout.location_names``)."""
        self.n_loc_classes = len(class_of_key)
        self.class_masks = tuple(
            tuple(key[j] for key in class_of_key) for j in range(len(self.relevant))
        )
        """``class_masks[j][c]``: letter bits of relevant object j resting in class c."""
        self._robot_class = self._robot_classes(lay, n_loc)
        self.robot_adj = self._adjacency(lay, n_loc)
        """Robot class -> the other robot classes one move away."""
        self._rel_index = {lay.object_names[i]: j for j, i in enumerate(self.relevant)}
        self._loc_index = dict(zip(lay.location_names, self.loc_class, strict=True))
        self._node_class = dict(zip(lay.node_names, self._robot_class, strict=False))
        if not self.manip and lay.start_node >= n_loc:
            self._node_class[lay.node_names[lay.start_node]] = self.n_loc_classes
        self.nodes: list[RelaxedNode] = []
        self.index: dict[RelaxedNode, int] = {}
        self.letters: list[int] = []
        """Letter of each relaxed node (equal to the letter of every node mapped onto it)."""
        self.edges: list[tuple[int, int, float]] = []
        """(source, target, initial cost): 1 for a move, 0 otherwise."""
        self.edge_pairs: list[tuple[int, int] | None] = []
        """Per edge: (held, class) of a grasp or place (relevant index or OTHER), else None."""
        self._build(self.alpha_state(abstraction.decode(abstraction.start())))

    # -- classes ------------------------------------------------------------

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
        objs = (
            [i for i in range(len(lay.object_names)) if i not in self.relevant]
            if held == OTHER
            else [self.relevant[held]]
        )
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
        held = NONE if state.grasped is None else self._rel_index.get(state.grasped, OTHER)
        return (self._node_class[state.ee], held, classes)

    # -- building -----------------------------------------------------------

    def _letter(self, classes: tuple[int, ...]) -> int:
        out = 0
        for j, c in enumerate(classes):
            if c != GRIP:
                out |= self.class_masks[j][c]
        return out

    def _add(self, node: RelaxedNode, queue: deque) -> int:
        found = self.index.get(node)
        if found is None:
            found = self.index[node] = len(self.nodes)
            self.nodes.append(node)
            self.letters.append(self._letter(node[2]))
            queue.append(found)
        return found

    def _build(self, start: RelaxedNode) -> None:
        queue: deque[int] = deque()
        self._add(start, queue)
        while queue:
            a = queue.popleft()
            r, held, _ = self.nodes[a]
            for target, cost in self.successors(self.nodes[a]):
                b = self._add(target, queue)
                self.edges.append((a, b, cost))
                moved = held if held != NONE else target[1]
                self.edge_pairs.append(
                    None if target[0] != r or moved == held == NONE else (moved, r)
                )

    def successors(self, node: RelaxedNode) -> list[tuple[RelaxedNode, float]]:
        """Relaxed successors with their initial cost."""
        r, held, cls = node
        out: list[tuple[RelaxedNode, float]] = [((r2, held, cls), 1.0) for r2 in self.robot_adj[r]]
        if r >= self.n_loc_classes:  # an area: no grasp or place
            return out
        if held == NONE:
            for j, c in enumerate(cls):
                if c == r:
                    out.append(((r, j, _with(cls, j, GRIP)), 0.0))
            if self._has_other:
                out.append(((r, OTHER, cls), 0.0))
        else:
            placed = cls if held == OTHER else _with(cls, held, r)
            out.append(((r, NONE, placed), 0.0))
        return out


def _with(cls: tuple[int, ...], j: int, value: int) -> tuple[int, ...]:
    return (*cls[:j], value, *cls[j + 1 :])
