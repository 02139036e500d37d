"""Vectorised forward kinematics over a :class:`RobotModel` (numpy only)."""

from __future__ import annotations

import math

import numpy as np

from ltlmanip.robot._model import RobotModel


def _joint_transforms(model: RobotModel, Q: np.ndarray) -> np.ndarray:
    """Per-frame joint transforms ``T_parent_frame`` for a batch. Shape: (batch, n_frames, 4, 4)."""
    v = model.multiplier * Q[:, model.qindex] + model.offset
    f1 = np.where(model.prismatic, v, np.sin(v))
    f2 = np.where(model.prismatic, 0.0, 1.0 - np.cos(v))
    A = model.A
    return A[:, 0] + f1[:, :, None, None] * A[:, 1] + f2[:, :, None, None] * A[:, 2]


def frames(model: RobotModel, q) -> np.ndarray:
    """``T_world_frame`` of every moving frame for one configuration. Shape: (n_frames, 4, 4)."""
    q = np.asarray(q, dtype=float)
    coef = np.ones((len(model.A), 1, 3))
    for k, (i, m, o, p) in enumerate(model.fk_table, start=1):
        v = m * q[i] + o
        if p:
            coef[k, 0, 1], coef[k, 0, 2] = v, 0.0
        else:
            coef[k, 0, 1], coef[k, 0, 2] = math.sin(v), 1.0 - math.cos(v)
    T = (coef @ model.A.reshape(-1, 3, 16)).reshape(-1, 4, 4)
    T[0] = model.T_world_base
    dot = np.dot
    for k, pk in enumerate(model.parent[1:].tolist(), start=1):
        T[k] = dot(T[pk], T[k])
    return T


def frames_batch(model: RobotModel, Q) -> np.ndarray:
    """``T_world_frame`` for a batch of configurations. Shape: (batch, n_frames, 4, 4)."""
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    T = _joint_transforms(model, Q)
    T[:, 0] = model.T_world_base
    for k in range(1, T.shape[1]):
        T[:, k] = T[:, model.parent[k]] @ T[:, k]
    return T


def link_pose(model: RobotModel, q, link: str | None = None) -> np.ndarray:
    """``T_world_link`` for one configuration (default: the end effector). Shape: (4, 4)."""
    frame, T_frame_link = model.link_frame[link or model.ee_link]
    return frames(model, np.asarray(q, dtype=float))[frame] @ T_frame_link


def link_poses_batch(model: RobotModel, Q, link: str | None = None) -> np.ndarray:
    """``T_world_link`` for a batch. Shape: (batch, 4, 4)."""
    frame, T_frame_link = model.link_frame[link or model.ee_link]
    return frames_batch(model, Q)[:, frame] @ T_frame_link


def all_link_poses(model: RobotModel, q) -> dict[str, np.ndarray]:
    """``T_world_link`` of every link for one configuration."""
    F = frames(model, np.asarray(q, dtype=float))
    return {name: F[f] @ T for name, (f, T) in model.link_frame.items()}
