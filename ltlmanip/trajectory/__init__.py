"""Timed joint trajectories: smoothing, time-optimal parameterisation, dense sampling.

Numpy only, and one compiled banded solve: TOPP-RA is ltlmanip's own (``_reach``);
toppra, which it follows, is its reference in the tests (``tests/_toppra_reference.py``).
A lazy face (:mod:`ltlmanip._lazy`): the limits and the quintics a plan is replayed with
are imported with the package, the timing (smoothing and TOPP-RA) at its first use, so
``validate`` never imports it.
"""

from typing import TYPE_CHECKING

from ltlmanip._lazy import lazy_face
from ltlmanip.trajectory._limits import LIMIT_TOLERANCE, Limits
from ltlmanip.trajectory._quintic import (
    DENSE_STEP,
    RATE_SUBSAMPLES,
    Points,
    at_times,
    dense,
    dense_path,
    evaluate,
)

if TYPE_CHECKING:
    from ltlmanip.trajectory._timing import (
        Part,
        PieceMemo,
        TimedMotion,
        TopP,
        piece_timer,
        time_motion,
    )

__getattr__, __dir__ = lazy_face(
    __name__,
    {"_timing": ("Part", "PieceMemo", "TimedMotion", "TopP", "piece_timer", "time_motion")},
)

__all__ = [
    "DENSE_STEP",
    "LIMIT_TOLERANCE",
    "RATE_SUBSAMPLES",
    "Limits",
    "Part",
    "PieceMemo",
    "Points",
    "TimedMotion",
    "TopP",
    "at_times",
    "dense",
    "dense_path",
    "evaluate",
    "piece_timer",
    "time_motion",
]
