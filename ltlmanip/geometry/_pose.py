"""Poses as position + unit quaternion (w, x, y, z), and 4x4 homogeneous matrices."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy as np


@dataclass(frozen=True)
class Pose:
    """A rigid transform ``T_parent_child``."""

    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Translation in metres."""
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    """Rotation as a unit quaternion (w, x, y, z)."""

    @staticmethod
    def from_rpy(xyz, rpy) -> Pose:
        """Pose from translation and roll/pitch/yaw in radians (URDF convention)."""
        x, y, z = (float(v) for v in xyz)
        return Pose((x, y, z), quat_from_rpy(*rpy))

    def matrix(self) -> np.ndarray:
        """The 4x4 homogeneous matrix. Shape: (4, 4)."""
        return matrix_from_pose(self)

    def __matmul__(self, other: Pose) -> Pose:
        return pose_from_matrix(self.matrix() @ other.matrix())


def quat_from_rpy(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """Quaternion (w, x, y, z) of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    )


def matrix_from_pose(pose: Pose) -> np.ndarray:
    """4x4 matrix of a pose. Shape: (4, 4)."""
    w, x, y, z = pose.quat
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    import numpy as np  # here: a task-only run reads poses but never builds a matrix

    m = np.eye(4)
    m[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    m[:3, 3] = pose.xyz
    return m


def pose_from_matrix(m: np.ndarray) -> Pose:
    """Pose of a 4x4 homogeneous matrix (rotation part assumed orthonormal)."""
    r = m[:3, :3]
    tr = r[0, 0] + r[1, 1] + r[2, 2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = (0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s)
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2]) * 2
        q = ((r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s)
    elif r[1, 1] > r[2, 2]:
        s = math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2]) * 2
        q = ((r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s)
    else:
        s = math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1]) * 2
        q = ((r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s)
    w, x, y, z = (float(v) for v in q)
    if w < 0:
        w, x, y, z = -w, -x, -y, -z
    px, py, pz = (float(v) for v in m[:3, 3])
    return Pose((px, py, pz), (w, x, y, z))
