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

__all__ = [
    "Config",
    "MotionBackend",
    "MotionQuery",
    "MotionResult",
    "MotionStatus",
    "Preimage",
    "PreimageStatus",
    "WorldState",
]
