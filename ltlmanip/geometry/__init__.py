"""Rigid transforms: plain numpy, no third-party geometry library."""

from ltlmanip.geometry._pose import Pose, matrix_from_pose, pose_from_matrix, quat_from_rpy

__all__ = ["Pose", "matrix_from_pose", "pose_from_matrix", "quat_from_rpy"]
