"""Compiled kinematics kernels (numba, cached on disk): FK, Jacobians and damped least squares IK.

Everything here works on the arrays of :attr:`RobotModel.kin` (``meta``,
``coef``, ``A``; see there and :mod:`ltlmanip.robot._model` for the frame
formula), so the kernels never see a Python object and a call passes few
arguments (numba's dispatch costs per argument). Callers go through
:mod:`ltlmanip.robot._fk` and :mod:`ltlmanip.robot._ik`.
"""

from __future__ import annotations

import math

import numpy as np

from ltlmanip._numba import inner as _inner
from ltlmanip._numba import kernel as _kernel

STALL_ITERS = 6
"""The IK descent stops when its cost fell less than :data:`STALL_RATIO` over this many steps."""
STALL_RATIO = 0.9
"""See :data:`STALL_ITERS`; a converging descent shrinks its cost far faster."""


@_kernel
def fk_into(q, meta, coef, A, T):
    """``T_world_frame`` of every moving frame of one configuration, written into ``T``."""
    n = meta.shape[0]
    for i in range(4):
        for j in range(4):
            T[0, i, j] = A[0, 0, i, j]
    M = np.empty((4, 4))  # the joint's transform, then the product with the parent's
    for k in range(1, n):
        v = coef[k, 0] * q[meta[k, 1]] + coef[k, 1]
        if meta[k, 2]:
            f1, f2 = v, 0.0
        else:
            f1, f2 = math.sin(v), 1.0 - math.cos(v)
        for m in range(4):
            for j in range(4):
                M[m, j] = A[k, 0, m, j] + f1 * A[k, 1, m, j] + f2 * A[k, 2, m, j]
        P = T[meta[k, 0]]
        for i in range(3):
            for j in range(4):
                s = 0.0
                for m in range(4):
                    s += P[i, m] * M[m, j]
                T[k, i, j] = s
        T[k, 3, 0] = 0.0
        T[k, 3, 1] = 0.0
        T[k, 3, 2] = 0.0
        T[k, 3, 3] = 1.0


@_kernel
def fk_batch(Q, meta, coef, A):
    """:func:`fk_into` over a batch. Shape: (batch, n_frames, 4, 4)."""
    out = np.empty((Q.shape[0], meta.shape[0], 4, 4))
    for b in range(Q.shape[0]):
        fk_into(Q[b], meta, coef, A, out[b])
    return out


@_inner
def _link_pose(T, frame, T_fl, out):
    """``out = T[frame] @ T_fl`` (4x4)."""
    for i in range(4):
        for j in range(4):
            s = 0.0
            for m in range(4):
                s += T[frame, i, m] * T_fl[m, j]
            out[i, j] = s


@_kernel
def link_poses(Q, meta, coef, A, frame, T_fl):
    """``T_world_link`` of one link for a batch. Shape: (batch, 4, 4)."""
    T = np.empty((meta.shape[0], 4, 4))
    out = np.empty((Q.shape[0], 4, 4))
    for b in range(Q.shape[0]):
        fk_into(Q[b], meta, coef, A, T)
        _link_pose(T, frame, T_fl, out[b])
    return out


@_inner
def _jacobian_into(T, L, meta, coef, frame, J):
    """Geometric Jacobian at the origin of link pose ``L`` (rows: its linear velocity, the
    angular velocity; world frame)."""
    for r in range(6):
        for c in range(J.shape[1]):
            J[r, c] = 0.0
    k = frame
    while k > 0:
        x, y, z = coef[k, 2], coef[k, 3], coef[k, 4]
        a0 = T[k, 0, 0] * x + T[k, 0, 1] * y + T[k, 0, 2] * z
        a1 = T[k, 1, 0] * x + T[k, 1, 1] * y + T[k, 1, 2] * z
        a2 = T[k, 2, 0] * x + T[k, 2, 1] * y + T[k, 2, 2] * z
        c = meta[k, 1]
        m = coef[k, 0]
        if meta[k, 2]:
            J[0, c] += m * a0
            J[1, c] += m * a1
            J[2, c] += m * a2
        else:
            r0, r1, r2 = L[0, 3] - T[k, 0, 3], L[1, 3] - T[k, 1, 3], L[2, 3] - T[k, 2, 3]
            J[0, c] += m * (a1 * r2 - a2 * r1)
            J[1, c] += m * (a2 * r0 - a0 * r2)
            J[2, c] += m * (a0 * r1 - a1 * r0)
            J[3, c] += m * a0
            J[4, c] += m * a1
            J[5, c] += m * a2
        k = meta[k, 0]


