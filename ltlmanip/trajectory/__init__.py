"""Timed joint trajectories: smoothing, time-optimal parameterisation, dense sampling.

The core of this package is numpy only; TOPP-RA (toppra) is imported by
``_toppra`` alone, when a motion is first timed.
"""

from ltlmanip.trajectory._limits import LIMIT_TOLERANCE, Limits
from ltlmanip.trajectory._quintic import (
    DENSE_STEP,
    RATE_SUBSAMPLES,
    Points,
    at_times,
    dense,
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
    "evaluate",
    "piece_timer",
    "time_motion",
]
