"""toppra as the reference of ltlmanip's own TOPP-RA (``ltlmanip/trajectory/_reach.py``).

Plans are timed by ``_reach.TimeOptimal``, numpy only; toppra (a test dependency, no
longer the package's) times the same rest-to-rest pieces through the same grid here,
and ``tests/test_trajectory_reach.py`` holds the two equal. :class:`ToppRA` builds the
joint velocity and acceleration constraints for one set of limits once, then times a
piece's blended (or spline) path: TOPP-RA, then a quintic spline in time through its
samples, at rest at both ends.
"""

from __future__ import annotations

import logging

import numpy as np
import toppra
import toppra.algorithm
import toppra.constraint
import toppra.interpolator
from scipy.interpolate import make_interp_spline

from ltlmanip.errors import TimingError
from ltlmanip.trajectory import Limits, Points
from ltlmanip.trajectory._blend import BlendedPath
from ltlmanip.trajectory._reach import grid
from ltlmanip.trajectory._spline import SplinePath

logging.getLogger("toppra").setLevel(logging.WARNING)


class _Path(toppra.interpolator.AbstractGeometricPath):
    """A :class:`BlendedPath` as toppra's geometric path."""

    def __init__(self, path: BlendedPath | SplinePath):
        self.path = path

    def __call__(self, path_positions, order: int = 0) -> np.ndarray:
        out = self.path(path_positions, order)
        return out[0] if np.ndim(path_positions) == 0 else out

    @property
    def dof(self) -> int:
        return int(self.path.waypoints.shape[1])

    @property
    def path_interval(self) -> np.ndarray:
        return np.array([0.0, self.path.length])

    @property
    def waypoints(self):
        return None


class ToppRA:
    """TOPP-RA under one set of limits (its constraint objects built once)."""

    def __init__(self, limits: Limits):
        self.limits = limits
        vel = np.asarray(limits.velocity)
        acc = np.asarray(limits.acceleration)
        self.constraints = [
            toppra.constraint.JointVelocityConstraint(np.stack([-vel, vel], axis=1)),
            toppra.constraint.JointAccelerationConstraint(
                np.stack([-acc, acc], axis=1),
                discretization_scheme=toppra.constraint.DiscretizationType.Interpolation,
            ),
        ]

    def __call__(self, path: BlendedPath | SplinePath, limits: Limits) -> tuple[Points, np.ndarray]:
        """Time one rest-to-rest piece along ``path``.

        Returns the points and the path parameter at each point. The path is at
        rest at both ends (zero path speed), so the joint acceleration is zero
        where the piece starts and stops, and so is the quintic's.
        """
        assert limits == self.limits
        return _topp(path, self.constraints)


def _topp(path: BlendedPath | SplinePath, constraints) -> tuple[Points, np.ndarray]:
    length = path.length
    algo = toppra.algorithm.TOPPRA(
        constraints,
        _Path(path),
        gridpoints=grid(path),
        solver_wrapper="seidel",
        parametrizer="ParametrizeConstAccel",
    )
    traj = algo.compute_trajectory(0.0, 0.0)
    if traj is None:
        raise TimingError(
            f"TOPP-RA found no parameterisation of a {len(path.waypoints)}-waypoint path "
            f"({length:.3f} rad long) under the velocity and acceleration limits"
        )
    t, s = np.asarray(traj._ts, dtype=float), np.asarray(traj._ss, dtype=float)
    keep = np.concatenate([[True], np.diff(t) > 1e-9])
    t, s = t[keep], s[keep]
    q = path(s)
    q[0], q[-1] = path.waypoints[0], path.waypoints[-1]
    zero = np.zeros(q.shape[1])
    ends = [(1, zero), (2, zero)]
    spline = make_interp_spline(t, q, k=5, bc_type=(ends, ends))
    return Points(t, q, spline(t, 1), spline(t, 2)), s
