"""Robot models: URDF loaded once into plain arrays; compiled FK, Jacobians and IK.

A URDF is parsed with the standard library (:mod:`ltlmanip.robot._urdf_xml`);
trimesh is imported only to read a mesh, and yourdfpy only by
:mod:`ltlmanip.robot._files` (which lists the files a URDF load opens). numba
compiles the kinematics kernels once and caches them beside the sources.
"""

from ltlmanip.robot._bundled import BUNDLED_ROBOTS, bundled_urdf
from ltlmanip.robot._files import mesh_files, urdf_files
from ltlmanip.robot._fk import (
    all_link_poses,
    frames,
    frames_batch,
    jacobian,
    jacobians_batch,
    kernels,
    link_pose,
    link_poses_batch,
)
from ltlmanip.robot._ik import IkResult, solve_ik
from ltlmanip.robot._mesh_uri import resolve_mesh
from ltlmanip.robot._model import LinkShape, RobotModel
from ltlmanip.robot._urdf import (
    UrdfOutline,
    load_robot,
    load_robot_spec,
    read_mesh,
    urdf_outline,
)

__all__ = [
    "BUNDLED_ROBOTS",
    "IkResult",
    "LinkShape",
    "RobotModel",
    "UrdfOutline",
    "all_link_poses",
    "bundled_urdf",
    "frames",
    "frames_batch",
    "jacobian",
    "jacobians_batch",
    "kernels",
    "link_pose",
    "link_poses_batch",
    "load_robot",
    "load_robot_spec",
    "mesh_files",
    "read_mesh",
    "resolve_mesh",
    "solve_ik",
    "urdf_files",
    "urdf_outline",
]
