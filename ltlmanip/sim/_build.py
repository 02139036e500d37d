"""Scene -> MuJoCo model: the robot through MuJoCo's URDF compiler, obstacles, free objects.

Non-planning joints (fingers, say) are fixed at their scene values, as the
planner's kinematics fold them; every planning joint gets a position and a
velocity actuator (a PD controller); the arm's links are gravity-compensated
(the controller's job on a real arm) while objects fall freely.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ltlmanip.errors import RobotError, SceneError
from ltlmanip.robot import read_mesh
from ltlmanip.scene import Box, Cylinder, Geometry, Mesh, RobotSpec, Scene, Sphere
from ltlmanip.sim._joints import check_joints, fix_joints
from ltlmanip.sim._model import CONTACT_BITS, GeomKind, SimModel, SimObject
from ltlmanip.sim._require import require_mujoco
from ltlmanip.sim._settings import DEFAULT_SETTINGS, SimSettings
from ltlmanip.sim._urdf import NATIVE_MESHES, prepare_urdf

TCP_SITE = "ltlmanip:tcp"


def build_sim(scene: Scene, settings: SimSettings = DEFAULT_SETTINGS) -> SimModel:
    """Compile ``scene`` into a :class:`SimModel`; errors name the file and what is wrong."""
    mj = require_mujoco()
    if scene.robot is None:
        raise SceneError(scene.path or scene.name, "robot", "a physics replay needs a robot")
    robot = scene.robot
    urdf = prepare_urdf(robot)
    try:
        spec = mj.MjSpec.from_string(urdf.text)
    except ValueError as err:
        raise RobotError(f"{robot.urdf}: MuJoCo cannot read the URDF: {err}") from None
    _convert_meshes(mj, spec)
    check_joints(spec, robot)
    fix_joints(mj, spec, robot, urdf.mimic)
    robot_bodies = [b for b in spec.bodies if b.name != "world"]
    if robot.ee_link not in {b.name for b in robot_bodies}:
        raise RobotError(f"{robot.urdf}: ee_link {robot.ee_link!r} is not a link of the URDF")
    root = spec.worldbody.first_body()
    root.pos, root.quat = list(robot.base.xyz), list(robot.base.quat)
    gripper = _rigid_group(spec, robot.ee_link)
    kinds: dict[str, GeomKind] = {}
    labels: dict[str, str] = {}
    for body in robot_bodies:
        body.gravcomp = 1.0 if settings.gravity_compensation else 0.0
        role = "gripper" if body.name in gripper else "arm"
        for geom in body.geoms:
            geom.contype, geom.conaffinity = CONTACT_BITS[role]
            geom.name = geom.name or f"{body.name}:{len(kinds)}"
            kinds[geom.name] = GeomKind.GRIPPER if role == "gripper" else GeomKind.ARM
            labels[geom.name] = body.name
    spec.body(robot.ee_link).add_site(name=TCP_SITE)
    for name in robot.joints:
        joint = spec.joint(name)
        if joint.armature == 0:
            joint.armature = settings.armature
        _add_servo(mj, spec, f"pos:{name}", name, bias=(0.0, -1.0, 0.0))
        _add_servo(mj, spec, f"vel:{name}", name, bias=(0.0, 0.0, -1.0))
    for ob in scene.obstacles:
        geom = _add_geom(mj, spec, spec.worldbody, f"obstacle:{ob.name}", ob.geometry)
        geom.pos, geom.quat = list(ob.pose.xyz), list(ob.pose.quat)
        geom.contype, geom.conaffinity = CONTACT_BITS["env"]
        geom.rgba = [*ob.color, 1.0]
        kinds[geom.name], labels[geom.name] = GeomKind.OBSTACLE, ob.name
    for obj in scene.objects:
        pose = scene.location(obj.initial).pose
        body = spec.worldbody.add_body(name=f"object:{obj.name}", pos=list(pose.xyz))
        body.quat = list(pose.quat)
        body.add_freejoint(name=f"object:{obj.name}")
        geom = _add_geom(mj, spec, body, f"object:{obj.name}", obj.geometry)
        geom.contype, geom.conaffinity = CONTACT_BITS["env"]
        geom.rgba = [*obj.color, 1.0]
        kinds[geom.name], labels[geom.name] = GeomKind.OBJECT, obj.name
        weld = spec.add_equality(
            name=f"weld:{obj.name}",
            type=mj.mjtEq.mjEQ_WELD,
            objtype=mj.mjtObj.mjOBJ_BODY,
            name1=robot.ee_link,
            name2=body.name,
            active=False,
            solref=[2 * settings.timestep, 1.0],
        )
        data = [0.0] * len(weld.data)  # anchor, relative pose (set at the grasp), torquescale
        data[6] = data[10] = 1.0
        weld.data = data
    spec.option.timestep = settings.timestep
    spec.option.integrator = mj.mjtIntegrator.mjINT_IMPLICITFAST
    try:
        model = spec.compile()
    except ValueError as err:
        raise RobotError(f"{robot.urdf}: MuJoCo cannot compile the scene: {err}") from None
    sim = _index(mj, model, scene, robot, kinds, labels)
    _tune(mj, sim, robot.start, settings)
    return sim


def _tune(mj, sim: SimModel, start, settings: SimSettings) -> None:
    """PD gains from each joint's inertia at ``start``: every loop has the same bandwidth."""
    model = sim.model
    data = mj.MjData(model)
    data.qpos[sim.qpos] = start
    mj.mj_forward(model, data)
    w = 2 * math.pi * settings.bandwidth
    for j, dof in enumerate(sim.dof.tolist()):
        unit, column = np.zeros(model.nv), np.zeros(model.nv)
        unit[dof] = 1.0
        mj.mj_mulM(model, data, column, unit)
        kp, kv = column[dof] * w * w, 2 * settings.damping_ratio * column[dof] * w
        p, v = sim.position_actuators[j], sim.velocity_actuators[j]
        model.actuator_gainprm[p, 0], model.actuator_biasprm[p, 1] = kp, -kp
        model.actuator_gainprm[v, 0], model.actuator_biasprm[v, 2] = kv, -kv


