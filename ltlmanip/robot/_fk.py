"""Forward kinematics and Jacobians over a :class:`RobotModel`, by the compiled kernels.

Scalar and batched calls run the same kernel, so a batch equals its rows
computed one at a time. numba is imported at the first call, not with the
package (loading a URDF or resolving a mesh does not need it).
"""

from __future__ import annotations

import types

import numpy as np

from ltlmanip.robot._model import RobotModel

_loaded: types.ModuleType | None = None


def kernels() -> types.ModuleType:
    """:mod:`ltlmanip.robot._kernels`, imported (with numba) on first use."""
    global _loaded
    if _loaded is None:
        from ltlmanip.robot import _kernels

        _loaded = _kernels
    return _loaded


def _config(model: RobotModel, q) -> np.ndarray:
    q = np.ascontiguousarray(q, dtype=np.float64)
    if q.shape != (len(model.lower),):
        raise ValueError(f"expected {model.n_joints} joint values, got shape {q.shape}")
    return q


def _batch(model: RobotModel, Q) -> np.ndarray:
    Q = np.ascontiguousarray(np.atleast_2d(np.asarray(Q, dtype=np.float64)))
    if Q.ndim != 2 or Q.shape[1] != model.n_joints:
        raise ValueError(f"expected a batch of {model.n_joints} joint values, got {Q.shape}")
    return Q


def frames(model: RobotModel, q) -> np.ndarray:
    """``T_world_frame`` of every moving frame for one configuration. Shape: (n_frames, 4, 4)."""
    kin = model.kin
    T = np.empty((kin[0].shape[0], 4, 4))
    kernels().fk_into(_config(model, q), *kin, T)
    return T


def frames_batch(model: RobotModel, Q) -> np.ndarray:
    """``T_world_frame`` for a batch of configurations. Shape: (batch, n_frames, 4, 4)."""
    return kernels().fk_batch(_batch(model, Q), *model.kin)


def link_pose(model: RobotModel, q, link: str | None = None) -> np.ndarray:
    """``T_world_link`` for one configuration (default: the end effector). Shape: (4, 4)."""
    return kernels().link_poses(_config(model, q)[None], *model.kin, *model.link_target(link))[0]


def link_poses_batch(model: RobotModel, Q, link: str | None = None) -> np.ndarray:
    """``T_world_link`` for a batch. Shape: (batch, 4, 4)."""
    return kernels().link_poses(_batch(model, Q), *model.kin, *model.link_target(link))


def jacobian(model: RobotModel, q, link: str | None = None) -> np.ndarray:
    """Geometric Jacobian of ``link`` (default: the end effector) in the world frame.

    Rows 0-2: velocity of the link origin; rows 3-5: angular velocity.
    Shape: (6, n_joints).
    """
    return kernels().jacobians(_config(model, q)[None], *model.kin, *model.link_target(link))[0]


def jacobians_batch(model: RobotModel, Q, link: str | None = None) -> np.ndarray:
    """:func:`jacobian` for a batch. Shape: (batch, 6, n_joints)."""
    return kernels().jacobians(_batch(model, Q), *model.kin, *model.link_target(link))


def all_link_poses(model: RobotModel, q) -> dict[str, np.ndarray]:
    """``T_world_link`` of every link for one configuration."""
    F = frames(model, q)
    return {name: F[f] @ T for name, (f, T) in model.link_frame.items()}
