"""The synergy loop between task planning (product search) and motion planning."""

from ltlmanip.synergy._protocols import (
    Config,
    MotionBackend,
    MotionQuery,
    MotionResult,
    MotionStatus,
    Preimage,
    PreimageStatus,
    WorldState,
)

# isort: split
# After the protocols: plan (imported by the loop) imports them back from this face.
from ltlmanip.synergy._loop import LoopConfig, LoopResult, LoopStatus, SolvedSegment, SynergyLoop
from ltlmanip.synergy._segments import world_of

__all__ = [
    "Config",
    "LoopConfig",
    "LoopResult",
    "LoopStatus",
    "MotionBackend",
    "MotionQuery",
    "MotionResult",
    "MotionStatus",
    "Preimage",
    "PreimageStatus",
    "SolvedSegment",
    "SynergyLoop",
    "WorldState",
    "world_of",
]