def _add_servo(mj, spec, name: str, joint: str, bias: tuple[float, float, float]) -> None:
    """A joint actuator ``gain * ctrl + bias · (1, q, qdot)``; gains are set by :func:`_tune`."""
    act = spec.add_actuator(name=name, target=joint, trntype=mj.mjtTrn.mjTRN_JOINT)
    act.gaintype, act.biastype = mj.mjtGain.mjGAIN_FIXED, mj.mjtBias.mjBIAS_AFFINE
    act.gainprm = [1.0] + [0.0] * (len(act.gainprm) - 1)
    act.biasprm = [*bias] + [0.0] * (len(act.biasprm) - 3)


def _rigid_group(spec, link: str) -> set[str]:
    """Bodies rigidly attached to ``link`` (no joint between them), ``link`` included."""
    top = spec.body(link)
    while not top.joints and top.parent is not None and top.parent.name != "world":
        top = top.parent
    group, stack = set(), [top]
    while stack:
        body = stack.pop()
        group.add(body.name)
        stack.extend(child for child in body.bodies if not child.joints)
    return group


def _convert_meshes(mj, spec) -> None:
    """Meshes MuJoCo cannot decode (DAE, PLY, ...) become vertex lists read by trimesh."""
    for mesh in spec.meshes:
        if mesh.file and Path(mesh.file).suffix.lower() not in NATIVE_MESHES:
            verts, faces = read_mesh(Path(mesh.file))
            mesh.file = ""
            mesh.uservert = verts.ravel().tolist()
            mesh.userface = faces.ravel().tolist()


def _add_geom(mj, spec, body, name: str, geometry: Geometry):
    T = mj.mjtGeom
    if isinstance(geometry, Box):
        return body.add_geom(name=name, type=T.mjGEOM_BOX, size=[s / 2 for s in geometry.size])
    if isinstance(geometry, Cylinder):
        size = [geometry.radius, geometry.length / 2, 0]
        return body.add_geom(name=name, type=T.mjGEOM_CYLINDER, size=size)
    if isinstance(geometry, Sphere):
        return body.add_geom(name=name, type=T.mjGEOM_SPHERE, size=[geometry.radius, 0, 0])
    assert isinstance(geometry, Mesh)
    mesh = spec.add_mesh(name=f"mesh:{name}", scale=list(geometry.scale))
    if geometry.path.suffix.lower() in NATIVE_MESHES:
        mesh.file = str(geometry.path)
    else:
        verts, faces = read_mesh(geometry.path)
        mesh.uservert, mesh.userface = verts.ravel().tolist(), faces.ravel().tolist()
    return body.add_geom(name=name, type=T.mjGEOM_MESH, meshname=mesh.name)


def _index(mj, model, scene: Scene, robot: RobotSpec, kinds: dict, labels: dict) -> SimModel:
    def jid(name: str) -> int:
        return mj.mj_name2id(model, mj.mjtObj.mjOBJ_JOINT, name)

    def aid(name: str) -> int:
        return mj.mj_name2id(model, mj.mjtObj.mjOBJ_ACTUATOR, name)

    geom_names = [model.geom(i).name for i in range(model.ngeom)]
    geom_kind = np.array([kinds.get(n, GeomKind.ARM) for n in geom_names], dtype=int)
    geom_label = tuple(labels.get(n, n) for n in geom_names)
    objects = {}
    for obj in scene.objects:
        body = mj.mj_name2id(model, mj.mjtObj.mjOBJ_BODY, f"object:{obj.name}")
        geoms = tuple(int(g) for g in np.flatnonzero(model.geom_bodyid == body))
        objects[obj.name] = SimObject(
            name=obj.name,
            body=body,
            qpos=int(model.jnt_qposadr[jid(f"object:{obj.name}")]),
            geoms=geoms,
            weld=mj.mj_name2id(model, mj.mjtObj.mjOBJ_EQUALITY, f"weld:{obj.name}"),
        )
    obstacle_geoms = {
        ob.name: tuple(
            i
            for i, n in enumerate(geom_names)
            if kinds.get(n) == GeomKind.OBSTACLE and labels[n] == ob.name
        )
        for ob in scene.obstacles
    }
    return SimModel(
        model=model,
        joint_names=tuple(robot.joints),
        qpos=np.array([model.jnt_qposadr[jid(n)] for n in robot.joints], dtype=int),
        dof=np.array([model.jnt_dofadr[jid(n)] for n in robot.joints], dtype=int),
        position_actuators=np.array([aid(f"pos:{n}") for n in robot.joints], dtype=int),
        velocity_actuators=np.array([aid(f"vel:{n}") for n in robot.joints], dtype=int),
        tcp_site=mj.mj_name2id(model, mj.mjtObj.mjOBJ_SITE, TCP_SITE),
        ee_body=mj.mj_name2id(model, mj.mjtObj.mjOBJ_BODY, robot.ee_link),
        objects=objects,
        geom_kind=geom_kind,
        geom_label=geom_label,
        obstacle_geoms=obstacle_geoms,
    )
