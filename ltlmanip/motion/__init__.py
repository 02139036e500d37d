"""Motion planning with OMPL (the only package that imports it) behind :class:`MotionBackend`."""

from ltlmanip.motion._backend import OmplBackend, build_backend
from ltlmanip.motion._planner import PLANNERS, OmplQuery, SolveOutcome, seed_ompl
from ltlmanip.motion._preimage import compute_preimage

__all__ = [
    "PLANNERS",
    "OmplBackend",
    "OmplQuery",
    "SolveOutcome",
    "build_backend",
    "compute_preimage",
    "seed_ompl",
]
