"""A mesh-based URDF (trimesh STL, package:// URI) loads and plans among obstacles."""

import dataclasses
import math
from pathlib import Path

import pytest
from test_robot_urdf import mesh_robot_spec, write_mesh_robot

from ltlmanip.errors import RobotError
from ltlmanip.geometry import Pose
from ltlmanip.motion import build_backend
from ltlmanip.scene import Box, Location, LocationGraph, Obstacle, RobotSpec, Scene
from ltlmanip.world import MotionQuery, MotionStatus, WorldState


def test_mesh_robot_plans(tmp_path, monkeypatch):
    monkeypatch.setenv("LTLMANIP_CACHE_DIR", str(tmp_path / "cache"))
    urdf, pkgs = write_mesh_robot(tmp_path)
    spec = mesh_robot_spec(urdf, pkgs)
    wall = Obstacle("wall", Box((0.02, 0.02, 0.4)), Pose((0.2, 0.2, 0.2)))
    scene = Scene(
        "mesh",
        "",
        None,
        spec,
        (wall,),
        (Location("a", Pose((0.3, 0, 0)), frozenset()),),
        (),
        LocationGraph(("I",), (("I", "a"),)),
        "I",
    )
    with build_backend(scene, planner="RRTConnect") as b:
        world = WorldState((), None)
        goal = (0.0, math.pi / 2)  # turning at this height hits the wall: lift first
        assert b.check_path(((0.0, 0.0), goal), world) is not None
        r = b.plan(MotionQuery((0.0, 0.0), goal, world), 5.0)
        assert r.status is MotionStatus.SOLVED
        assert b.check_path(r.path, world) is None
        assert max(q[0] for q in r.path) > 0.125  # lifted the arm over the wall


def test_a_robot_without_default_accelerations_needs_them_to_time_trajectories(
    tmp_path, monkeypatch
):
    monkeypatch.setenv("LTLMANIP_CACHE_DIR", str(tmp_path / "cache"))
    urdf, pkgs = write_mesh_robot(tmp_path)
    spec = RobotSpec(Path(urdf), Pose(), "tip", ("j1", "j2"), (0.0, 0.0), package_dirs=(pkgs,))
    scene = Scene(
        "mesh",
        "",
        None,
        spec,
        (),
        (Location("a", Pose((0.3, 0, 0)), frozenset()),),
        (),
        LocationGraph(("I",), (("I", "a"),)),
        "I",
    )
    with (
        build_backend(scene, planner="RRTConnect") as b,  # motion queries need no limits
        pytest.raises(RobotError, match=r"robot.acceleration_limits: .*joint\(s\) j1, j2"),
    ):
        b.acceleration_limits  # noqa: B018
    given = dataclasses.replace(
        scene, robot=dataclasses.replace(spec, acceleration_limits=(2.0, 3.0))
    )
    with build_backend(given, planner="RRTConnect") as b:
        assert b.acceleration_limits == (2.0, 3.0)
