"""Timed joint trajectories: smoothing, time-optimal parameterisation, dense sampling.

Numpy only: TOPP-RA is ltlmanip's own (``_reach``); toppra, which it follows, is its
reference in the tests (``tests/_toppra_reference.py``).
"""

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
from ltlmanip.trajectory._timing import (
    Part,
    PieceMemo,
    TimedMotion,
    TopP,
    piece_timer,
    time_motion,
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
