"""The world state and the motion backend's protocol, below every package that shares them.

The synergy loop plans in a :class:`WorldState`, the validator and the physics
replay step a :class:`World` through a plan's actions, and ``collision/`` and
``motion/`` implement the :class:`MotionBackend` both the loop and the
validator call. None of them imports the other for these.
"""

from ltlmanip.world._backend import (
    MotionBackend,
    MotionQuery,
    MotionResult,
    MotionStatus,
    MultiRobotBackend,
    Preimage,
    PreimageStatus,
    RobotContact,
)
from ltlmanip.world._state import (
    SOLE_ROBOT,
    Config,
    Holding,
    Labels,
    Parked,
    World,
    WorldState,
)

__all__ = [
    "SOLE_ROBOT",
    "Config",
    "Holding",
    "Labels",
    "MotionBackend",
    "MotionQuery",
    "MotionResult",
    "MotionStatus",
    "MultiRobotBackend",
    "Parked",
    "Preimage",
    "PreimageStatus",
    "RobotContact",
    "World",
    "WorldState",
]
