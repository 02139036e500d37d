"""Which contacts a plan allows, mirroring ``collision.Allowance`` and ``plan`` validation.

Robot links never touch anything but, during a grasp or a place of object
``o`` at ``l``, the gripper may touch ``o`` and the held ``o`` may touch the
obstacles that support it at ``l``. Contacts between resting objects and
their supports are physics, not plan: they are not watched.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ltlmanip.sim._model import GeomKind, SimModel
from ltlmanip.sim._report import Contact


@dataclass(frozen=True)
class Allowance:
    """What the current action allows."""

    obj: str | None = None
    """Object being grasped or placed: the gripper may touch it."""
    supports: frozenset[str] = frozenset()
    """Obstacles the held ``obj`` may touch (its supports at the grasp/place location)."""


class ContactLog:
    """Collects unplanned contacts step by step, one :class:`Contact` per pair and action."""

    def __init__(self, sim: SimModel):
        self.sim = sim
        self.robot = np.isin(sim.geom_kind, (GeomKind.ARM, GeomKind.GRIPPER))
        self.gripper = (sim.geom_kind == GeomKind.GRIPPER).tolist()
        role = {GeomKind.ARM: "link", GeomKind.GRIPPER: "link", GeomKind.OBSTACLE: "obstacle"}
        self.sides = [
            (role.get(GeomKind(k), "object"), label)
            for k, label in zip(sim.geom_kind.tolist(), sim.geom_label, strict=True)
        ]
        self.watch = self.robot.copy()
        self.held: str | None = None
        self.open: dict[tuple[int, str, str], list] = {}

    def hold(self, obj: str | None) -> None:
        """Watch the held object's geoms too (None: nothing is held)."""
        self.watch = self.robot.copy()
        if obj is not None:
            self.watch[list(self.sim.objects[obj].geoms)] = True
        self.held = obj

    def record(self, data, action: int, allow: Allowance, time: float) -> None:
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
            pair, allowed = self.classify(int(geoms[r, 0]), int(geoms[r, 1]), allow)
            if allowed:
                continue
            key = (action, *pair)
            entry = self.open.get(key)
            depth = max(0.0, -float(dist[r]))
            if entry is None:
                self.open[key] = [time, time, depth]
            else:
                entry[1], entry[2] = time, max(entry[2], depth)

    def side(self, g: int) -> tuple[str, str]:
        side = self.sides[g]
        return ("held", side[1]) if side == ("object", self.held) else side

    def classify(self, g1: int, g2: int, allow: Allowance) -> tuple[tuple[str, str], bool]:
        """``(robot side, other side)`` labels of a contact, and whether ``allow`` allows it."""
        a, b = self.side(g1), self.side(g2)
        if a[0] not in ("link", "held"):
            a, b, g1, g2 = b, a, g2, g1
        if b[0] == "link":
            a, b, g1, g2 = b, a, g2, g1
        allowed = (self.gripper[g1] and b == ("object", allow.obj)) or (
            a == ("held", allow.obj) and b[0] == "obstacle" and b[1] in allow.supports
        )
        return (f"{a[0]} {a[1]}", f"{b[0]} {b[1]}"), allowed

    def contacts(self) -> tuple[Contact, ...]:
        items = sorted(self.open.items(), key=lambda kv: (kv[1][0], kv[0]))
        return tuple(
            Contact(action=k[0], first=k[1], second=k[2], start=v[0], end=v[1], depth=v[2])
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
