"""Motion planning with OMPL (the only package that imports it) behind :class:`MotionBackend`.

A lazy face (:mod:`ltlmanip._lazy`): the backend is imported with the package, the OMPL
adapter (:mod:`~ltlmanip.motion._planner`) at its first use, so a backend that only
checks (the validator's) never imports OMPL.
"""

from typing import TYPE_CHECKING

from ltlmanip._lazy import lazy_face
from ltlmanip.motion._backend import OmplBackend, build_backend
from ltlmanip.motion._names import PLANNER_NAMES
from ltlmanip.motion._preimage import compute_preimage

if TYPE_CHECKING:
    from ltlmanip.motion._planner import PLANNERS, OmplQuery, SolveOutcome, seed_ompl

__getattr__, __dir__ = lazy_face(
    __name__, {"_planner": ("PLANNERS", "OmplQuery", "SolveOutcome", "seed_ompl")}
)

__all__ = [
    "PLANNERS",
    "PLANNER_NAMES",
    "OmplBackend",
    "OmplQuery",
    "SolveOutcome",
    "build_backend",
    "compute_preimage",
    "seed_ompl",
]
