"""Joint limits a timed trajectory must respect."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

LIMIT_TOLERANCE = 1e-6
"""Relative slack of the velocity/acceleration checks (floating-point noise, not margin)."""


@dataclass(frozen=True)
class Limits:
    """Per-joint bounds, already scaled (``velocity_scale``, ``acceleration_scale``)."""

    velocity: tuple[float, ...]
    """Max |joint velocity| (rad/s or m/s). Shape: (n_joints,)."""
    acceleration: tuple[float, ...]
    """Max |joint acceleration| (rad/s² or m/s²). Shape: (n_joints,)."""
    lower: tuple[float, ...]
    """Lower position limits (rad or m). Shape: (n_joints,)."""
    upper: tuple[float, ...]
    """Upper position limits (rad or m). Shape: (n_joints,)."""

    def __post_init__(self) -> None:
        n = len(self.velocity)
        assert len(self.acceleration) == len(self.lower) == len(self.upper) == n
        assert all(v > 0 for v in self.velocity) and all(a > 0 for a in self.acceleration)

    @classmethod
    def scaled(
        cls,
        velocity: Sequence[float],
        acceleration: Sequence[float],
        joint_limits: Sequence[tuple[float, float]],
        *,
        velocity_scale: float,
        acceleration_scale: float,
    ) -> Limits:
        """Hardware limits times the scene's scales."""
        return cls(
            tuple(float(v) * velocity_scale for v in velocity),
            tuple(float(a) * acceleration_scale for a in acceleration),
            tuple(float(lo) for lo, _ in joint_limits),
            tuple(float(hi) for _, hi in joint_limits),
        )

    def ratios(self, V: np.ndarray, A: np.ndarray) -> tuple[float, float]:
        """Max of |v| / velocity and of |a| / acceleration over samples of shape (n, n_joints)."""
        rv = float(np.max(np.abs(V) / np.asarray(self.velocity), initial=0.0))
        ra = float(np.max(np.abs(A) / np.asarray(self.acceleration), initial=0.0))
        return rv, ra
