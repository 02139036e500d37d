"""The synergy loop between task planning (product search) and motion planning.

The world state and the motion backend's protocol it plans with live below it,
in :mod:`ltlmanip.world`.
"""

from ltlmanip.synergy._iterate import LoopStatus
from ltlmanip.synergy._joint import (
    JointLoop,
    JointLoopResult,
    RobotMotion,
    SolvedStep,
    StepScheduler,
)
from ltlmanip.synergy._loop import (
    LoopConfig,
    LoopResult,
    SolvedAction,
    SolvedSegment,
    SynergyLoop,
)
from ltlmanip.synergy._segments import world_of
from ltlmanip.synergy._stats import IterationStats

__all__ = [
    "IterationStats",
    "JointLoop",
    "JointLoopResult",
    "LoopConfig",
    "LoopResult",
    "LoopStatus",
    "RobotMotion",
    "SolvedAction",
    "SolvedSegment",
    "SolvedStep",
    "StepScheduler",
    "SynergyLoop",
    "world_of",
]
