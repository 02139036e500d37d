"""The planned motion sampled on the simulation clock (numpy only).

A trajectory of positions and times (plan format 1) is followed as the
piecewise-linear path it describes, at constant velocity per piece. If its
points also carry velocities and accelerations (plan format 2), the reference
between two points is the quintic that matches both points' positions,
velocities and accelerations (what ROS's joint_trajectory_controller
executes); with velocities only, the cubic Hermite spline. Either way the
controller gets the planned velocity as feed-forward.
"""

from __future__ import annotations

import numpy as np

from ltlmanip.plan import Trajectory


def sample(traj: Trajectory, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Planned positions and velocities at times ``s`` (seconds from the trajectory's start).

    Returns ``(Q, V)``, each of shape (len(s), n_joints); times past the end hold the end.
    """
    P = np.asarray(traj.positions, dtype=float)
    t = np.asarray(traj.times, dtype=float)
    s = np.clip(np.asarray(s, dtype=float), t[0], t[-1])
    if len(P) == 1:
        return np.repeat(P, len(s), axis=0), np.zeros((len(s), P.shape[1]))
    i = np.clip(np.searchsorted(t, s, side="right") - 1, 0, len(t) - 2)
    h = t[i + 1] - t[i]
    moving = h > 0
    h = np.where(moving, h, 1.0)[:, None]
    u = np.where(moving, (s - t[i]) / h[:, 0], 1.0)[:, None]
    p0, d = P[i], P[i + 1] - P[i]
    velocities = getattr(traj, "velocities", ())
    accelerations = getattr(traj, "accelerations", ())
    if len(velocities) != len(P):
        return p0 + u * d, np.where(moving[:, None], d / h, 0.0)
    W = np.asarray(velocities, dtype=float)
    v0, v1 = W[i] * h, W[i + 1] * h
    a0 = a1 = np.zeros_like(v0)
    if len(accelerations) == len(P):
        A = np.asarray(accelerations, dtype=float)
        a0, a1 = A[i] * h * h, A[i + 1] * h * h
    # P(u) = p0 + c1 u + ... + c5 u^5 in normalised time u = (s - t_i) / h
    c1, c2 = v0, a0 / 2
    c3 = 10 * d - 6 * v0 - 4 * v1 - (3 * a0 - a1) / 2
    c4 = -15 * d + 8 * v0 + 7 * v1 + (3 * a0 - 2 * a1) / 2
    c5 = 6 * d - 3 * (v0 + v1) - (a0 - a1) / 2
    if len(accelerations) != len(P):  # cubic Hermite: no acceleration data
        c2, c3, c4, c5 = 3 * d - 2 * v0 - v1, -2 * d + v0 + v1, 0 * d, 0 * d
    Q = p0 + u * (c1 + u * (c2 + u * (c3 + u * (c4 + u * c5))))
    dQ = c1 + u * (2 * c2 + u * (3 * c3 + u * (4 * c4 + u * 5 * c5)))
    return Q, np.where(moving[:, None], dQ / h, 0.0)
