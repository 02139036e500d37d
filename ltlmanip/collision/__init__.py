"""Collision checking with python-fcl (the only package that imports it).

A lazy face (:mod:`ltlmanip._lazy`): FCL's world and checker, which ``validate`` judges
with, are imported with the package; the planner's sphere broad phase, the two-robot
checker and the self-collision pair list at their first use.
"""

from typing import TYPE_CHECKING

from ltlmanip._lazy import lazy_face
from ltlmanip.collision._checker import DENSE_RESOLUTION, StateChecker, interpolate
from ltlmanip.collision._clearance import gripper_clearance, support_clearance
from ltlmanip.collision._parts import Body, RobotPart
from ltlmanip.collision._world import Allowance, CollisionWorld, Held

if TYPE_CHECKING:
    from ltlmanip.collision._fast import SphereChecker
    from ltlmanip.collision._pair import RobotPairChecker
    from ltlmanip.collision._self import checked_pairs

__getattr__, __dir__ = lazy_face(
    __name__,
    {
        "_fast": ("SphereChecker",),
        "_pair": ("RobotPairChecker",),
        "_self": ("checked_pairs",),
    },
)

__all__ = [
    "DENSE_RESOLUTION",
    "Allowance",
    "Body",
    "CollisionWorld",
    "Held",
    "RobotPairChecker",
    "RobotPart",
    "SphereChecker",
    "StateChecker",
    "checked_pairs",
    "gripper_clearance",
    "interpolate",
    "support_clearance",
]
