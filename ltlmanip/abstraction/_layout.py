"""What both abstractions precompute from a scene: indices, bit fields, letter masks.

A node is one int. Every abstraction packs the location of each object into
``obj_bits``-wide fields and keeps the node's letter in the high bits above
``letter_shift``, so the product search reads a letter with one shift. The
letter of a node is the OR of one precomputed mask per object, because a
proposition ``obj@label`` depends on one object only: picking an object up
clears its mask, placing it sets the mask of its new location.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import perm

from ltlmanip.errors import UnknownNameError
from ltlmanip.scene import Scene


def bits_for(count: int) -> int:
    """Bits needed to store values 0..count-1 (at least 1)."""
    return max(1, (count - 1).bit_length())


@dataclass(frozen=True)
class Layout:
    """Indices of a scene's objects, locations and graph nodes, and letter masks."""

    object_names: tuple[str, ...]
    location_names: tuple[str, ...]
    """Locations of interest: indices 0..n-1."""
    node_names: tuple[str, ...]
    """Location-graph nodes: the locations (0..n-1), then the intermediate areas."""
    neighbours: tuple[tuple[int, ...], ...]
    """Adjacency over ``node_names``, sorted."""
    masks: tuple[tuple[int, ...], ...]
    """``masks[i][loc]``: letter bits that hold when object i rests at location ``loc``."""
    initial: tuple[int, ...]
    """Initial location index of each object."""
    start_node: int
    """Index in ``node_names`` of the robot's start area."""

    @property
    def gripper(self) -> int:
        """The location value of an object that is held (one past the last location)."""
        return len(self.location_names)

    @property
    def obj_bits(self) -> int:
        return bits_for(len(self.location_names) + 1)

    @property
    def none(self) -> int:
        """The grasped-field value for 'nothing grasped'."""
        return len(self.object_names)


def build_layout(scene: Scene, propositions: tuple[str, ...]) -> Layout:
    """Index a scene; each proposition must be ``obj@label`` over its names."""
    objects = tuple(o.name for o in scene.objects)
    locations = tuple(loc.name for loc in scene.locations)
    nodes = locations + tuple(scene.graph.areas)
    index = {name: i for i, name in enumerate(nodes)}
    adjacency: list[set[int]] = [set() for _ in nodes]
    for a, b in scene.graph.edges:
        adjacency[index[a]].add(index[b])
        adjacency[index[b]].add(index[a])
    masks = [[0] * len(locations) for _ in objects]
    for bit, prop in enumerate(propositions):
        obj, _, label = prop.partition("@")
        if obj not in objects:
            raise UnknownNameError("object", obj, objects, where=f"proposition {prop!r}")
        if label not in scene.labels:
            raise UnknownNameError("label", label, scene.labels, where=f"proposition {prop!r}")
        i = objects.index(obj)
        for j, loc in enumerate(scene.locations):
            if label in loc.labels:
                masks[i][j] |= 1 << bit
    return Layout(
        object_names=objects,
        location_names=locations,
        node_names=nodes,
        neighbours=tuple(tuple(sorted(s)) for s in adjacency),
        masks=tuple(tuple(row) for row in masks),
        initial=tuple(locations.index(o.initial) for o in scene.objects),
        start_node=index[scene.start_area],
    )


def arrangements(scene: Scene) -> int:
    """Ways to place the objects with at most one in the gripper: P(|L|+1, |O|)."""
    return perm(len(scene.locations) + 1, len(scene.objects))
