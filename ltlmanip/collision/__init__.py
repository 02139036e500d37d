"""Collision checking with python-fcl (the only package that imports it)."""

from ltlmanip.collision._checker import DENSE_RESOLUTION, StateChecker, interpolate
from ltlmanip.collision._clearance import gripper_clearance, support_clearance
from ltlmanip.collision._fast import SphereChecker
from ltlmanip.collision._pair import RobotPairChecker
from ltlmanip.collision._parts import Body, RobotPart
from ltlmanip.collision._self import checked_pairs
from ltlmanip.collision._world import Allowance, CollisionWorld, Held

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
