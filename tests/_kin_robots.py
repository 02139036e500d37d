"""Robots for the kinematics tests: the bundled Panda (with and without its rail), the mesh
robot of ``test_robot_urdf`` (prismatic + revolute, STL meshes, package:// URIs), and a
small arm whose planning chain has a mimic joint (multiplier and offset) and a tilted base."""

from __future__ import annotations

import numpy as np
from _motion_scene import JOINTS, PANDA, ROOT
from test_robot_urdf import write_mesh_robot

from ltlmanip.robot import RobotModel, load_robot

RAIL = ROOT / "scenes" / "robots" / "panda_rail.urdf"
ROBOTS = ("panda", "panda_rail", "meshbot", "mimicbot")

MIMIC_URDF = """<?xml version="1.0"?>
<robot name="mimicbot">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/>
  <link name="l5"/><link name="l6"/><link name="tip"/>
  <joint name="a1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.2" rpy="0.1 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" velocity="1" effort="1"/></joint>
  <joint name="a2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" velocity="1" effort="1"/></joint>
  <joint name="m2" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.25 0 0"/><axis xyz="0 1 0"/><mimic joint="a2" multiplier="-0.5" offset="0.2"/>
    <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="a3" type="prismatic"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.05 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.2" velocity="1" effort="1"/></joint>
  <joint name="a4" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0.1 0 0" rpy="0 0.4 0"/><axis xyz="1 0 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="a5" type="continuous"><parent link="l5"/><child link="l6"/>
    <origin xyz="0.05 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="a6" type="revolute"><parent link="l6"/><child link="tip"/>
    <origin xyz="0.08 0.01 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
</robot>
"""


def kin_robot(name: str, tmp_path) -> RobotModel:
    """One of :data:`ROBOTS`, loaded (files written under ``tmp_path`` where needed)."""
    if name == "panda":
        return load_robot(
            PANDA, ee_link="panda_tcp", joints=JOINTS, fixed_joints={"panda_finger_joint1": 0.03}
        )
    if name == "panda_rail":
        base = np.eye(4)
        base[:3, 3] = (0.1, -0.2, 0.05)
        return load_robot(RAIL, ee_link="panda_tcp", joints=("rail_joint", *JOINTS),
                          T_world_base=base)  # fmt: skip
    if name == "meshbot":
        urdf, pkgs = write_mesh_robot(tmp_path)
        return load_robot(urdf, ee_link="tip", joints=("j1", "j2"), package_dirs=[pkgs])
    urdf = tmp_path / "mimicbot.urdf"
    urdf.write_text(MIMIC_URDF)
    c, s = np.cos(0.3), np.sin(0.3)
    base = np.array([[c, -s, 0, 0.2], [s, c, 0, 0.1], [0, 0, 1, 0.3], [0, 0, 0, 1.0]])
    return load_robot(urdf, ee_link="tip", joints=("a1", "a2", "a3", "a4", "a5", "a6"),
                      T_world_base=base)  # fmt: skip


def landed_frames_batch(model: RobotModel, Q) -> np.ndarray:
    """The numpy FK this package shipped before the compiled kernels (commit 5c2056c)."""
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    v = model.multiplier * Q[:, model.qindex] + model.offset
    f1 = np.where(model.prismatic, v, np.sin(v))
    f2 = np.where(model.prismatic, 0.0, 1.0 - np.cos(v))
    A = model.A
    T = A[:, 0] + f1[:, :, None, None] * A[:, 1] + f2[:, :, None, None] * A[:, 2]
    T[:, 0] = model.T_world_base
    for k in range(1, T.shape[1]):
        T[:, k] = T[:, model.parent[k]] @ T[:, k]
    return T
