"""The naive abstraction of thesis §5.5: no action field, no intermediate area.

Node fields, low bits first: robot position (a location index, or ``n`` for
its start area when that is not a location), grasped object, the location of
each object, and the node's letter. The robot moves between any two
locations (weight 1); it grasps the object at its location when nothing is
grasped, and places the grasped object at its location when that is free
(weight 0).
"""

from __future__ import annotations

from ltlmanip.abstraction._layout import arrangements, bits_for
from ltlmanip.abstraction._packed import PackedNodes
from ltlmanip.abstraction._protocol import AbstractState, Moves
from ltlmanip.scene import Scene


class NaiveAbstraction(PackedNodes):
    """Nodes (object locations, robot location, grasped); moves between any two locations."""

    name = "naive"
    moves = Moves.COMPLETE

    def __init__(self, scene: Scene, propositions: tuple[str, ...]):
        super().__init__(scene, propositions)
        lay = self.layout
        n = len(lay.location_names)
        self._init_packing(bits_for(n + 1))
        self._start_area = lay.node_names[lay.start_node]
        self._r_mask = (1 << bits_for(n + 1)) - 1
        self._moves = tuple(tuple(t - r for t in range(n) if t != r) for r in range(n + 1))

    def start(self) -> int:
        lay = self.layout
        r = lay.start_node if lay.start_node < self._n else self._n
        return self._pack(lay.initial, r, None)

    def successors(self, node: int) -> list[tuple[int, float]]:
        r = node & self._r_mask
        out = [(node + d, 1.0) for d in self._moves[r]]
        if r == self._n:
            return out
        g = (node >> self._g_shift) & self._g_mask
        i = self._object_at(node, r)
        if g == self._m:
            if i >= 0:
                out.append((self._pick(node, i, r), 0.0))
        elif i < 0:
            out.append((self._drop(node, g, r), 0.0))
        return out

    def decode(self, node: int) -> AbstractState:
        objects, grasped = self._decode_objects(node)
        r = node & self._r_mask
        return AbstractState(
            objects=objects,
            ee=self._start_area if r == self._n else self.layout.location_names[r],
            grasped=grasped,
            action=None,
        )

    def encode(self, state: AbstractState) -> int:
        lay = self.layout
        locs = self._location_values(state.objects)
        if state.ee in lay.location_names:
            r = lay.location_names.index(state.ee)
        elif state.ee == self._start_area:
            r = self._n
        else:
            raise ValueError(f"naive abstraction has no robot position {state.ee!r}")
        return self._pack(locs, r, state.grasped)

    @staticmethod
    def reachable_size(scene: Scene) -> int:
        """Reachable nodes from the start (|L| > |O|): |L| P(|L|+1, |O|), +1 for a start area.

        The robot stands at any of the |L| locations with the objects in any
        arrangement with at most one in the gripper; the start node (robot at
        an intermediate area) is never re-entered.
        """
        start_is_location = scene.start_area in {loc.name for loc in scene.locations}
        return len(scene.locations) * arrangements(scene) + (0 if start_is_location else 1)

    def _pack(self, locs, r: int, grasped: str | None) -> int:
        return self._pack_common(locs, grasped) | r
