"""A C² spline through waypoints: the geometric path of a part that is re-checked in full.

A grasp's approach is a Cartesian line whose IK waypoints bend smoothly in
joint space; a spline through them (parameter: cumulative joint-space
length, zero path speed at both ends) follows that bend, where blending each
short edge's corner would make the timing chatter. Nothing of it is on the
validated polyline, so every sample of it is checked.
"""

from __future__ import annotations

import numpy as np


class SplinePath:
    """Clamped cubic spline through ``waypoints`` (shape (m >= 2, n_joints))."""

    def __init__(self, waypoints: np.ndarray):
        # scipy.interpolate is slow to import (docs/benchmarks.md): paid by the first spline,
        # not by every command that imports the trajectory package (plan
        # --task-only, check, dfa never build one).
        from scipy.interpolate import CubicSpline

        self.waypoints = np.asarray(waypoints, dtype=float)
        steps = np.linalg.norm(np.diff(self.waypoints, axis=0), axis=1)
        self.knots = np.concatenate([[0.0], np.cumsum(steps)])
        self.spline = CubicSpline(self.knots, self.waypoints, bc_type="clamped")
        self.elements = ()
        """No straight stretches on the validated polyline."""

    @property
    def length(self) -> float:
        return float(self.knots[-1])

    def __call__(self, s, order: int = 0) -> np.ndarray:
        s = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, self.length)
        return self.spline(s, order)

    def stops(self) -> list[int]:
        return []

    def corner_near(self, s: float) -> int | None:
        """The interior waypoint nearest to path parameter ``s`` (None for a straight piece)."""
        if len(self.waypoints) <= 2:
            return None
        return int(np.clip(np.argmin(np.abs(self.knots - s)), 1, len(self.waypoints) - 2))
