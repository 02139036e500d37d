"""How far a robot's points can move for a joint change: the bound of adaptive edge stepping.

A point ``p`` rigidly attached to moving frame ``f`` moves, while the joints move
at rates ``dq``, at the speed of the kinematic chain's Jacobian::

    |v_p| <= sum over frames k on the chain from f to the base of
             |multiplier_k| |axis_k| |dq_{j(k)}| * (|p - o_k| if k rotates, else 1)

where ``o_k`` is frame ``k``'s origin, which lies on its joint axis (the model's
Jacobian relies on the same fact), and ``j(k)`` the planning joint driving it.
``|p - o_k|`` is bounded independently of the configuration by the triangle
inequality along the chain: ``|p - o_f|`` is fixed (``p`` is fixed in frame ``f``),
and each frame ``c``'s origin sits in its parent's frame at ``A0 t + f1 A1 t + f2 A2 t``
(the translation columns of the joint constants, ``f1 = sin``, ``f2 = 1 - cos`` for a
rotation, ``f1`` the joint value and ``f2 = 0`` for a translation), whose length is
at most ``|A0 t| + |A1 t| + 2 |A2 t|`` or ``|A0 t| + max |f1| |A1 t|``.

Summing per planning joint and taking the largest over points gives ``L`` with
``|v_p| <= sum_j L_j |dq_j|`` for every point; over a straight joint-space motion
``dq``, no point travels farther than ``L @ |dq|``. For a sphere (centre ``c``,
radius ``r``) every point of it is covered by using ``|c - o_f| + r``.

Two pieces on one robot keep their distance under any motion of the joints above
their deepest common ancestor frame (it moves both rigidly), so their distance
changes no faster than the sum of both pieces' bounds *relative to that frame*: the
same sum over the joint frames strictly below it.
"""

from __future__ import annotations

import numpy as np

from ltlmanip.robot import RobotModel


def origin_offsets(model: RobotModel) -> np.ndarray:
    """Per moving frame, an upper bound (m) of the distance between its origin and its
    parent's origin over the joint limits (frame 0: 0). Shape: (n_frames,)."""
    meta, coef, A = model.kin
    out = np.zeros(len(meta))
    for k in range(1, len(meta)):
        t0, t1, t2 = (float(np.linalg.norm(A[k, i, :3, 3])) for i in range(3))
        if meta[k, 2]:  # translation: f1 = multiplier * q + offset over the limits
            j = meta[k, 1]
            ends = coef[k, 0] * np.array([model.lower[j], model.upper[j]]) + coef[k, 1]
            out[k] = t0 + float(np.max(np.abs(ends))) * t1
        else:
            out[k] = t0 + t1 + 2.0 * t2
    return out


def contributions(model: RobotModel, spheres: np.ndarray, sphere_frames) -> np.ndarray:
    """Per sphere (rows: centre in its moving frame, radius) and moving frame ``k``: the
    most the sphere's points move per unit change of the joint driving ``k`` through
    ``k`` alone (0 for a frame not on the sphere's chain; see the module). Shape:
    (n_spheres, n_frames)."""
    meta, coef, _ = model.kin
    offsets = origin_offsets(model).tolist()
    speed = (np.abs(coef[:, 0]) * np.linalg.norm(coef[:, 2:5], axis=1)).tolist()
    parent, prismatic = meta[:, 0].tolist(), meta[:, 2].tolist()
    out = np.zeros((len(spheres), len(meta)))
    reaches = (np.linalg.norm(spheres[:, :3], axis=1) + spheres[:, 3]).tolist()
    for i, (reach, f) in enumerate(zip(reaches, np.asarray(sphere_frames).tolist(), strict=True)):
        k = int(f)  # reach: |p - o_k| for k = f, then up the chain
        while k > 0:
            out[i, k] = speed[k] * (1.0 if prismatic[k] else reach)
            reach += offsets[k]
            k = parent[k]
    return out


def strictly_below(model: RobotModel) -> np.ndarray:
    """``out[c, k]``: moving frame ``k`` is a descendant of ``c`` (not ``c`` itself).
    Shape: (n_frames, n_frames)."""
    parent = model.kin[0][:, 0].tolist()
    n = len(parent)
    out = np.zeros((n, n), dtype=bool)
    for k in range(1, n):
        c = parent[k]
        while c >= 0:
            out[c, k] = True
            c = parent[c] if c > 0 else -1
    return out


def joint_of(model: RobotModel) -> np.ndarray:
    """One-hot map from moving frames to the planning joint that drives each (frame 0:
    none). Shape: (n_frames, n_joints)."""
    meta = model.kin[0]
    out = np.zeros((len(meta), model.n_joints))
    for k in range(1, len(meta)):
        out[k, meta[k, 1]] = 1.0
    return out


def motion_bounds(
    model: RobotModel, spheres: np.ndarray, sphere_frames: np.ndarray, *, below: int = 0
) -> np.ndarray:
    """Per planning joint ``j``, the most any point of the ``spheres`` (rows: centre in its
    moving frame, radius; frames ``sphere_frames``) moves per unit change of ``j``
    (see the module). With ``below`` a moving frame that is an ancestor of (or equal to)
    every sphere's frame, the motion relative to that frame: only the joint frames
    strictly below it count. Shape: (n_joints,)."""
    spheres = np.asarray(spheres, dtype=float).reshape(-1, 4)
    frames_ = np.asarray(sphere_frames, dtype=int)
    mask = strictly_below(model)[below]
    assert below == 0 or bool(np.all(mask[frames_] | (frames_ == below))), "below an ancestor"
    per = (contributions(model, spheres, frames_) * mask) @ joint_of(model)
    return per.max(axis=0, initial=0.0)


def common_ancestor(model: RobotModel, a: int, b: int) -> int:
    """The deepest moving frame that is an ancestor of (or equal to) both frames."""
    parent = model.kin[0][:, 0]
    chain = {a}
    while a > 0:
        a = int(parent[a])
        chain.add(a)
    while b not in chain:
        b = int(parent[b])
    return int(b)
