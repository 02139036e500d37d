"""Non-planning joints folded into their links at the scene's values, as our kinematics do."""

from __future__ import annotations

import math

import numpy as np

from ltlmanip.errors import RobotError
from ltlmanip.geometry import Pose, matrix_from_pose
from ltlmanip.scene import RobotSpec


def check_joints(spec, robot: RobotSpec) -> None:
    names = {j.name for j in spec.joints}
    for name in robot.joints:
        if name not in names:
            raise RobotError(
                f"{robot.urdf}: planning joint {name!r} is not a movable joint of the URDF; "
                f"movable joints: {', '.join(sorted(names))}"
            )


def _joint_value(spec, robot: RobotSpec, joint, mimic: dict) -> float:
    """Scene value of a non-planning joint: fixed_joints, its mimic source, else 0 or the lower
    limit (as :func:`ltlmanip.robot.load_robot` folds it)."""
    if joint.name in robot.fixed_joints:
        return float(robot.fixed_joints[joint.name])
    if joint.name in mimic:
        source, multiplier, offset = mimic[joint.name]
        return offset + multiplier * _joint_value(spec, robot, spec.joint(source), mimic)
    lo, hi = (float(v) for v in joint.range)
    return 0.0 if lo >= hi or lo <= 0.0 <= hi else lo


def fix_joints(mj, spec, robot: RobotSpec, mimic: dict) -> None:
    """Fold non-planning joints into their bodies at their scene values; drop their mimics."""
    for name, (source, _, _) in mimic.items():
        if source in robot.joints:
            raise RobotError(
                f"{robot.urdf}: joint {name!r} mimics planning joint {source!r}; "
                "the physics replay cannot drive mimic joints of planning joints"
            )
    values = {
        j.name: _joint_value(spec, robot, j, mimic)
        for j in spec.joints
        if j.name not in robot.joints
    }
    for eq in list(spec.equalities):  # MuJoCo >= 4 turns URDF mimics into joint equalities
        if eq.type == mj.mjtEq.mjEQ_JOINT and eq.name1 in values:
            _delete(spec, eq)
    for joint in list(spec.joints):
        if joint.name in values:
            body = joint.parent
            T = _pose_matrix(body.pos, body.quat) @ _joint_motion(mj, joint, values[joint.name])
            body.pos, body.quat = list(T[:3, 3]), list(_quat(mj, T[:3, :3]))
            _delete(spec, joint)


def _delete(spec, element) -> None:
    """Remove ``element`` from ``spec`` (``MjSpec.delete`` or, before it, ``element.delete``)."""
    if hasattr(spec, "delete"):
        spec.delete(element)
    else:
        element.delete()


def _joint_motion(mj, joint, value: float) -> np.ndarray:
    """``T_body_body'`` of moving ``joint`` (at the body's origin frame) to ``value``."""
    T = np.eye(4)
    axis = np.asarray(joint.axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    if joint.type == mj.mjtJoint.mjJNT_SLIDE:
        T[:3, 3] = axis * value
    elif joint.type == mj.mjtJoint.mjJNT_HINGE:
        K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        R = np.eye(3) + math.sin(value) * K + (1 - math.cos(value)) * K @ K
        p = np.asarray(joint.pos, dtype=float)
        T[:3, :3], T[:3, 3] = R, p - R @ p
    return T


def _pose_matrix(pos, quat) -> np.ndarray:
    """``T_parent_body`` of a spec body's ``pos`` and (w, x, y, z) ``quat``."""
    x, y, z = (float(v) for v in pos)
    qw, qx, qy, qz = (float(v) for v in quat)
    return matrix_from_pose(Pose((x, y, z), (qw, qx, qy, qz)))


def _quat(mj, R: np.ndarray) -> np.ndarray:
    """MuJoCo's quaternion of ``R`` (kept rather than :func:`ltlmanip.geometry.pose_from_matrix`,
    which differs in sign (it makes w >= 0) and in the last bit for some rotations)."""
    q = np.zeros(4)
    mj.mju_mat2Quat(q, np.ascontiguousarray(R).ravel())
    return q