@_kernel
def jacobians(Q, meta, coef, A, frame, T_fl):
    """Geometric Jacobians of one link for a batch. Shape: (batch, 6, n_joints)."""
    n = Q.shape[1]
    T = np.empty((meta.shape[0], 4, 4))
    L = np.empty((4, 4))
    out = np.empty((Q.shape[0], 6, n))
    for b in range(Q.shape[0]):
        fk_into(Q[b], meta, coef, A, T)
        _link_pose(T, frame, T_fl, L)
        _jacobian_into(T, L, meta, coef, frame, out[b])
    return out


@_kernel
def rotvec(R_target, R, out, at):
    """Rotation vector ``w`` (world frame) with ``exp(w) R = R_target``, written to
    ``out[at:at + 3]``; returns its angle. Reads the top-left 3x3 of both matrices."""
    E = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            E[i, j] = R_target[i, 0] * R[j, 0] + R_target[i, 1] * R[j, 1] + R_target[i, 2] * R[j, 2]
    cos = 0.5 * (E[0, 0] + E[1, 1] + E[2, 2] - 1.0)
    v0, v1, v2 = E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]
    s = 0.5 * math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)  # sin(angle), accurate near 0 and pi
    angle = math.atan2(s, cos)
    if s > 1e-6:
        f = angle / (2.0 * s)
        out[at], out[at + 1], out[at + 2] = f * v0, f * v1, f * v2
    elif cos > 0.0:
        out[at], out[at + 1], out[at + 2] = 0.5 * v0, 0.5 * v1, 0.5 * v2
    else:  # angle near pi: sym(E) = cos I + (1 - cos) k k^T gives the axis k
        c = cos if cos < 0.0 else 0.0
        i = 0
        for d in range(1, 3):
            if E[d, d] > E[i, i]:
                i = d
        nrm = 0.0
        for d in range(3):
            x = 0.5 * (E[d, i] + E[i, d]) - (c if d == i else 0.0)
            out[at + d] = x
            nrm += x * x
        dot = out[at] * v0 + out[at + 1] * v1 + out[at + 2] * v2
        nrm = math.sqrt(nrm)
        if dot < 0.0:  # the sign of the small sin(angle) k
            nrm = -nrm
        for d in range(3):
            out[at + d] *= angle / nrm
    return angle


@_inner
def _pose_error(T, frame, T_fl, T_target, L, e):
    """Fill ``e`` with (position error, rotation vector) of the link; return (|ep|, angle)."""
    _link_pose(T, frame, T_fl, L)
    for i in range(3):
        e[i] = T_target[i, 3] - L[i, 3]
    angle = rotvec(T_target, L, e, 3)
    return math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]), angle


@_inner
def _solve_spd(H, g, x):
    """``x = H^-1 g`` for a symmetric positive definite ``H`` (Cholesky, in place on H)."""
    n = H.shape[0]
    for j in range(n):
        s = H[j, j]
        for k in range(j):
            s -= H[j, k] * H[j, k]
        if s <= 0.0:
            s = 1e-300
        d = math.sqrt(s)
        H[j, j] = d
        for i in range(j + 1, n):
            t = H[i, j]
            for k in range(j):
                t -= H[i, k] * H[j, k]
            H[i, j] = t / d
    for i in range(n):
        t = g[i]
        for k in range(i):
            t -= H[i, k] * x[k]
        x[i] = t / H[i, i]
    for i in range(n - 1, -1, -1):
        t = x[i]
        for k in range(i + 1, n):
            t -= H[k, i] * x[k]
        x[i] = t / H[i, i]


