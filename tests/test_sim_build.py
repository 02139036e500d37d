"""Scenes compiled for MuJoCo: kinematics agree with ours, meshes load, objects rest."""

from __future__ import annotations

import dataclasses
import sys

import mujoco
import numpy as np
import pytest
import trimesh
from _sim_plans import PROBLEMS
from test_robot_urdf import mesh_robot_spec, write_mesh_robot

from ltlmanip.errors import RobotError, SimUnavailableError
from ltlmanip.geometry import Pose
from ltlmanip.robot import link_pose, load_robot_spec
from ltlmanip.scene import (
    Box,
    Location,
    LocationGraph,
    Mesh,
    RobotSpec,
    Scene,
    SceneObject,
    load_scene,
)
from ltlmanip.sim import GeomKind, build_sim


def fk_model(robot: RobotSpec):
    return load_robot_spec(robot)


def tcp_agrees(scene: Scene, samples: int = 5) -> float:
    """Largest distance (m) between MuJoCo's TCP site and our FK over random configurations."""
    sim, model = build_sim(scene), fk_model(scene.robot)
    data = mujoco.MjData(sim.model)
    rng = np.random.default_rng(0)
    worst = 0.0
    for q in rng.uniform(model.lower, model.upper, (samples, model.n_joints)):
        data.qpos[sim.qpos] = q
        mujoco.mj_kinematics(sim.model, data)
        T = link_pose(model, q)
        worst = max(worst, float(np.linalg.norm(data.site_xpos[sim.tcp_site] - T[:3, 3])))
        R = data.site_xmat[sim.tcp_site].reshape(3, 3)
        worst = max(worst, float(np.abs(R - T[:3, :3]).max()))
    return worst


def test_serving_scene_compiles_with_fixed_fingers_and_free_objects():
    scene = load_scene(PROBLEMS["serving"][0])
    sim = build_sim(scene)
    m = sim.model
    assert m.nq == 7 + 7 * len(scene.objects)  # fingers fixed at 0.04, one free joint per object
    assert m.nu == 2 * 7 and m.neq == len(scene.objects)  # no mimic equality left
    assert sim.joint_names == scene.robot.joints
    kinds = {k: {sim.geom_label[g] for g in np.flatnonzero(sim.geom_kind == k)} for k in GeomKind}
    assert kinds[GeomKind.OBSTACLE] == {"table", "napkins", "bottle"}
    assert kinds[GeomKind.OBJECT] == {"can", "snack", "tipjar"}
    assert {"panda_hand", "panda_leftfinger", "panda_rightfinger", "panda_link7"} == kinds[
        GeomKind.GRIPPER
    ]
    assert "panda_link1" in kinds[GeomKind.ARM]
    # the fingers sit where the planner's kinematics fold them (open, 0.04 m each)
    data = mujoco.MjData(m)
    mujoco.mj_kinematics(m, data)
    fk = fk_model(scene.robot)
    left = link_pose(fk, np.zeros(7), "panda_leftfinger")[:3, 3]
    assert np.allclose(data.body("panda_leftfinger").xpos, left, atol=1e-9)


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_tcp_site_agrees_with_our_forward_kinematics(name):
    assert tcp_agrees(load_scene(PROBLEMS[name][0])) < 1e-6


def test_the_robot_base_pose_is_applied():
    scene = load_scene(PROBLEMS["serving"][0])
    base = Pose.from_rpy((0.3, -0.2, 0.1), (0.0, 0.0, 0.7))
    robot = dataclasses.replace(scene.robot, base=base)
    moved = dataclasses.replace(scene, robot=robot, robots=(robot,))  # the model builds robots
    assert tcp_agrees(moved) < 1e-6


def mesh_scene(urdf, pkgs, objects=()) -> Scene:
    spec = mesh_robot_spec(urdf, pkgs)
    loc = Location("a", Pose((0.6, 0, 0.05)), frozenset())
    table = Box((0.4, 0.4, 0.02))
    from ltlmanip.scene import Obstacle

    return Scene(
        "mesh",
        "",
        None,
        spec,
        (Obstacle("table", table, Pose((0.6, 0, -0.01))),),
        (loc,),
        tuple(objects),
        LocationGraph(("I",), (("I", "a"),)),
        "I",
    )


def test_a_mesh_urdf_with_package_uris_loads(tmp_path):
    urdf, pkgs = write_mesh_robot(tmp_path)
    scene = mesh_scene(urdf, pkgs)
    sim = build_sim(scene)
    assert sum(sim.model.geom_type == mujoco.mjtGeom.mjGEOM_MESH) == 2
    assert tcp_agrees(scene) < 1e-6


