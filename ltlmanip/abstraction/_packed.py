"""Bit fields shared by both abstractions: grasped object, object locations, letter.

A node is an int; below ``_g_shift`` each abstraction keeps its own fields
(robot position, action). Then come the grasped object (``m`` = nothing),
each object's location index (``n`` = in the gripper) and, in the top bits,
the node's letter, kept up to date by every pick and drop so that
``letter(node)`` is a single shift.
"""

from __future__ import annotations

from ltlmanip.abstraction._layout import Layout, bits_for, build_layout
from ltlmanip.abstraction._protocol import GRIPPER
from ltlmanip.scene import SOLE_ROBOT, Scene


class PackedNodes:
    """Packing of the fields common to both abstractions (subclasses set ``low_bits``)."""

    layout: Layout

    def __init__(self, scene: Scene, propositions: tuple[str, ...]):
        self.scene = scene
        self.propositions = tuple(propositions)
        self.layout = build_layout(scene, self.propositions)
        self.object_names = self.layout.object_names
        self.robot_names: tuple[str, ...] = (scene.robot.name if scene.robot else SOLE_ROBOT,)
        """The one robot (pair ids carry robot index 0)."""

    def _init_packing(self, low_bits: int) -> None:
        layout = self.layout
        n, m = len(layout.location_names), len(layout.object_names)
        self._n, self._m = n, m
        self._g_shift = low_bits
        self._g_mask = (1 << bits_for(m + 1)) - 1
        self._o_shift = low_bits + bits_for(m + 1)
        self._o_bits = layout.obj_bits
        self._o_mask = (1 << self._o_bits) - 1
        self.letter_shift = self._o_shift + m * self._o_bits
        """Bits below the letter; ``letter(node) == node >> letter_shift``."""

    def letter(self, node: int) -> int:
        return node >> self.letter_shift

    def _decode_objects(self, node: int) -> tuple[tuple[str, ...], str | None]:
        """Each object's location name (or ``GRIPPER``), and the grasped object's name."""
        lay = self.layout
        locs = []
        for i in range(self._m):
            v = (node >> (self._o_shift + i * self._o_bits)) & self._o_mask
            locs.append(GRIPPER if v == self._n else lay.location_names[v])
        g = (node >> self._g_shift) & self._g_mask
        return tuple(locs), None if g == self._m else lay.object_names[g]

    def _location_values(self, objects: tuple[str, ...]) -> list[int]:
        """Location field values of object locations given by name (or ``GRIPPER``)."""
        names = self.layout.location_names
        return [self._n if s == GRIPPER else names.index(s) for s in objects]

    def _pack_common(self, locs, grasped: str | None) -> int:
        """Grasped, object and letter fields of a node (low fields left 0)."""
        lay = self.layout
        g = self._m if grasped is None else lay.object_names.index(grasped)
        node = g << self._g_shift
        letter = 0
        for i, v in enumerate(locs):
            node |= v << (self._o_shift + i * self._o_bits)
            if v != self._n:
                letter |= lay.masks[i][v]
        return node | (letter << self.letter_shift)

    def pair_of(self, u: int, v: int) -> int:
        """``obj * n_locations + loc`` of the grasp or place u -> v (object index, location
        index), or -1 when the transition neither grasps nor places."""
        gu = (u >> self._g_shift) & self._g_mask
        gv = (v >> self._g_shift) & self._g_mask
        if gu == gv:
            return -1
        i, node = (gv, u) if gu == self._m else (gu, v)  # grasp: where i was; place: where it is
        loc = (node >> (self._o_shift + i * self._o_bits)) & self._o_mask
        return i * self._n + loc

    def pairs_of(self, u: int, v: int) -> tuple[int, ...]:
        """``(pair_of(u, v),)``, or ``()`` when u -> v neither grasps nor places."""
        pair = self.pair_of(u, v)
        return () if pair < 0 else (pair,)

    def _object_at(self, node: int, loc: int) -> int:
        """Index of the object resting at ``loc``, or -1."""
        shift, bits, mask = self._o_shift, self._o_bits, self._o_mask
        for i in range(self._m):
            if (node >> (shift + i * bits)) & mask == loc:
                return i
        return -1

    def _pick(self, node: int, i: int, loc: int) -> int:
        """Object i from ``loc`` into the gripper: grasped = i, letter loses its mask."""
        shift = self._o_shift + i * self._o_bits
        node += (self._n - loc) << shift
        node += (i - self._m) << self._g_shift
        return node - (self.layout.masks[i][loc] << self.letter_shift)

    def _drop(self, node: int, i: int, loc: int) -> int:
        """Object i from the gripper to ``loc``: grasped = none, letter gains its mask."""
        shift = self._o_shift + i * self._o_bits
        node -= (self._n - loc) << shift
        node += (self._m - i) << self._g_shift
        return node + (self.layout.masks[i][loc] << self.letter_shift)
