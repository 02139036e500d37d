"""The planned motion sampled on the simulation's clock (numpy only).

A trajectory of positions and times is followed as the piecewise-linear
path it describes (constant velocity per piece). If its points also carry
velocities (plan format 2), the reference is the cubic Hermite spline
through positions and velocities, so the controller gets their feed-forward.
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
    h = np.where(moving, h, 1.0)
    u = np.where(moving, (s - t[i]) / h, 1.0)[:, None]
    p0, p1 = P[i], P[i + 1]
    velocities = getattr(traj, "velocities", None)
    if not velocities:
        V = np.where(moving[:, None], (p1 - p0) / h[:, None], 0.0)
        return p0 + u * (p1 - p0), V
    W = np.asarray(velocities, dtype=float)
    m0, m1 = W[i] * h[:, None], W[i + 1] * h[:, None]
    u2, u3 = u * u, u * u * u
    Q = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1
    Q += (u3 - u2) * m1
    dQ = (6 * u2 - 6 * u) * p0 + (3 * u2 - 4 * u + 1) * m0 + (6 * u - 6 * u2) * p1
    dQ += (3 * u2 - 2 * u) * m1
    return Q, np.where(moving[:, None], dQ / h[:, None], 0.0)
