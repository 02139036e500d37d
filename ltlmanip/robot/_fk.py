"""Forward kinematics and Jacobians over a :class:`RobotModel`.

Two engines compute the same numbers, bit for bit (``tests/test_robot_fk.py`` holds
them equal). The compiled kernels of :mod:`ltlmanip.robot._kernels` are the default:
numba, imported at their first call, which costs a process a noticeable start-up
(docs/benchmarks.md). ``compiled=False`` runs numpy instead, every product in the
kernel's order (numpy's float64 ``sin`` and ``cos`` call the C library's, as the kernels
do): no start-up, slower per call, for a process that only checks a few batches
(``validate``, the physics replay). Jacobians are compiled only. Scalar and batched
calls run the same code, so a batch equals its rows computed one at a time.
"""

from __future__ import annotations

import types

import numpy as np

from ltlmanip._compiled import import_compiled
from ltlmanip.robot._model import RobotModel

_loaded: types.ModuleType | None = None


def kernels() -> types.ModuleType:
    """:mod:`ltlmanip.robot._kernels`, imported (with numba) on first use.

    numba caches the compiled kernels beside the module, or where that is read-only in
    the user's cache directory (or ``$NUMBA_CACHE_DIR``), so only a process's first run
    after an install compiles them. Where none of these is writable, numba refuses to
    import them; they are then cached in a scratch directory for this process alone
    (compiled again by every run, with a warning). See :func:`ltlmanip._compiled.import_compiled`.
    """
    global _loaded
    if _loaded is None:
        _loaded = import_compiled("ltlmanip.robot._kernels")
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


def _numpy_frames(model: RobotModel, Q: np.ndarray) -> np.ndarray:
    """:func:`frames_batch` in numpy (see the module). Shape: (batch, n_frames, 4, 4).

    The batch is the last axis while the chain is walked (contiguous rows); every entry
    is summed as the kernel sums it, ``0.0 + p0 m0 + p1 m1 + p2 m2 + p3 m3`` (``@`` may go
    through BLAS, in another order).
    """
    meta, coef, A = model.kin
    b, n = Q.shape[0], meta.shape[0]
    V = coef[1:, 0, None] * Q.T[meta[1:, 1]] + coef[1:, 1, None]  # joint values, (n - 1, b)
    prismatic = meta[1:, 2, None].astype(bool)
    f1 = np.where(prismatic, V, np.sin(V))[:, None, None]
    f2 = np.where(prismatic, 0.0, 1.0 - np.cos(V))[:, None, None]
    J = A[1:, 0, :, :, None] + f1 * A[1:, 1, :, :, None] + f2 * A[1:, 2, :, :, None]
    T = np.empty((n, 4, 4, b))
    T[0] = A[0, 0][:, :, None]
    T[1:, 3] = np.array([0.0, 0.0, 0.0, 1.0])[:, None]
    for k in range(1, n):
        P, M = T[meta[k, 0], :3], J[k - 1]
        s = 0.0 + P[:, 0, None] * M[None, 0]
        for m in range(1, 4):
            s += P[:, m, None] * M[None, m]
        T[k, :3] = s
    return np.ascontiguousarray(T.transpose(3, 0, 1, 2))


def frames(model: RobotModel, q, *, compiled: bool = True) -> np.ndarray:
    """``T_world_frame`` of every moving frame for one configuration. Shape: (n_frames, 4, 4)."""
    q = _config(model, q)
    if not compiled:
        return _numpy_frames(model, q[None])[0]
    kin = model.kin
    T = np.empty((kin[0].shape[0], 4, 4))
    kernels().fk_into(q, *kin, T)
    return T


def frames_batch(model: RobotModel, Q, *, compiled: bool = True) -> np.ndarray:
    """``T_world_frame`` for a batch of configurations. Shape: (batch, n_frames, 4, 4)."""
    Q = _batch(model, Q)
    return kernels().fk_batch(Q, *model.kin) if compiled else _numpy_frames(model, Q)


def link_pose(
    model: RobotModel, q, link: str | None = None, *, compiled: bool = True
) -> np.ndarray:
    """``T_world_link`` for one configuration (default: the end effector). Shape: (4, 4)."""
    return link_poses_batch(model, _config(model, q)[None], link, compiled=compiled)[0]


def link_poses_batch(
    model: RobotModel, Q, link: str | None = None, *, compiled: bool = True
) -> np.ndarray:
    """``T_world_link`` for a batch. Shape: (batch, 4, 4)."""
    Q = _batch(model, Q)
    frame, T_fl = model.link_target(link)
    if compiled:
        return kernels().link_poses(Q, *model.kin, frame, T_fl)
    F = _numpy_frames(model, Q)[:, frame]
    s = 0.0 + F[:, :, 0, None] * T_fl[0]  # summed as the kernel sums (see _numpy_frames)
    for m in range(1, 4):
        s += F[:, :, m, None] * T_fl[m]
    return s


def jacobian(model: RobotModel, q, link: str | None = None) -> np.ndarray:
    """Geometric Jacobian of ``link`` (default: the end effector) in the world frame.

    Rows 0-2: velocity of the link origin; rows 3-5: angular velocity.
    Shape: (6, n_joints).
    """
    return kernels().jacobians(_config(model, q)[None], *model.kin, *model.link_target(link))[0]


def jacobians_batch(model: RobotModel, Q, link: str | None = None) -> np.ndarray:
    """:func:`jacobian` for a batch. Shape: (batch, 6, n_joints)."""
    return kernels().jacobians(_batch(model, Q), *model.kin, *model.link_target(link))


def all_link_poses(model: RobotModel, q, *, compiled: bool = True) -> dict[str, np.ndarray]:
    """``T_world_link`` of every link for one configuration."""
    F = frames(model, q, compiled=compiled)
    return {name: F[f] @ T for name, (f, T) in model.link_frame.items()}
