"""The synergy loop between task planning (product search) and motion planning.

The world state and the motion backend's protocol it plans with live below it,
in :mod:`ltlmanip.world`. A lazy face (:mod:`ltlmanip._lazy`): the statistics record
a plan file keeps (:class:`IterationStats`) is imported with the package, the loops
(which import the searches) and their :class:`LoopStatus` at their first use.
"""

from typing import TYPE_CHECKING

from ltlmanip._lazy import lazy_face
from ltlmanip.synergy._stats import IterationStats

if TYPE_CHECKING:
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

__getattr__, __dir__ = lazy_face(
    __name__,
    {
        "_iterate": ("LoopStatus",),
        "_joint": ("JointLoop", "JointLoopResult", "RobotMotion", "SolvedStep", "StepScheduler"),
        "_loop": ("LoopConfig", "LoopResult", "SolvedAction", "SolvedSegment", "SynergyLoop"),
        "_segments": ("world_of",),
    },
)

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
