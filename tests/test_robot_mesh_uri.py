"""One package:// resolver: a URDF the viewer displays is one the planner loads, and a
mesh neither finds fails both with the same error."""

from __future__ import annotations

from pathlib import Path

import pytest
import trimesh

from ltlmanip.errors import RobotError
from ltlmanip.geometry import Pose
from ltlmanip.robot import load_robot, resolve_mesh
from ltlmanip.scene import RobotSpec
from ltlmanip.view._robot import ViewRobot

URDF = """<?xml version="1.0"?>
<robot name="meshbot">
  <link name="base">
    <visual><geometry><mesh filename="package://meshbot/meshes/base.stl"/></geometry></visual>
    <collision><geometry><mesh filename="package://meshbot/meshes/base.stl"/></geometry></collision>
  </link>
  <link name="arm">
    <visual><origin xyz="0.15 0 0"/><geometry><mesh filename="meshes/arm.stl"/></geometry></visual>
    <collision><origin xyz="0.15 0 0"/><geometry><mesh filename="meshes/arm.stl"/></geometry>
    </collision>
  </link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j2" type="fixed"><parent link="arm"/><child link="tip"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 0"/></joint>
</robot>
"""


def _robot(tmp_path: Path, package_root: Path) -> Path:
    """The URDF in tmp_path/robot/, its arm mesh beside it, its base mesh under package_root."""
    (tmp_path / "robot" / "meshes").mkdir(parents=True)
    trimesh.creation.box((0.3, 0.05, 0.05)).export(tmp_path / "robot" / "meshes" / "arm.stl")
    (package_root / "meshes").mkdir(parents=True)
    trimesh.creation.cylinder(radius=0.05, height=0.3).export(package_root / "meshes" / "base.stl")
    urdf = tmp_path / "robot" / "meshbot.urdf"
    urdf.write_text(URDF)
    return urdf


def _spec(urdf: Path, package_dirs: tuple[Path, ...]) -> RobotSpec:
    return RobotSpec(urdf, Pose(), "tip", ("j1",), (0.0,), package_dirs=package_dirs)


def _plan_and_view(spec: RobotSpec):
    """(planner error, viewer error), None where loading succeeded."""
    errors = []
    for load in (
        lambda: load_robot(spec.urdf, ee_link=spec.ee_link, joints=spec.joints,
                           package_dirs=spec.package_dirs),
        lambda: ViewRobot(spec),
    ):  # fmt: skip
        try:
            load()
            errors.append(None)
        except RobotError as err:
            errors.append(str(err))
    return tuple(errors)


def test_a_package_found_through_package_dirs_loads_for_both(tmp_path):
    urdf = _robot(tmp_path, tmp_path / "pkgs" / "meshbot")
    assert _plan_and_view(_spec(urdf, (tmp_path / "pkgs",))) == (None, None)
    model = load_robot(urdf, ee_link="tip", joints=["j1"], package_dirs=[tmp_path / "pkgs"])
    assert {s.link for s in model.shapes} == {"base", "arm"}


def test_a_package_dir_not_named_after_the_package_fails_both_alike(tmp_path):
    """The viewer used to also try DIR/REST for any DIR, so this displayed but did not plan."""
    urdf = _robot(tmp_path, tmp_path / "assets")
    planner, viewer = _plan_and_view(_spec(urdf, (tmp_path / "assets",)))
    assert planner is not None and planner == viewer
    assert "link 'base': mesh 'package://meshbot/meshes/base.stl' not found" in planner
    assert "name package directories with robot.package_dirs" in planner


def test_a_missing_urdf_is_the_same_error_for_both(tmp_path):
    planner, viewer = _plan_and_view(_spec(tmp_path / "nope.urdf", ()))
    assert planner == viewer == f"{tmp_path / 'nope.urdf'}: URDF file not found"


def test_resolution_rules(tmp_path):
    urdf = _robot(tmp_path, tmp_path / "robot" / "meshbot")  # a package beside the URDF
    found = resolve_mesh("package://meshbot/meshes/base.stl", urdf=urdf, link="base")
    assert found == tmp_path / "robot" / "meshbot" / "meshes" / "base.stl"
    named = resolve_mesh(
        "package://meshbot/meshes/base.stl", urdf=urdf, link="base",
        package_dirs=[tmp_path / "robot" / "meshbot"],
    )  # fmt: skip
    assert named == found  # DIR/REST when DIR is named after the package
    arm = tmp_path / "robot" / "meshes" / "arm.stl"
    assert resolve_mesh("meshes/arm.stl", urdf=urdf, link="arm") == arm
    assert resolve_mesh(f"file://{arm}", urdf=urdf, link="arm") == arm
    with pytest.raises(RobotError, match=r"link 'arm': mesh file .*gone.stl not found"):
        resolve_mesh("gone.stl", urdf=urdf, link="arm")