def test_meshes_mujoco_cannot_decode_are_converted(tmp_path):
    urdf, pkgs = write_mesh_robot(tmp_path)
    arm = pkgs / "meshbot" / "meshes" / "arm.ply"
    trimesh.creation.box((0.3, 0.05, 0.05)).export(arm)
    urdf.write_text(urdf.read_text().replace("meshes/arm.stl", "meshes/arm.ply"))
    jar = tmp_path / "jar.ply"
    trimesh.creation.cylinder(radius=0.03, height=0.1).export(jar)
    obj = SceneObject("jar", Mesh(jar), "a", Pose((0, 0, 0.02)))
    sim = build_sim(mesh_scene(urdf, pkgs, [obj]))
    assert sum(sim.model.geom_type == mujoco.mjtGeom.mjGEOM_MESH) == 3
    data = mujoco.MjData(sim.model)
    for _ in range(150):  # the converted jar stands on the table where the scene puts it
        mujoco.mj_step(sim.model, data)
    assert np.linalg.norm(data.xpos[sim.objects["jar"].body] - (0.6, 0, 0.05)) < 1e-3


def test_a_missing_mesh_names_the_link_and_where_it_looked(tmp_path):
    urdf, pkgs = write_mesh_robot(tmp_path)
    (pkgs / "meshbot" / "meshes" / "base.stl").unlink()
    with pytest.raises(RobotError, match=r"link 'base': mesh 'package://meshbot/.*not found"):
        build_sim(mesh_scene(urdf, pkgs))


def test_objects_rest_where_the_scene_puts_them():
    scene = load_scene(PROBLEMS["serving"][0])
    sim = build_sim(scene)
    data = mujoco.MjData(sim.model)
    data.qpos[sim.qpos] = data.ctrl[sim.position_actuators] = scene.robot.start
    for _ in range(250):  # half a second, the arm holding its start
        mujoco.mj_step(sim.model, data)
    for obj in scene.objects:
        at = np.array(scene.location(obj.initial).pose.xyz)
        assert np.linalg.norm(data.xpos[sim.objects[obj.name].body] - at) < 1e-3
    assert np.abs(data.qpos[sim.qpos] - scene.robot.start).max() < 1e-3


def test_without_mujoco_the_error_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "mujoco", None)  # what an environment without it does
    with pytest.raises(SimUnavailableError, match=r"pip install 'ltlmanip\[sim\]'"):
        build_sim(load_scene(PROBLEMS["serving"][0]))


def test_two_robots_compile_each_under_its_prefix_at_its_base():
    from _two_arms import two_arm_scene

    scene = two_arm_scene()
    sim = build_sim(scene)
    m = sim.model
    assert [r.name for r in sim.robots] == ["left", "right"]
    assert [r.prefix for r in sim.robots] == ["left/", "right/"]
    assert m.nq == 2 * 7 + 7 * len(scene.objects) and m.nu == 2 * 2 * 7
    assert m.neq == 2 * len(scene.objects)  # a weld per object and robot
    assert set(sim.objects["cupL"].welds) == {"left", "right"}
    left, right = sim.robots
    assert not set(left.qpos) & set(right.qpos)
    assert sim.robot_named("right") is right and sim.qpos is left.qpos
    links = {sim.geom_label[g] for g in np.flatnonzero(sim.geom_robot == 1)}
    assert "right/panda_link7" in links and not any(n.startswith("left/") for n in links)
    data = mujoco.MjData(m)
    rng = np.random.default_rng(1)
    for r in sim.robots:  # each TCP where our FK of that robot (with its base) puts it
        fk = fk_model(scene.robot_named(r.name))
        q = rng.uniform(fk.lower, fk.upper)
        data.qpos[r.qpos] = q
        mujoco.mj_kinematics(m, data)
        assert np.linalg.norm(data.site_xpos[r.tcp_site] - link_pose(fk, q)[:3, 3]) < 1e-6


def test_the_robots_links_touch_each_other_but_not_their_own():
    from _two_arms import two_arm_scene

    from ltlmanip.sim._model import contact_bits

    def touch(a, b) -> bool:
        return bool(a[0] & b[1] or b[0] & a[1])

    left = {role: contact_bits(role, 0, 2) for role in ("arm", "gripper", "held")}
    right = {role: contact_bits(role, 1, 2) for role in ("arm", "gripper", "held")}
    env = contact_bits("env", 0, 2)
    assert not touch(left["arm"], left["gripper"]) and not touch(left["held"], left["gripper"])
    assert touch(left["held"], left["arm"])
    assert all(touch(a, b) for a in left.values() for b in right.values())
    assert all(touch(a, env) for a in (*left.values(), *right.values()))
    assert contact_bits("arm") == (1, 2) and contact_bits("env") == (2, 7)  # one robot as before
    assert build_sim(two_arm_scene()).model.ngeom > 0
