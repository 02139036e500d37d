"""Time-parameterising joint paths with per-joint velocity limits."""

from __future__ import annotations

import itertools
from collections.abc import Sequence

from ltlmanip.synergy._protocols import Config

VELOCITY_SCALE = 0.5
"""Fraction of the URDF velocity limits used when timing trajectories."""


def time_path(path: Sequence[Config], velocity_limits: Sequence[float]) -> tuple[float, ...]:
    """Waypoint times (s) so that no joint exceeds ``VELOCITY_SCALE`` of its limit.

    Each straight segment takes the time its slowest joint needs at constant speed.
    """
    times = [0.0]
    for a, b in itertools.pairwise(path):
        dt = max(
            (
                abs(y - x) / (VELOCITY_SCALE * v)
                for x, y, v in zip(a, b, velocity_limits, strict=True)
            ),
            default=0.0,
        )
        times.append(times[-1] + dt)
    return tuple(times)
