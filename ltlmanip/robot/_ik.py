"""Inverse kinematics: compiled damped least squares within the joint limits, several seeds,
nearest to a reference."""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ltlmanip.robot._fk import kernels
from ltlmanip.robot._model import RobotModel

POS_TOL = 1e-4
"""Position error (m) below which a solution is accepted."""
ROT_TOL = 1e-3
"""Rotation error (rad) below which a solution is accepted."""
POLISH = 1e-3
"""Each descent aims at this fraction of the tolerances (a few more quadratic steps), so a
solution is as exact as the seed allows, not just within tolerance."""
W_ROT = 0.3
"""Weight (m per rad) of the rotation error against the position error in the descent."""
MAX_ITER = 100
"""Damped least squares iterations per seed before it is given up."""
SAME = 1e-3
"""Two solutions closer than this in every joint (rad or m) count as one."""


class IkStatus(enum.Enum):
    """How :func:`solve_ik` ended."""

    OK = "ok"
    """At least one seed converged within the limits and was accepted."""
    UNREACHABLE = "unreachable"
    """No seed converged to the target pose within limits."""
    REJECTED = "rejected"
    """Solutions exist, but every one was rejected by ``accept`` (e.g. in collision)."""


@dataclass(frozen=True)
class IkResult:
    """What :func:`solve_ik` found (build by keyword)."""

    status: IkStatus
    """OK, UNREACHABLE or REJECTED."""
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

    Tries the reference first, then random seeds within the joint limits
    (drawn only when the earlier ones did not give ``enough`` solutions);
    among converged solutions that ``accept`` allows (stopping after
    ``enough`` of them), returns the one closest to ``reference``
    (joint-space Euclidean distance). Each seed runs a damped least squares
    (Levenberg-Marquardt) descent projected onto the joint limits, compiled.
    """
    frame, T_fl = model.link_target(link)
    T_t = np.ascontiguousarray(T_world_target, dtype=np.float64)
    lo, hi = model.lower, model.upper
    ref = np.asarray(reference, dtype=float)
    if T_t.shape != (4, 4) or ref.shape != lo.shape:  # the kernel does not check bounds
        raise ValueError(
            f"IK needs a 4x4 target and {len(lo)} reference values; got {T_t.shape} and {ref.shape}"
        )
    ref = np.minimum(np.maximum(ref, lo), hi)
    kin = model.kin
    ik_solve = kernels().ik_solve
    rng = np.random.default_rng(rng_seed)
    found: list[tuple[np.ndarray, float, float]] = []
    best = (np.inf, np.inf)
    rejected = 0
    tried = 0
    for k in range(seeds):
        if len(found) >= enough:
            break
        q0 = ref if k == 0 else rng.uniform(lo, hi)
        tried += 1
        q, perr, rerr, _ = ik_solve(
            q0, lo, hi, T_t, *kin, frame, T_fl, POLISH * POS_TOL, POLISH * ROT_TOL, W_ROT, MAX_ITER
        )
        if perr + rerr < sum(best):
            best = (perr, rerr)
        if perr > POS_TOL or rerr > ROT_TOL:
            continue
        if any(float(np.abs(q - f).max()) <= SAME for f, _, _ in found):
            continue
        if accept is not None and not accept(q):
            rejected += 1
            continue
        found.append((q, perr, rerr))
    if not found:
        if rejected:
            return IkResult(
                status=IkStatus.REJECTED,
                config=None,
                position_error=best[0],
                rotation_error=best[1],
                reason=f"all {rejected} IK solutions found are in collision",
            )
        return IkResult(
            status=IkStatus.UNREACHABLE,
            config=None,
            position_error=best[0],
            rotation_error=best[1],
            reason=f"no IK solution within joint limits from {tried} seeds "
            f"(closest: {best[0] * 1000:.1f} mm, {best[1]:.3f} rad off)",
        )
    found.sort(key=lambda f: float(np.linalg.norm(f[0] - ref)))
    q, perr, rerr = found[0]
    return IkResult(
        status=IkStatus.OK,
        config=tuple(float(v) for v in q),
        position_error=perr,
        rotation_error=rerr,
        solutions=len(found),
        candidates=tuple(tuple(float(v) for v in f) for f, _, _ in found),
    )
