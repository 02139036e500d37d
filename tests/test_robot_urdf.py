"""Bad robot input gets a clear RobotError; a mesh URDF with package:// URIs loads."""

import warnings

import numpy as np
import pytest
import trimesh
from _motion_scene import JOINTS, PANDA

from ltlmanip.errors import RobotError
from ltlmanip.robot import link_pose, load_robot, urdf_outline

MESH_URDF = """<?xml version="1.0"?>
<robot name="meshbot">
  <link name="base"><collision><geometry><mesh filename="package://meshbot/meshes/base.stl"/>
  </geometry></collision></link>
  <link name="lift"/>
  <link name="arm"><collision><origin xyz="0.15 0 0"/><geometry>
    <mesh filename="meshes/arm.stl" scale="1 1 1"/></geometry></collision></link>
  <link name="tip"/>
  <joint name="j1" type="prismatic"><parent link="base"/><child link="lift"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.3" velocity="0.5" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="lift"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j3" type="fixed"><parent link="arm"/><child link="tip"/>
    <origin xyz="0.3 0 0"/></joint>
</robot>
"""


def write_mesh_robot(tmp_path):
    pkg = tmp_path / "pkgs" / "meshbot"
    (pkg / "meshes").mkdir(parents=True)
    trimesh.creation.cylinder(radius=0.05, height=0.3).export(pkg / "meshes" / "base.stl")
    trimesh.creation.box((0.3, 0.05, 0.05)).export(pkg / "meshes" / "arm.stl")
    urdf = pkg / "meshbot.urdf"
    urdf.write_text(MESH_URDF)
    return urdf, tmp_path / "pkgs"


def mesh_robot_spec(urdf, pkgs):
    """The scene's robot entry for the two-joint mesh robot :func:`write_mesh_robot` writes."""
    from ltlmanip.geometry import Pose
    from ltlmanip.scene import RobotSpec

    return RobotSpec(
        urdf=urdf,
        base=Pose(),
        ee_link="tip",
        joints=("j1", "j2"),
        start=(0.0, 0.0),
        package_dirs=(pkgs,),
    )


def test_mesh_urdf_loads(tmp_path):
    urdf, pkgs = write_mesh_robot(tmp_path)
    model = load_robot(urdf, ee_link="tip", joints=("j1", "j2"), package_dirs=[pkgs])
    assert [s.kind for s in model.shapes] == ["mesh", "mesh"]
    assert model.shapes[0].faces.shape[1] == 3
    T = link_pose(model, [0.1, np.pi / 2])
    assert np.allclose(T[:3, 3], [0.0, 0.3, 0.4], atol=1e-12)


def test_mesh_package_not_found(tmp_path):
    urdf, _ = write_mesh_robot(tmp_path)
    (tmp_path / "pkgs" / "meshbot" / "meshes" / "base.stl").unlink()
    with pytest.raises(RobotError, match=r"package://meshbot/meshes/base.stl.*not found"):
        load_robot(urdf, ee_link="tip", joints=("j1",))


def test_missing_file(tmp_path):
    with pytest.raises(RobotError, match="URDF file not found"):
        load_robot(tmp_path / "nope.urdf", ee_link="x", joints=())


def test_malformed_file(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot><link name='a'>")
    with pytest.raises(RobotError, match="cannot parse URDF"):
        load_robot(bad, ee_link="a", joints=())


@pytest.mark.parametrize(
    ("data", "where"),
    [
        (b"\x89PNG\r\n\x1a\n\x00\x00", "byte 0x89 on line 1 (offset 0)"),
        (b'<?xml version="1.0"?>\n<robot name="caf\xe9"/>\n', "byte 0xe9 on line 2 (offset 38)"),
    ],
    ids=["binary file", "latin-1 text"],
)
def test_a_file_that_is_not_utf8_text_is_a_robot_error(tmp_path, data, where):
    bad = tmp_path / "bad.urdf"
    bad.write_bytes(data)
    message = f"{bad}: not a URDF: {where} is not UTF-8 text; a URDF is an XML file in UTF-8"
    for load in (lambda: load_robot(bad, ee_link="a", joints=()), lambda: urdf_outline(bad)):
        with pytest.raises(RobotError) as err:
            load()
        assert str(err.value) == message


def test_unknown_ee_link():
    with pytest.raises(RobotError, match=r"unknown link 'panda_tpc' \(did you mean 'panda_tcp'"):
        load_robot(PANDA, ee_link="panda_tpc", joints=JOINTS)


def test_unknown_joint():
    with pytest.raises(RobotError, match=r"unknown joint 'panda_joint9'.*valid joints: .*panda_j"):
        load_robot(PANDA, ee_link="panda_tcp", joints=(*JOINTS[:6], "panda_joint9"))


def test_fixed_joint_as_planning_joint():
    with pytest.raises(RobotError, match=r"panda_joint8.*is fixed, not movable"):
        load_robot(PANDA, ee_link="panda_tcp", joints=("panda_joint8",))


ZERO_AXIS_URDF = """<?xml version="1.0"?>
<robot name="zerobot">
  <link name="base"/><link name="arm"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="{axis}"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j2" type="fixed"><parent link="arm"/><child link="tip"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 0"/></joint>
</robot>
"""


def test_fixed_joint_with_a_zero_axis_loads_without_a_warning(tmp_path):
    """Third-party URDFs often give fixed joints axis="0 0 0"; it must not warn (numpy 0/0)."""
    urdf = tmp_path / "zero.urdf"
    urdf.write_text(ZERO_AXIS_URDF.format(axis="0 0 1"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        model = load_robot(urdf, ee_link="tip", joints=["j1"])
    assert np.allclose(link_pose(model, [np.pi / 2])[:3, 3], [0.0, 0.3, 0.0])


def test_movable_joint_with_a_zero_axis_is_refused(tmp_path):
    urdf = tmp_path / "zero.urdf"
    urdf.write_text(ZERO_AXIS_URDF.format(axis="0 0 0"))
    with pytest.raises(RobotError, match=r"joint 'j1' \(revolute\): axis is \[0.0, 0.0, 0.0\]"):
        load_robot(urdf, ee_link="tip", joints=["j1"])
