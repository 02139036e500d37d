"""Scene -> MuJoCo model: each robot through MuJoCo's URDF compiler, obstacles, free objects.

Non-planning joints (fingers, say) are fixed at their scene values, as the
planner's kinematics fold them; every planning joint gets a position and a
velocity actuator (a PD controller); the arms' links are gravity-compensated
(the controller's job on a real arm) while objects fall freely. With several
robots each is compiled on its own and attached under the prefix ``name/`` (its
links, joints and geoms are then called ``left/panda_link7``, say).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ltlmanip.errors import RobotError, SceneError
from ltlmanip.robot import read_mesh
from ltlmanip.scene import Box, Cylinder, Geometry, Mesh, RobotSpec, Scene, Sphere
from ltlmanip.sim._joints import check_joints, fix_joints
from ltlmanip.sim._model import (
    MAX_ROBOTS,
    GeomKind,
    Role,
    SimModel,
    SimObject,
    SimRobot,
    contact_bits,
)
from ltlmanip.sim._require import require_mujoco
from ltlmanip.sim._settings import DEFAULT_SETTINGS, SimSettings
from ltlmanip.sim._urdf import NATIVE_MESHES, prepare_urdf

TCP_SITE = "ltlmanip:tcp"


@dataclass
class _Part:
    """One robot's spec before it joins the scene's, and what its geoms are."""

    robot: RobotSpec
    prefix: str
    spec: object
    """Its ``mujoco.MjSpec``."""
    kinds: dict[str, GeomKind]
    """Unprefixed geom name -> ARM or GRIPPER."""
    labels: dict[str, str]
    """Unprefixed geom name -> unprefixed link name."""


def build_sim(scene: Scene, settings: SimSettings = DEFAULT_SETTINGS) -> SimModel:
    """Compile ``scene`` into a :class:`SimModel`; errors name the file and what is wrong."""
    mj = require_mujoco()
    where = scene.path or scene.name
    if not scene.robots:
        raise SceneError(where, "robot", "a physics replay needs a robot")
    n = len(scene.robots)
    if n > MAX_ROBOTS:
        raise SceneError(where, "robots", f"a physics replay takes at most {MAX_ROBOTS} robots")
    parts = [
        _robot_part(mj, robot, "" if n == 1 else f"{robot.name}/", i, n, settings)
        for i, robot in enumerate(scene.robots)
    ]
    spec = _scene_spec(mj, parts)
    kinds: dict[str, GeomKind] = {}
    labels: dict[str, str] = {}
    for part in parts:
        p = part.prefix
        kinds.update({p + g: k for g, k in part.kinds.items()})
        labels.update({p + g: p + link for g, link in part.labels.items()})
        for name in part.robot.joints:
            _add_servo(mj, spec, f"pos:{p}{name}", p + name, bias=(0.0, -1.0, 0.0))
            _add_servo(mj, spec, f"vel:{p}{name}", p + name, bias=(0.0, 0.0, -1.0))
    for ob in scene.obstacles:
        geom = _add_geom(mj, spec, spec.worldbody, f"obstacle:{ob.name}", ob.geometry)
        geom.pos, geom.quat = list(ob.pose.xyz), list(ob.pose.quat)
        geom.contype, geom.conaffinity = contact_bits("env", n_robots=n)
        geom.rgba = [*ob.color, 1.0]
        kinds[geom.name], labels[geom.name] = GeomKind.OBSTACLE, ob.name
    for obj in scene.objects:
        pose = scene.location(obj.initial).pose
        body = spec.worldbody.add_body(name=f"object:{obj.name}", pos=list(pose.xyz))
        body.quat = list(pose.quat)
        body.add_freejoint(name=f"object:{obj.name}")
        geom = _add_geom(mj, spec, body, f"object:{obj.name}", obj.geometry)
        geom.contype, geom.conaffinity = contact_bits("env", n_robots=n)
        geom.rgba = [*obj.color, 1.0]
        kinds[geom.name], labels[geom.name] = GeomKind.OBJECT, obj.name
        for part in parts:
            _add_weld(mj, spec, part, body.name, _weld_name(part, obj.name), settings)
    spec.option.timestep = settings.timestep
    spec.option.integrator = mj.mjtIntegrator.mjINT_IMPLICITFAST
    try:
        model = spec.compile()
    except ValueError as err:
        urdfs = ", ".join(str(r.urdf) for r in scene.robots)
        raise RobotError(f"{urdfs}: MuJoCo cannot compile the scene: {err}") from None
    sim = _index(mj, model, scene, parts, kinds, labels)
    _tune(mj, sim, scene, settings)
    return sim


def _robot_part(
    mj, robot: RobotSpec, prefix: str, index: int, n_robots: int, settings: SimSettings
) -> _Part:
    """``robot``'s URDF compiled as a spec of its own: joints folded, bits set, TCP site."""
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
        role: Role = "gripper" if body.name in gripper else "arm"
        for geom in body.geoms:
            geom.contype, geom.conaffinity = contact_bits(role, index, n_robots)
            geom.name = geom.name or f"{body.name}:{len(kinds)}"
            kinds[geom.name] = GeomKind.GRIPPER if role == "gripper" else GeomKind.ARM
            labels[geom.name] = body.name
    spec.body(robot.ee_link).add_site(name=TCP_SITE)
    for name in robot.joints:
        joint = spec.joint(name)
        if joint.armature == 0:
            joint.armature = settings.armature
    return _Part(robot=robot, prefix=prefix, spec=spec, kinds=kinds, labels=labels)


