"""Which contacts a plan allows, mirroring ``collision.Allowance`` and ``plan`` validation.

Robot links never touch anything but, during a grasp or a place of object
``o`` at ``l``, the robot's gripper may touch ``o`` and the ``o`` it holds may
touch the obstacles that support it at ``l``. Contacts between resting objects
and their supports are physics, not plan: they are not watched. A contact
between two robots (their links, or what they hold) is never allowed.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ltlmanip.sim._model import GeomKind, SimModel
from ltlmanip.sim._report import Contact


@dataclass(frozen=True)
class Allowance:
    """What one robot's current action allows."""

    obj: str | None = None
    """Object being grasped or placed: the gripper may touch it."""
    supports: frozenset[str] = frozenset()
    """Obstacles the held ``obj`` may touch (its supports at the grasp/place location)."""


Acting = Mapping[int, tuple[int, Allowance]]
"""Robot index -> (1-based number of its action under way, what that action allows)."""


class ContactLog:
    """Collects unplanned contacts step by step, one :class:`Contact` per pair and action.

    A contact is logged under the action of the robot on its first side (the robot
    whose link or held object it is); if that robot has no action under way, the other
    robot's; else the ``default`` action :meth:`record` is given.
    """

    def __init__(self, sim: SimModel):
        self.sim = sim
        self.names = tuple(r.name for r in sim.robots)
        self.owner = sim.geom_robot.tolist()
        self.robot = sim.geom_robot >= 0
        self.gripper = (sim.geom_kind == GeomKind.GRIPPER).tolist()
        role = {GeomKind.ARM: "link", GeomKind.GRIPPER: "link", GeomKind.OBSTACLE: "obstacle"}
        self.sides = [
            (role.get(GeomKind(k), "object"), label)
            for k, label in zip(sim.geom_kind.tolist(), sim.geom_label, strict=True)
        ]
        self.watch = self.robot.copy()
        self.held: dict[str, int] = {}
        """Held object -> index of the robot holding it."""
        self.open: dict[tuple[int, str, str], list] = {}
        self.robots: dict[tuple[int, str, str], tuple[str, ...]] = {}

    def hold(self, obj: str, robot: int | None) -> None:
        """``robot`` (an index of ``sim.robots``) now holds ``obj``; None: it is let go.
        Held objects' geoms are watched too."""
        if robot is None:
            self.held.pop(obj, None)
        else:
            self.held[obj] = robot
        self.watch = self.robot.copy()
        for o in self.held:
            self.watch[list(self.sim.objects[o].geoms)] = True

    def record(self, data, acting: Acting, default: int, time: float) -> None:
        """Log this step's contacts (``data`` a ``mujoco.MjData`` after a step)."""
        n = data.ncon
        if n == 0:
            return
        geoms = data.contact.geom[:n]
        watched = self.watch[geoms]
        if not watched.any():  # most steps: only resting objects on their supports
            return
        dist = data.contact.dist[:n]
        for r in np.flatnonzero(watched.any(axis=1)).tolist():
            pair, robots, allowed = self.classify(int(geoms[r, 0]), int(geoms[r, 1]), acting)
            if allowed:
                continue
            doing = [acting[i][0] for i in robots if i in acting]
            key = (doing[0] if doing else default, *pair)
            entry = self.open.get(key)
            depth = max(0.0, -float(dist[r]))
            if entry is None:
                self.open[key] = [time, time, depth]
                self.robots[key] = tuple(self.names[i] for i in robots)
            else:
                entry[1], entry[2] = time, max(entry[2], depth)

    def side(self, g: int) -> tuple[str, str]:
        side = self.sides[g]
        return ("held", side[1]) if side[0] == "object" and side[1] in self.held else side

    def holder(self, g: int, side: tuple[str, str]) -> int | None:
        """Index of the robot a side belongs to (its link, or what it holds); None: the scene."""
        if side[0] == "held":
            return self.held[side[1]]
        return self.owner[g] if side[0] == "link" else None

    def classify(
        self, g1: int, g2: int, acting: Acting
    ) -> tuple[tuple[str, str], tuple[int, ...], bool]:
        """``(robot side, other side)`` labels of a contact, the robots in it (one, or two for
        a contact between robots) and whether the actions under way allow it."""
        a, b = self.side(g1), self.side(g2)
        ra, rb = self.holder(g1, a), self.holder(g2, b)
        if ra is None or (rb is not None and (rb, b[0] == "held") < (ra, a[0] == "held")):
            a, b, g1, g2, ra, rb = b, a, g2, g1, rb, ra
        assert ra is not None  # one side is watched: a robot link or a held object
        allow = acting[ra][1] if ra in acting else Allowance()
        allowed = rb is None and (
            (self.gripper[g1] and a[0] == "link" and b == ("object", allow.obj))
            or (a == ("held", allow.obj) and b[0] == "obstacle" and b[1] in allow.supports)
        )
        robots = (ra,) if rb is None or rb == ra else (ra, rb)
        return (f"{a[0]} {a[1]}", f"{b[0]} {b[1]}"), robots, allowed

    def contacts(self) -> tuple[Contact, ...]:
        items = sorted(self.open.items(), key=lambda kv: (kv[1][0], kv[0]))
        return tuple(
            Contact(
                action=k[0],
                first=k[1],
                second=k[2],
                start=v[0],
                end=v[1],
                depth=v[2],
                robots=self.robots[k],
            )
            for k, v in items
        )


def supports(mj, sim: SimModel, obj: str, pose, gap: float) -> frozenset[str]:
    """Obstacles within ``gap`` of ``obj`` resting at ``pose`` (a ``geometry.Pose``)."""
    model = sim.model
    data = mj.MjData(model)
    o = sim.objects[obj]
    data.qpos[o.qpos : o.qpos + 3] = pose.xyz
    data.qpos[o.qpos + 3 : o.qpos + 7] = pose.quat
    mj.mj_kinematics(model, data)
    found = set()
    for name, geoms in sim.obstacle_geoms.items():
        for g in geoms:
            if any(mj.mj_geomDistance(model, data, h, g, 2 * gap, None) <= gap for h in o.geoms):
                found.add(name)
    return frozenset(found)