@_inner
def _clamp(x, lo, hi):
    return lo if x < lo else (hi if x > hi else x)


@_kernel
def ik_solve(
    q0,
    lo,
    hi,
    T_target,
    meta,
    coef,
    A,
    frame,
    T_fl,
    pos_tol,
    rot_tol,
    w_rot,
    max_iter,
):
    """Levenberg-Marquardt on the pose error from ``q0``, projected onto the joint limits.

    A joint at a limit whose step points outward is frozen for that step, so
    the others take up the motion. The descent gives up after ``max_iter``
    steps, or when it stalls (see :data:`STALL_ITERS`). Returns (q, position error, rotation
    error, iterations).
    """
    n = q0.shape[0]
    q = np.empty(n)
    for i in range(n):
        q[i] = _clamp(q0[i], lo[i], hi[i])
    T = np.empty((meta.shape[0], 4, 4))
    L = np.empty((4, 4))
    e = np.empty(6)
    e_new = np.empty(6)
    J = np.empty((6, n))
    H = np.empty((n, n))
    Hc = np.empty((n, n))
    g = np.empty(n)
    dq = np.empty(n)
    q_new = np.empty(n)
    w = np.empty(6)
    for r in range(6):
        w[r] = 1.0 if r < 3 else w_rot
    fk_into(q, meta, coef, A, T)
    perr, rerr = _pose_error(T, frame, T_fl, T_target, L, e)
    cost = 0.0
    for r in range(6):
        cost += w[r] * w[r] * e[r] * e[r]
    lam = 1e-3
    it = 0
    window = np.empty(STALL_ITERS)  # cost of the last iterations, a ring
    for i in range(STALL_ITERS):
        window[i] = np.inf
    while it < max_iter and (perr > pos_tol or rerr > rot_tol):
        if cost > STALL_RATIO * window[it % STALL_ITERS]:
            break  # a local minimum away from the target: the caller restarts elsewhere
        window[it % STALL_ITERS] = cost
        it += 1
        _jacobian_into(T, L, meta, coef, frame, J)
        for i in range(n):
            s = 0.0
            for r in range(6):
                s += J[r, i] * w[r] * w[r] * e[r]
            g[i] = s
        for i in range(n):  # freeze joints pushed against their limits
            if (q[i] <= lo[i] and g[i] < 0.0) or (q[i] >= hi[i] and g[i] > 0.0):
                for r in range(6):
                    J[r, i] = 0.0
                g[i] = 0.0
        for i in range(n):
            for j in range(i + 1):
                s = 0.0
                for r in range(6):
                    s += J[r, i] * w[r] * w[r] * J[r, j]
                H[i, j] = s
                H[j, i] = s
        improved = False
        for _ in range(8):
            for i in range(n):
                for j in range(n):
                    Hc[i, j] = H[i, j]
                Hc[i, i] += lam * (1.0 + H[i, i])
            _solve_spd(Hc, g, dq)
            for i in range(n):
                q_new[i] = _clamp(q[i] + dq[i], lo[i], hi[i])
            fk_into(q_new, meta, coef, A, T)
            pn, rn = _pose_error(T, frame, T_fl, T_target, L, e_new)
            c = 0.0
            for r in range(6):
                c += w[r] * w[r] * e_new[r] * e_new[r]
            if c < cost:
                for i in range(n):
                    q[i] = q_new[i]
                for r in range(6):
                    e[r] = e_new[r]
                cost, perr, rerr = c, pn, rn
                lam = lam * 0.2 if lam > 5e-9 else 1e-9
                improved = True
                break
            lam *= 10.0
        if not improved:
            break
    fk_into(q, meta, coef, A, T)
    perr, rerr = _pose_error(T, frame, T_fl, T_target, L, e)
    return q, perr, rerr, it
