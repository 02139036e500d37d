"""Drive the simulated arm along a plan and judge what happens.

Each action's trajectory is sampled on the simulation clock and fed to the
joint PD actuators. At a grasp's contact waypoint (the one closest to the
grasp pose, as ``validate`` finds it) the object is welded to the end
effector with its relative pose at that moment; at a place's contact waypoint
the weld is released, and the placed object must stay where it was released
while the gripper retreats (within ``rest_tolerance``: an object the open
hand does not clear is carried up by the fingers). After the last action the
arm holds still for ``settle`` seconds, then every object is measured.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ltlmanip.plan import Plan, PlanAction, PlanStatus
from ltlmanip.robot import RobotModel, link_poses_batch, load_robot_spec
from ltlmanip.scene import Scene
from ltlmanip.sim._build import build_sim
from ltlmanip.sim._contacts import Allowance, ContactLog, supports
from ltlmanip.sim._model import CONTACT_BITS, SimModel
from ltlmanip.sim._reference import sample
from ltlmanip.sim._report import ActionTrack, ObjectEnd, PhysicsReport, PhysicsStatus
from ltlmanip.sim._require import require_mujoco
from ltlmanip.sim._settings import DEFAULT_SETTINGS, SimSettings
from ltlmanip.sim._verdict import findings_of
from ltlmanip.world import World


def replay_plan(
    scene: Scene,
    plan: Plan,
    settings: SimSettings = DEFAULT_SETTINGS,
    *,
    model: RobotModel | None = None,
) -> PhysicsReport:
    """Simulate ``plan`` in ``scene`` with MuJoCo and report tracking, contacts, object poses.

    ``model`` is the scene robot's :class:`ltlmanip.robot.RobotModel` if the caller has
    already loaded it (``load_robot_spec(scene.robot)``, e.g. a motion backend's); without it
    the URDF is loaded here.

    Raises :class:`ltlmanip.errors.SimUnavailableError` without MuJoCo and
    :class:`ltlmanip.errors.PlanFileError` for a plan without trajectories.
    """
    from ltlmanip.errors import PlanFileError

    if plan.status is PlanStatus.TASK_ONLY:
        raise PlanFileError("a task-only plan has no trajectories to simulate")
    for i, action in enumerate(plan.actions, start=1):
        if action.trajectory is None or not action.trajectory.positions:
            raise PlanFileError(f"action {i} ({action.kind}) has no trajectory to simulate")
    t0 = time.perf_counter()
    sim = build_sim(scene, settings)
    build_time = time.perf_counter() - t0
    return _Replay(scene, plan, sim, settings, build_time, model).run()


class _Replay:
    def __init__(
        self,
        scene: Scene,
        plan: Plan,
        sim: SimModel,
        settings: SimSettings,
        build,
        model: RobotModel | None = None,
    ):
        self.mj = require_mujoco()
        self.scene, self.plan, self.sim, self.settings = scene, plan, sim, settings
        self.build_time = build
        robot = scene.robot
        assert robot is not None
        self.robot = model if model is not None else load_robot_spec(robot)
        self.data = self.mj.MjData(sim.model)
        self.log = ContactLog(sim)
        self.findings: list[str] = []
        self.missed: set[int] = set()
        self.world = World.initial((o.name, o.initial) for o in scene.objects)
        """Where every object should be, stepped at each grasp's and place's contact (a
        missed grasp takes nothing)."""
        self.held: str | None = None
        """The object welded to the end effector (a missed grasp welds nothing)."""
        self.held_grasp: np.ndarray | None = None  # T_object_gripper of ``held``
        first = plan.actions[0].trajectory if plan.actions else None
        self.q_last = np.asarray(first.positions[0] if first else robot.start, dtype=float)
        self._supports: dict[tuple[str, str], frozenset[str]] = {}

    def run(self) -> PhysicsReport:
        mj, sim, data = self.mj, self.sim, self.data
        for name, obj in sim.objects.items():
            self.set_role(name, "env")
            data.eq_active[obj.weld] = 0
        data.qpos[sim.qpos] = self.q_last
        data.ctrl[sim.position_actuators] = self.q_last
        mj.mj_forward(sim.model, data)
        t0 = time.perf_counter()
        tracks = []
        for i, action in enumerate(self.plan.actions, start=1):
            problem = self.unusable(action)
            if problem:
                self.findings.append(f"action {i} ({action.kind}): {problem}; replay stopped")
                break
            tracks.append(self.action(i, action))
        self.settle(len(tracks))
        simulate_time = time.perf_counter() - t0
        objects = self.objects()
        return self.report(tuple(tracks), objects, simulate_time)

    def unusable(self, action: PlanAction) -> str | None:
        """Why ``action`` cannot be simulated in this scene (None: it can)."""
        names = action.trajectory.joint_names if action.trajectory else ()
        if tuple(names) != self.sim.joint_names:
            return (
                f"trajectory joints {list(names)} are not the scene's planning joints "
                f"{list(self.sim.joint_names)}"
            )
        if action.kind in ("grasp", "place"):
            if action.obj not in self.sim.objects:
                return f"unknown object {action.obj!r}; objects: {', '.join(self.sim.objects)}"
            if action.location not in {loc.name for loc in self.scene.locations}:
                return f"unknown location {action.location!r}"
        return None

    # -- driving --------------------------------------------------------------------------
    def action(self, index: int, action: PlanAction) -> ActionTrack:
        sim, data, mj, dt = self.sim, self.data, self.mj, self.settings.timestep
        traj = action.trajectory
        assert traj is not None
        start = float(data.time)
        duration = traj.duration
        n = math.ceil(duration / dt - 1e-9)
        s = np.minimum(np.arange(1, n + 1) * dt, duration) if n else np.array([duration])
        Q, V = sample(traj, s)
        X = link_poses_batch(self.robot, Q)[:, :3, 3]
        switch, allow = self.contact_step(action, s), self.allowance(action)
        tcp = np.empty((n, 3)) if n else data.site_xpos[sim.tcp_site][None].copy()
        before = len(self.log.open)
        released, moved = None, 0.0  # a placed object's body and position at its release
        for k in range(n):
            if k == switch:
                self.switch(index, action)
                if action.kind == "place":
                    assert action.obj is not None  # checked before the replay
                    released = self.sim.objects[action.obj].body
                    at = data.xpos[released].copy()
            data.ctrl[sim.position_actuators] = Q[k]
            data.ctrl[sim.velocity_actuators] = V[k]
            mj.mj_step(sim.model, data)
            tcp[k] = data.site_xpos[sim.tcp_site]
            self.log.record(data, index, allow, float(data.time))
            if released is not None:
                moved = max(moved, float(np.linalg.norm(data.xpos[released] - at)))
        if switch is not None and switch >= n:  # contact at the end (or a still action)
            self.switch(index, action)
        if moved > self.settings.rest_tolerance:
            self.findings.append(
                f"action {index} (place): the gripper moved {action.obj} {moved * 1000:.1f} mm "
                f"after releasing it (> {self.settings.rest_tolerance * 1000:.1f} mm)"
            )
        self.q_last = Q[-1]
        return ActionTrack(
            index=index,
            kind=action.kind,
            obj=action.obj,
            location=action.location,
            start=start,
            duration=duration,
            max_error=float(np.linalg.norm(tcp - X, axis=1).max()),
            contacts=len(self.log.open) - before,
            missed=index in self.missed,
        )

    def settle(self, last: int) -> None:
        sim, data, mj = self.sim, self.data, self.mj
        allow = self.allowance(self.plan.actions[last - 1]) if last else Allowance()
        data.ctrl[sim.position_actuators] = self.q_last
        data.ctrl[sim.velocity_actuators] = 0.0
        for _ in range(math.ceil(self.settings.settle / self.settings.timestep)):
            mj.mj_step(sim.model, data)
            self.log.record(data, max(last, 1), allow, float(data.time))

    def contact_step(self, action: PlanAction, s: np.ndarray) -> int | None:
        """Step at which a grasp welds / a place releases (None for move and hold)."""
        if action.kind not in ("grasp", "place"):
            return None
        traj = action.trajectory
        assert traj is not None and action.obj is not None and action.location is not None
        target = self.scene.location(action.location).pose.matrix() @ self.grasp_pose(action)
        T = link_poses_batch(self.robot, np.asarray(traj.positions, dtype=float))
        dist = np.linalg.norm(T[:, :3, 3] - target[:3, 3], axis=1)
        cos = (np.einsum("nij,ij->n", T[:, :3, :3], target[:3, :3]) - 1) / 2
        angle = np.arccos(np.clip(cos, -1.0, 1.0))
        k = min(range(len(dist)), key=lambda i: (dist[i], angle[i]))
        return int(np.searchsorted(s, traj.times[k] - 1e-9))

    def allowance(self, action: PlanAction) -> Allowance:
        obj, loc = action.obj, action.location
        if action.kind not in ("grasp", "place") or obj not in self.sim.objects or loc is None:
            return Allowance()
        assert obj is not None
        key = (obj, loc)
        if key not in self._supports:
            pose = self.scene.location(loc).pose
            self._supports[key] = supports(self.mj, self.sim, obj, pose, self.settings.support_gap)
        return Allowance(obj, self._supports[key])

    def switch(self, index: int, action: PlanAction) -> None:
        """The contact moment of a grasp (weld, if the object is there) or a place (release)."""
        assert action.obj is not None and action.location is not None
        if action.kind == "grasp":
            T_object_gripper = self.grasp_pose(action)
            miss = self.grasp_miss(action.obj, T_object_gripper)
            if miss <= self.settings.grasp_tolerance:
                self.grasp(action.obj, T_object_gripper)
            else:
                self.missed.add(index)
                self.findings.append(
                    f"action {index} (grasp): {action.obj} is {miss * 1000:.1f} mm from where the "
                    f"gripper would hold it (> {self.settings.grasp_tolerance * 1000:.1f} mm): "
                    "not grasped"
                )
                return  # the replay's world follows the simulation: nothing was taken
        else:
            self.release()
        self.world = self.world.apply(action.kind, action.obj, action.location, grasp=action.grasp)

    def grasp_pose(self, action: PlanAction) -> np.ndarray:
        """``T_object_gripper`` of the grasp ``action`` names (the object's first for None)."""
        assert action.obj is not None
        return self.scene.object(action.obj).grasp_named(action.grasp).pose.matrix()

    def grasp_miss(self, obj: str, T_object_gripper: np.ndarray) -> float:
        """Distance (m) between ``obj`` and where ``T_object_gripper`` puts it relative to the
        gripper."""
        data, e = self.data, self.sim.ee_body
        T_world_ee = np.eye(4)
        T_world_ee[:3, :3], T_world_ee[:3, 3] = data.xmat[e].reshape(3, 3), data.xpos[e]
        expected = T_world_ee @ np.linalg.inv(T_object_gripper)
        return float(np.linalg.norm(data.xpos[self.sim.objects[obj].body] - expected[:3, 3]))

    def grasp(self, obj: str, T_object_gripper: np.ndarray) -> None:
        """Weld ``obj`` (held by ``T_object_gripper``) to the end effector at their current
        relative pose."""
        mj, sim, data = self.mj, self.sim, self.data
        o = sim.objects[obj]
        e, b = sim.ee_body, o.body
        R = data.xmat[e].reshape(3, 3)
        inv, rel = np.zeros(4), np.zeros(4)
        mj.mju_negQuat(inv, data.xquat[e])
        mj.mju_mulQuat(rel, inv, data.xquat[b])
        eq = sim.model.eq_data[o.weld]
        eq[0:3] = 0.0
        eq[3:6] = R.T @ (data.xpos[b] - data.xpos[e])
        eq[6:10] = rel
        eq[10] = 1.0
        data.eq_active[o.weld] = 1
        self.set_role(obj, "held")
        self.held, self.held_grasp = obj, T_object_gripper
        self.log.hold(obj)

    def release(self) -> None:
        if self.held is None:
            return
        o = self.sim.objects[self.held]
        self.data.eq_active[o.weld] = 0
        self.set_role(self.held, "env")
        self.held = self.held_grasp = None
        self.log.hold(None)

    def set_role(self, obj: str, role: str) -> None:
        contype, conaffinity = CONTACT_BITS[role]
        for g in self.sim.objects[obj].geoms:
            self.sim.model.geom_contype[g] = contype
            self.sim.model.geom_conaffinity[g] = conaffinity

    # -- judging --------------------------------------------------------------------------
    def objects(self) -> tuple[ObjectEnd, ...]:
        data, out = self.data, []
        ee = link_poses_batch(self.robot, self.q_last[None])[0]
        geoms = [g for gs in self.sim.obstacle_geoms.values() for g in gs]
        floor = min(
            (data.geom_xpos[g, 2] - self.sim.model.geom_rbound[g] for g in geoms), default=0.0
        )
        resting = self.world.resting
        for obj in self.scene.objects:
            holding = self.world.holder(obj.name)
            if obj.name == self.held and self.held_grasp is not None:
                planned, loc = ee @ np.linalg.inv(self.held_grasp), None
            elif holding is not None or obj.name not in resting:
                T_object_gripper = obj.grasp_named(holding.grasp if holding else None).pose
                planned, loc = ee @ np.linalg.inv(T_object_gripper.matrix()), None
            else:
                loc = resting[obj.name]
                planned = self.scene.location(loc).pose.matrix()
            body = self.sim.objects[obj.name].body
            pos = data.xpos[body].copy()
            z = data.xmat[body].reshape(3, 3)[:, 2]
            tilt = math.acos(max(-1.0, min(1.0, float(z @ planned[:3, 2]))))
            out.append(
                ObjectEnd(
                    name=obj.name,
                    location=loc,
                    planned=_xyz(planned[:3, 3]),
                    simulated=_xyz(pos),
                    error=float(np.linalg.norm(pos - planned[:3, 3])),
                    tilt=tilt,
                    fell=bool(pos[2] < floor),
                )
            )
        return tuple(out)

    def report(self, tracks, objects, simulate_time: float) -> PhysicsReport:
        st = self.settings
        contacts = self.log.contacts()
        findings = [*self.findings, *findings_of(st, tracks, contacts, objects)]
        status = PhysicsStatus.FAILED if findings else PhysicsStatus.PASSED
        return PhysicsReport(
            status=status,
            actions=tracks,
            contacts=contacts,
            objects=objects,
            findings=tuple(findings),
            settings=st,
            sim_time=float(self.data.time),
            steps=round(self.data.time / st.timestep),
            build_time=self.build_time,
            simulate_time=simulate_time,
            engine=f"MuJoCo {self.mj.__version__}",
        )


def _xyz(v) -> tuple[float, float, float]:
    return float(v[0]), float(v[1]), float(v[2])
