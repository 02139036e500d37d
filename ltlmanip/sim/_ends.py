"""Where each object ends against where the plan's last world state puts it, and the
robots as the replay drives them."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ltlmanip.robot import RobotModel, link_poses_batch
from ltlmanip.scene import Scene
from ltlmanip.sim._model import SimModel, SimRobot
from ltlmanip.sim._report import ObjectEnd
from ltlmanip.world import World


class Arm:
    """One robot during the replay: where it was last sent, and what it holds."""

    def __init__(self, index: int, sim: SimRobot, fk: RobotModel, q: np.ndarray):
        self.index, self.sim, self.fk = index, sim, fk
        self.name = sim.name
        self.q = q
        """Configuration it was last commanded to. Shape: (n_joints,)."""
        self.held: str | None = None
        """The object welded to its end effector (a missed grasp welds nothing)."""
        self.held_grasp: np.ndarray | None = None  # T_object_gripper of ``held``

    def ee_end(self) -> np.ndarray:
        """Planned end-effector pose at :attr:`q`. Shape: (4, 4)."""
        return link_poses_batch(self.fk, self.q[None], compiled=False)[0]


def object_ends(
    scene: Scene, sim: SimModel, data, world: World, arms: Mapping[str, Arm]
) -> tuple[ObjectEnd, ...]:
    """Every object's simulated end (``data`` a ``mujoco.MjData``) against its planned one:
    its location's pose in ``world``, or, held, the grasp pose on its robot's planned
    gripper."""
    out = []
    first = next(iter(arms.values()))
    geoms = [g for gs in sim.obstacle_geoms.values() for g in gs]
    floor = min((data.geom_xpos[g, 2] - sim.model.geom_rbound[g] for g in geoms), default=0.0)
    resting = world.resting
    for obj in scene.objects:
        holding = world.holder(obj.name)
        welded = next((a for a in arms.values() if a.held == obj.name), None)
        if welded is not None and welded.held_grasp is not None:
            planned, loc = welded.ee_end() @ np.linalg.inv(welded.held_grasp), None
        elif holding is not None or obj.name not in resting:
            arm = arms[holding.robot] if holding else first
            T_object_gripper = obj.grasp_named(holding.grasp if holding else None).pose
            planned, loc = arm.ee_end() @ np.linalg.inv(T_object_gripper.matrix()), None
        else:
            loc = resting[obj.name]
            planned = scene.location(loc).pose.matrix()
        body = sim.objects[obj.name].body
        pos = data.xpos[body].copy()
        z = data.xmat[body].reshape(3, 3)[:, 2]
        tilt = math.acos(max(-1.0, min(1.0, float(z @ planned[:3, 2]))))
        out.append(
            ObjectEnd(
                name=obj.name,
                location=loc,
                planned=_xyz(planned[:3, 3]),
                simulated=_xyz(pos),
                error=float(np.linalg.norm(pos - planned[:3, 3])),
                tilt=tilt,
                fell=bool(pos[2] < floor),
            )
        )
    return tuple(out)


def _xyz(v) -> tuple[float, float, float]:
    return float(v[0]), float(v[1]), float(v[2])
