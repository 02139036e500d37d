"""Inverse kinematics: bounded least squares over our FK, several seeds, nearest to a reference."""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from ltlmanip.robot._fk import frames
from ltlmanip.robot._model import RobotModel

POS_TOL = 1e-4
"""Position error (m) below which a solution is accepted."""
ROT_TOL = 1e-3
"""Rotation error (rad) below which a solution is accepted."""
W_ROT = 0.3
"""Weight (m) of the rotation-matrix residual against the position residual."""


class IkStatus(enum.Enum):
    OK = "ok"
    UNREACHABLE = "unreachable"
    """No seed converged to the target pose within limits."""
    REJECTED = "rejected"
    """Solutions exist, but every one was rejected by ``accept`` (e.g. in collision)."""


@dataclass(frozen=True)
class IkResult:
    status: IkStatus
    config: tuple[float, ...] | None
    """The chosen solution (closest to the reference), or None."""
    position_error: float
    """Metres, of the best attempt."""
    rotation_error: float
    """Radians, of the best attempt."""
    solutions: int = 0
    """Distinct converged solutions found."""
    reason: str = ""
    """Why no solution was returned (empty when OK)."""
    candidates: tuple[tuple[float, ...], ...] = ()
    """All accepted solutions, closest to the reference first (``config`` is the first)."""


def rotation_error(R_target: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Rotation vector of ``R_target^T R``. Shape: (3,)."""
    E = R_target.T @ R
    cos = np.clip((np.trace(E) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(cos)
    v = np.array([E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]])
    s = np.sin(angle)
    if s < 1e-6:
        if cos > 0:
            return 0.5 * v
        # angle near pi: axis from the diagonal
        axis = np.sqrt(np.maximum((np.diag(E) + 1.0) / 2.0, 0.0))
        i = int(np.argmax(axis))
        axis = E[:, i] + np.eye(3)[i]
        return angle * axis / np.linalg.norm(axis)
    return angle * v / (2.0 * s)


def _chain(model: RobotModel, frame: int) -> list[int]:
    """Moving frames from ``frame`` back to the base (excluding frame 0)."""
    out = []
    while frame > 0:
        out.append(frame)
        frame = int(model.parent[frame])
    return out


def solve_ik(
    model: RobotModel,
    T_world_target: np.ndarray,
    *,
    reference,
    seeds: int = 16,
    rng_seed: int = 0,
    accept: Callable[[np.ndarray], bool] | None = None,
    link: str | None = None,
    enough: int = 4,
) -> IkResult:
    """Configuration putting ``link`` (default: the EE) at ``T_world_target``.

    Tries the reference first, then random seeds within the joint limits;
    among converged solutions that ``accept`` allows (stopping after
    ``enough`` of them), returns the one closest to ``reference``
    (joint-space Euclidean distance).
    """
    frame, T_fl = model.link_frame[link or model.ee_link]
    p_t, R_t = T_world_target[:3, 3], T_world_target[:3, :3]
    lo, hi = model.lower, model.upper
    ref = np.clip(np.asarray(reference, dtype=float), lo, hi)

    def residual(q):
        T = frames(model, q)[frame] @ T_fl
        return np.concatenate([T[:3, 3] - p_t, W_ROT * (T[:3, :3] - R_t).ravel()])

    def errors(q) -> tuple[float, float]:
        T = frames(model, q)[frame] @ T_fl
        return (
            float(np.linalg.norm(T[:3, 3] - p_t)),
            float(np.linalg.norm(rotation_error(R_t, T[:3, :3]))),
        )

    chain = np.asarray(_chain(model, frame), dtype=int)
    cols = np.asarray([model.qindex[k] for k in chain], dtype=int)
    mult = np.asarray([model.multiplier[k] for k in chain], dtype=float)
    prism = np.asarray([bool(model.prismatic[k]) for k in chain])
    axes = np.asarray([model.axis[k] for k in chain], dtype=float)

    def jacobian(q):
        """d residual / dq, all joints at once. Shape: (12, n_joints)."""
        F = frames(model, q)
        T = F[frame] @ T_fl
        p, R = T[:3, 3], T[:3, :3]
        A = np.einsum("kij,kj->ki", F[chain, :3, :3], axes)  # world joint axes
        lin = np.where(prism[:, None], A, np.cross(A, p - F[chain, :3, 3]))
        rot = np.cross(A[:, None, :], R.T[None, :, :]).transpose(0, 2, 1).reshape(-1, 9)
        rot[prism] = 0.0
        block = np.concatenate([lin, W_ROT * rot], axis=1) * mult[:, None]  # (k, 12)
        J = np.zeros((12, model.n_joints))
        np.add.at(J.T, cols, block)
        return J

    rng = np.random.default_rng(rng_seed)
    starts = [ref] + [rng.uniform(lo, hi) for _ in range(seeds - 1)]
    found: list[np.ndarray] = []
    best = (np.inf, np.inf)
    rejected = 0
    for q0 in starts:
        if len(found) >= enough:
            break
        sol = least_squares(
            residual,
            np.clip(q0, lo + 1e-9, hi - 1e-9),
            jac=jacobian,
            bounds=(lo, hi),
            xtol=1e-12,
            ftol=1e-12,
            gtol=1e-12,
            max_nfev=50,
        )
        perr, rerr = errors(sol.x)
        if perr + rerr < sum(best):
            best = (perr, rerr)
        if perr > POS_TOL or rerr > ROT_TOL:
            continue
        if any(np.allclose(sol.x, f, atol=1e-3) for f in found):
            continue
        if accept is not None and not accept(sol.x):
            rejected += 1
            continue
        found.append(sol.x)
    if not found:
        if rejected:
            return IkResult(
                IkStatus.REJECTED,
                None,
                *best,
                0,
                f"all {rejected} IK solutions found are in collision",
            )
        return IkResult(
            IkStatus.UNREACHABLE,
            None,
            *best,
            0,
            f"no IK solution within joint limits from {len(starts)} seeds "
            f"(closest: {best[0] * 1000:.1f} mm, {best[1]:.3f} rad off)",
        )
    found.sort(key=lambda f: float(np.linalg.norm(f - ref)))
    q = found[0]
    perr, rerr = errors(q)
    return IkResult(
        IkStatus.OK,
        tuple(float(v) for v in q),
        perr,
        rerr,
        len(found),
        candidates=tuple(tuple(float(v) for v in f) for f in found),
    )
