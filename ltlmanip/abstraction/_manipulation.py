"""The manipulation abstraction of thesis §4.1 as an implicit graph over packed ints.

Node fields, low bits first: action (2 bits), end-effector graph node,
grasped object (``none`` = nothing), the location of each object (a location
index or ``gripper``), and the node's letter. Edges follow the action graph
(rules 1-6 of DESIGN.md); unmentioned fields stay the same.
"""

from __future__ import annotations

from ltlmanip.abstraction._layout import arrangements, bits_for
from ltlmanip.abstraction._packed import PackedNodes
from ltlmanip.abstraction._protocol import AbstractState, Action, Moves
from ltlmanip.scene import Scene

MOVE, GRASP, HOLD, PLACE = 0, 1, 2, 3
_ACTIONS = (Action.MOVE, Action.GRASP, Action.HOLD, Action.PLACE)
_CODES = {a: i for i, a in enumerate(_ACTIONS)}


class ManipulationAbstraction(PackedNodes):
    """Nodes (object locations, ee, grasped, action); moves along the location graph."""

    name = "manip"
    moves = Moves.GRAPH

    def __init__(self, scene: Scene, propositions: tuple[str, ...]):
        super().__init__(scene, propositions)
        lay = self.layout
        self._init_packing(2 + bits_for(len(lay.node_names)))
        self._ee_shift = 2
        self._ee_mask = (1 << bits_for(len(lay.node_names))) - 1
        self._moves = tuple(
            tuple((nb - ee) << self._ee_shift for nb in lay.neighbours[ee])
            for ee in range(len(lay.node_names))
        )

    # -- the protocol -------------------------------------------------------

    def start(self) -> int:
        lay = self.layout
        return self._pack(lay.initial, lay.start_node, None, MOVE)

    def successors(self, node: int) -> list[tuple[int, float]]:
        action = node & 3
        ee = (node >> self._ee_shift) & self._ee_mask
        if not action & 1:  # MOVE (0) or HOLD (2)
            out = [(node + d, 1.0) for d in self._moves[ee]]
            if ee < self._n:
                out.append((node + 1, 0.0))  # move -> grasp, hold -> place
            return out
        if action == GRASP:
            i = self._object_at(node, ee)
            if i < 0:
                return []
            return [(self._pick(node, i, ee) + 1, 0.0)]  # grasp -> hold
        g = (node >> self._g_shift) & self._g_mask
        if self._object_at(node, ee) >= 0:
            return []
        return [(self._drop(node, g, ee) - 3, 0.0)]  # place -> move

    def decode(self, node: int) -> AbstractState:
        objects, grasped = self._decode_objects(node)
        return AbstractState(
            objects=objects,
            ee=self.layout.node_names[(node >> self._ee_shift) & self._ee_mask],
            grasped=grasped,
            action=_ACTIONS[node & 3],
        )

    def encode(self, state: AbstractState) -> int:
        lay = self.layout
        locs = self._location_values(state.objects)
        assert state.action is not None, "manipulation nodes carry an action"
        return self._pack(locs, lay.node_names.index(state.ee), state.grasped, _CODES[state.action])

    @staticmethod
    def reachable_size(scene: Scene) -> int:
        """Reachable nodes from the start (connected graph, |L| > |O|): (|G| + |L|) P(|L|+1, |O|).

        Move and hold nodes put the end effector at any of the |G| graph nodes,
        grasp and place nodes at any of the |L| locations; the objects take any
        arrangement with at most one in the gripper.
        """
        size = len(scene.locations) + len(scene.graph.areas)
        return (size + len(scene.locations)) * arrangements(scene)

    # -- packing ------------------------------------------------------------

    def _pack(self, locs, ee: int, grasped: str | None, action: int) -> int:
        return self._pack_common(locs, grasped) | action | (ee << self._ee_shift)