def _scene_spec(mj, parts: list[_Part]):
    """The spec the scene is built in: the robot's own for one robot; else a new one with
    every robot attached under its prefix (its base pose is its root body's)."""
    if len(parts) == 1:
        return parts[0].spec
    spec = mj.MjSpec()
    for part in parts:
        spec.attach(part.spec, prefix=part.prefix, frame=spec.worldbody.add_frame())
    return spec


def _weld_name(part: _Part, obj: str) -> str:
    return f"weld:{part.prefix}{obj}"


def _add_weld(mj, spec, part: _Part, body: str, name: str, settings: SimSettings) -> None:
    """An inactive weld of ``body`` to the robot's end effector (pose set at the grasp)."""
    weld = spec.add_equality(
        name=name,
        type=mj.mjtEq.mjEQ_WELD,
        objtype=mj.mjtObj.mjOBJ_BODY,
        name1=part.prefix + part.robot.ee_link,
        name2=body,
        active=False,
        solref=[2 * settings.timestep, 1.0],
    )
    data = [0.0] * len(weld.data)  # anchor, relative pose (set at the grasp), torquescale
    data[6] = data[10] = 1.0
    weld.data = data


def _tune(mj, sim: SimModel, scene: Scene, settings: SimSettings) -> None:
    """PD gains from each joint's inertia at the robots' starts: every loop has the same
    bandwidth."""
    model = sim.model
    data = mj.MjData(model)
    for r in sim.robots:
        data.qpos[r.qpos] = scene.robot_named(r.name).start
    mj.mj_forward(model, data)
    w = 2 * math.pi * settings.bandwidth
    for r in sim.robots:
        for j, dof in enumerate(r.dof.tolist()):
            unit, column = np.zeros(model.nv), np.zeros(model.nv)
            unit[dof] = 1.0
            mj.mj_mulM(model, data, column, unit)
            kp, kv = column[dof] * w * w, 2 * settings.damping_ratio * column[dof] * w
            p, v = r.position_actuators[j], r.velocity_actuators[j]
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


def _index(mj, model, scene: Scene, parts: list[_Part], kinds: dict, labels: dict) -> SimModel:
    def jid(name: str) -> int:
        return mj.mj_name2id(model, mj.mjtObj.mjOBJ_JOINT, name)

    def aid(name: str) -> int:
        return mj.mj_name2id(model, mj.mjtObj.mjOBJ_ACTUATOR, name)

    def oid(kind, name: str) -> int:
        return mj.mj_name2id(model, kind, name)

    geom_names = [model.geom(i).name for i in range(model.ngeom)]
    geom_kind = np.array([kinds.get(n, GeomKind.ARM) for n in geom_names], dtype=int)
    geom_label = tuple(labels.get(n, n) for n in geom_names)
    robots = []
    for part in parts:
        p, joints = part.prefix, part.robot.joints
        robots.append(
            SimRobot(
                name=part.robot.name,
                prefix=p,
                joint_names=tuple(joints),
                qpos=np.array([model.jnt_qposadr[jid(p + n)] for n in joints], dtype=int),
                dof=np.array([model.jnt_dofadr[jid(p + n)] for n in joints], dtype=int),
                position_actuators=np.array([aid(f"pos:{p}{n}") for n in joints], dtype=int),
                velocity_actuators=np.array([aid(f"vel:{p}{n}") for n in joints], dtype=int),
                tcp_site=oid(mj.mjtObj.mjOBJ_SITE, p + TCP_SITE),
                ee_body=oid(mj.mjtObj.mjOBJ_BODY, p + part.robot.ee_link),
            )
        )
    owner = {p.prefix + g: i for i, p in enumerate(parts) for g in p.kinds}
    geom_robot = np.array([owner.get(n, -1) for n in geom_names], dtype=int)
    objects = {}
    for obj in scene.objects:
        body = oid(mj.mjtObj.mjOBJ_BODY, f"object:{obj.name}")
        geoms = tuple(int(g) for g in np.flatnonzero(model.geom_bodyid == body))
        objects[obj.name] = SimObject(
            name=obj.name,
            body=body,
            qpos=int(model.jnt_qposadr[jid(f"object:{obj.name}")]),
            geoms=geoms,
            welds={
                part.robot.name: oid(mj.mjtObj.mjOBJ_EQUALITY, _weld_name(part, obj.name))
                for part in parts
            },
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
        robots=tuple(robots),
        objects=objects,
        geom_kind=geom_kind,
        geom_label=geom_label,
        geom_robot=geom_robot,
        obstacle_geoms=obstacle_geoms,
    )
