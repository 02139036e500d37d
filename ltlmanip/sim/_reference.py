"""The planned motion sampled on the simulation clock (numpy only).

A trajectory of positions and times (plan format 1) is followed as the
piecewise-linear path it describes, at constant velocity per piece. A timed
trajectory (plan format 2: every point carries velocities and accelerations)
is followed as :func:`ltlmanip.trajectory.evaluate` defines it, the quintic
between consecutive points that ``ltlmanip plan`` timed and validated (what
ROS's joint_trajectory_controller executes): one implementation of what a
controller executes. Either way the controller gets the planned velocity as
feed-forward.
"""

from __future__ import annotations

import numpy as np

from ltlmanip.plan import Trajectory
from ltlmanip.trajectory import Points, evaluate


def sample(traj: Trajectory, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Planned positions and velocities at times ``s`` (seconds from the trajectory's start).

    Returns ``(Q, V)``, each of shape (len(s), n_joints); times past the end hold the end.
    """
    P = np.asarray(traj.positions, dtype=float)
    t = np.asarray(traj.times, dtype=float)
    s = np.clip(np.asarray(s, dtype=float), t[0], t[-1])
    if traj.timed:  # a repeated time (refused by validate) is one point: the later one
        keep = np.append(np.diff(t) > 0, True)
        p = Points.of(
            t[keep],
            P[keep],
            np.asarray(traj.velocities)[keep],
            np.asarray(traj.accelerations)[keep],
        )
        if len(p) == 1:
            return np.repeat(p.q, len(s), axis=0), np.zeros((len(s), p.q.shape[1]))
        i = np.clip(np.searchsorted(p.t, s, side="right") - 1, 0, len(p) - 2)
        at = evaluate(p, i, (s - p.t[i]) / (p.t[i + 1] - p.t[i]))
        return at.q, at.v
    if len(P) == 1:
        return np.repeat(P, len(s), axis=0), np.zeros((len(s), P.shape[1]))
    i = np.clip(np.searchsorted(t, s, side="right") - 1, 0, len(t) - 2)
    h = t[i + 1] - t[i]
    moving = h > 0
    h = np.where(moving, h, 1.0)[:, None]
    u = np.where(moving, (s - t[i]) / h[:, 0], 1.0)[:, None]
    d = P[i + 1] - P[i]
    return P[i] + u * d, np.where(moving[:, None], d / h, 0.0)
