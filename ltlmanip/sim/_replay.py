"""Drive the simulated robots along a plan and judge what happens.

The plan is replayed step by step (:meth:`ltlmanip.plan.Plan.steps`; one action per step
for one robot). Every action of a step starts at the step's start, its trajectory sampled
on the simulation clock and fed to its robot's joint PD actuators; the step lasts until
its slowest action ends, and a robot whose action ended, or that has none in the step,
holds its position. At a grasp's contact waypoint (the one closest to the grasp pose, as
``validate`` finds it) the object is welded to that robot's end effector with its
relative pose at that moment; at a place's contact waypoint the weld is released, and the
placed object must stay where it was released while the gripper retreats (within
``rest_tolerance``: an object the open hand does not clear is carried up by the fingers).
After the last step every robot holds still for ``settle`` seconds, then every object is
measured.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ltlmanip.plan import Plan, PlanAction, PlanStatus
from ltlmanip.robot import RobotModel, link_poses_batch, load_robot_spec
from ltlmanip.scene import Scene
from ltlmanip.sim._build import build_sim
from ltlmanip.sim._contacts import Allowance, ContactLog, supports
from ltlmanip.sim._ends import Arm, object_ends
from ltlmanip.sim._model import Role, SimModel, contact_bits
from ltlmanip.sim._reference import sample
from ltlmanip.sim._report import ActionTrack, PhysicsReport, PhysicsStatus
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
    models: Mapping[str, RobotModel] | None = None,
) -> PhysicsReport:
    """Simulate ``plan`` in ``scene`` with MuJoCo and report tracking, contacts, object poses.

    ``models``: robot name -> its :class:`ltlmanip.robot.RobotModel` (``load_robot_spec``)
    for robots the caller has already loaded, e.g. a motion backend's; ``model`` is the
    scene's first robot's. The others' URDFs are loaded here.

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
    loaded = dict(models or {})
    if model is not None and scene.robot is not None:
        loaded.setdefault(scene.robot.name, model)
    return _Replay(scene, plan, sim, settings, build_time, loaded).run()


@dataclass
class _Motion:
    """One action of the step being simulated, sampled on the step's clock."""

    number: int
    """1-based action number."""
    action: PlanAction
    arm: Arm
    Q: np.ndarray
    """Planned positions at each simulation step. Shape: (n_steps, n_joints)."""
    V: np.ndarray
    """Planned velocities (0 once the action has ended). Shape: (n_steps, n_joints)."""
    switch: int | None
    """Simulation step of the grasp's weld / the place's release (None: a move or hold)."""
    allow: Allowance
    tcp: np.ndarray
    """Simulated TCP position at each step. Shape: (n_steps, 3)."""
    released: int | None = None
    """Body of the object a place released, once released."""
    at: np.ndarray | None = None
    """Position of ``released`` at its release."""
    moved: float = 0.0
    """How far (m) ``released`` moved since its release."""


class _Replay:
    def __init__(
        self,
        scene: Scene,
        plan: Plan,
        sim: SimModel,
        settings: SimSettings,
        build,
        models: Mapping[str, RobotModel],
    ):
        self.mj = require_mujoco()
        self.scene, self.plan, self.sim, self.settings = scene, plan, sim, settings
        self.build_time = build
        self.data = self.mj.MjData(sim.model)
        self.log = ContactLog(sim)
        self.findings: list[str] = []
        self.missed: set[int] = set()
        self.world = World.initial((o.name, o.initial) for o in scene.objects)
        """Where every object should be, stepped at each grasp's and place's contact (a
        missed grasp takes nothing)."""
        self.arms = {}
        for i, r in enumerate(sim.robots):
            spec = scene.robot_named(r.name)
            fk = models.get(r.name) or load_robot_spec(spec)
            first = next(
                (a.trajectory for a in plan.actions if a.robot == r.name and a.trajectory), None
            )
            q = np.asarray(first.positions[0] if first else spec.start, dtype=float)
            self.arms[r.name] = Arm(i, r, fk, q)
        self._supports: dict[tuple[str, str], frozenset[str]] = {}
        self.last: list[tuple[int, PlanAction]] = []
        """The last step simulated: (action number, action) of each of its actions."""

    def run(self) -> PhysicsReport:
        mj, sim, data = self.mj, self.sim, self.data
        for name, obj in sim.objects.items():
            self.set_role(name, "env")
            for weld in obj.welds.values():
                data.eq_active[weld] = 0
        for arm in self.arms.values():
            data.qpos[arm.sim.qpos] = arm.q
            data.ctrl[arm.sim.position_actuators] = arm.q
        mj.mj_forward(sim.model, data)
        t0 = time.perf_counter()
        tracks: list[ActionTrack] = []
        number = 1
        for group in self.plan.steps():
            numbered = list(enumerate(group, start=number))
            number += len(group)
            problems = [(i, a, self.unusable(a)) for i, a in numbered]
            bad = [(i, a, p) for i, a, p in problems if p]
            if bad:
                i, a, problem = bad[0]
                self.findings.append(f"action {i} ({a.kind}): {problem}; replay stopped")
                break
            tracks += self.step(numbered)
        self.settle()
        simulate_time = time.perf_counter() - t0
        objects = object_ends(self.scene, self.sim, self.data, self.world, self.arms)
        return self.report(tuple(tracks), objects, simulate_time)

    def unusable(self, action: PlanAction) -> str | None:
        """Why ``action`` cannot be simulated in this scene (None: it can)."""
        if action.robot not in self.arms:
            return f"unknown robot {action.robot!r}; robots: {', '.join(self.arms)}"
        joints = self.arms[action.robot].sim.joint_names
        names = action.trajectory.joint_names if action.trajectory else ()
        if tuple(names) != joints:
            whose = "the scene's" if len(self.arms) == 1 else f"robot {action.robot}'s"
            return f"trajectory joints {list(names)} are not {whose} planning joints {list(joints)}"
        if action.kind in ("grasp", "place"):
            if action.obj not in self.sim.objects:
                return f"unknown object {action.obj!r}; objects: {', '.join(self.sim.objects)}"
            if action.location not in {loc.name for loc in self.scene.locations}:
                return f"unknown location {action.location!r}"
        return None

    # -- driving --------------------------------------------------------------------------
    def step(self, numbered: list[tuple[int, PlanAction]]) -> list[ActionTrack]:
        """Simulate one joint step: all its actions at once, the other robots holding."""
        sim, data, mj, dt = self.sim, self.data, self.mj, self.settings.timestep
        start = float(data.time)
        duration = max(a.trajectory.duration for _, a in numbered if a.trajectory)
        n = math.ceil(duration / dt - 1e-9)
        s = np.minimum(np.arange(1, n + 1) * dt, duration) if n else np.array([duration])
        motions = [self.motion(i, a, s, n) for i, a in numbered]
        acting = {m.arm.index: (m.number, m.allow) for m in motions}
        for arm in self.arms.values():  # a robot without an action holds its position
            data.ctrl[arm.sim.position_actuators] = arm.q
            data.ctrl[arm.sim.velocity_actuators] = 0.0
        for k in range(n):
            for m in motions:
                if k == m.switch:
                    self.switch(m)
                data.ctrl[m.arm.sim.position_actuators] = m.Q[k]
                data.ctrl[m.arm.sim.velocity_actuators] = m.V[k]
            mj.mj_step(sim.model, data)
            for m in motions:
                m.tcp[k] = data.site_xpos[m.arm.sim.tcp_site]
                if m.released is not None:
                    moved = float(np.linalg.norm(data.xpos[m.released] - m.at))
                    m.moved = max(m.moved, moved)
            self.log.record(data, acting, numbered[0][0], float(data.time))
        for m in motions:
            if m.switch is not None and m.switch >= n:  # contact at the end (or a still step)
                self.switch(m)
        self.last = numbered
        return [self.track(m, start) for m in motions]

    def motion(self, number: int, action: PlanAction, s: np.ndarray, n: int) -> _Motion:
        traj = action.trajectory
        assert traj is not None
        arm = self.arms[action.robot]
        Q, V = sample(traj, s)
        V[s > traj.duration] = 0.0
        tcp = np.empty((n, 3)) if n else self.data.site_xpos[arm.sim.tcp_site][None].copy()
        return _Motion(
            number=number,
            action=action,
            arm=arm,
            Q=Q,
            V=V,
            switch=self.contact_step(arm, action, s),
            allow=self.allowance(action),
            tcp=tcp,
        )

    def track(self, m: _Motion, start: float) -> ActionTrack:
        """How ``m``'s robot followed it; findings of a place that carried its object."""
        action, traj = m.action, m.action.trajectory
        assert traj is not None
        if m.moved > self.settings.rest_tolerance:
            self.findings.append(
                f"action {m.number} (place): the gripper moved {action.obj} "
                f"{m.moved * 1000:.1f} mm after releasing it "
                f"(> {self.settings.rest_tolerance * 1000:.1f} mm)"
            )
        X = link_poses_batch(m.arm.fk, m.Q, compiled=False)[:, :3, 3]
        m.arm.q = m.Q[-1]
        return ActionTrack(
            index=m.number,
            kind=action.kind,
            obj=action.obj,
            location=action.location,
            start=start,
            duration=traj.duration,
            max_error=float(np.linalg.norm(m.tcp - X, axis=1).max()),
            contacts=sum(1 for key in self.log.open if key[0] == m.number),
            missed=m.number in self.missed,
            robot=action.robot,
        )

    def settle(self) -> None:
        sim, data, mj = self.sim, self.data, self.mj
        acting = {self.arms[a.robot].index: (i, self.allowance(a)) for i, a in self.last}
        default = self.last[0][0] if self.last else 1
        for arm in self.arms.values():
            data.ctrl[arm.sim.position_actuators] = arm.q
            data.ctrl[arm.sim.velocity_actuators] = 0.0
        for _ in range(math.ceil(self.settings.settle / self.settings.timestep)):
            mj.mj_step(sim.model, data)
            self.log.record(data, acting, default, float(data.time))

    def contact_step(self, arm: Arm, action: PlanAction, s: np.ndarray) -> int | None:
        """Step at which a grasp welds / a place releases (None for move and hold)."""
        if action.kind not in ("grasp", "place"):
            return None
        traj = action.trajectory
        assert traj is not None and action.obj is not None and action.location is not None
        target = self.scene.location(action.location).pose.matrix() @ self.grasp_pose(action)
        T = link_poses_batch(arm.fk, np.asarray(traj.positions, dtype=float), compiled=False)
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

    def switch(self, m: _Motion) -> None:
        """The contact moment of a grasp (weld, if the object is there) or a place (release)."""
        action, arm = m.action, m.arm
        assert action.obj is not None and action.location is not None
        if action.kind == "grasp":
            T_object_gripper = self.grasp_pose(action)
            miss = self.grasp_miss(arm, action.obj, T_object_gripper)
            if miss <= self.settings.grasp_tolerance:
                self.grasp(arm, action.obj, T_object_gripper)
            else:
                self.missed.add(m.number)
                self.findings.append(
                    f"action {m.number} (grasp): {action.obj} is {miss * 1000:.1f} mm from where "
                    f"the gripper would hold it (> {self.settings.grasp_tolerance * 1000:.1f} "
                    "mm): not grasped"
                )
                return  # the replay's world follows the simulation: nothing was taken
        else:
            m.released = self.sim.objects[action.obj].body
            m.at = self.data.xpos[m.released].copy()
            self.release(arm)
        self.world = self.world.apply(
            action.kind, action.obj, action.location, grasp=action.grasp, robot=action.robot
        )

    def grasp_pose(self, action: PlanAction) -> np.ndarray:
        """``T_object_gripper`` of the grasp ``action`` names (the object's first for None)."""
        assert action.obj is not None
        return self.scene.object(action.obj).grasp_named(action.grasp).pose.matrix()

    def grasp_miss(self, arm: Arm, obj: str, T_object_gripper: np.ndarray) -> float:
        """Distance (m) between ``obj`` and where ``T_object_gripper`` puts it relative to
        ``arm``'s gripper."""
        data, e = self.data, arm.sim.ee_body
        T_world_ee = np.eye(4)
        T_world_ee[:3, :3], T_world_ee[:3, 3] = data.xmat[e].reshape(3, 3), data.xpos[e]
        expected = T_world_ee @ np.linalg.inv(T_object_gripper)
        return float(np.linalg.norm(data.xpos[self.sim.objects[obj].body] - expected[:3, 3]))

    def grasp(self, arm: Arm, obj: str, T_object_gripper: np.ndarray) -> None:
        """Weld ``obj`` (held by ``T_object_gripper``) to ``arm``'s end effector at their
        current relative pose."""
        mj, sim, data = self.mj, self.sim, self.data
        o = sim.objects[obj]
        e, b, weld = arm.sim.ee_body, o.body, o.welds[arm.name]
        R = data.xmat[e].reshape(3, 3)
        inv, rel = np.zeros(4), np.zeros(4)
        mj.mju_negQuat(inv, data.xquat[e])
        mj.mju_mulQuat(rel, inv, data.xquat[b])
        eq = sim.model.eq_data[weld]
        eq[0:3] = 0.0
        eq[3:6] = R.T @ (data.xpos[b] - data.xpos[e])
        eq[6:10] = rel
        eq[10] = 1.0
        data.eq_active[weld] = 1
        self.set_role(obj, "held", arm.index)
        arm.held, arm.held_grasp = obj, T_object_gripper
        self.log.hold(obj, arm.index)

    def release(self, arm: Arm) -> None:
        if arm.held is None:
            return
        obj = arm.held
        self.data.eq_active[self.sim.objects[obj].welds[arm.name]] = 0
        self.set_role(obj, "env")
        arm.held = arm.held_grasp = None
        self.log.hold(obj, None)

    def set_role(self, obj: str, role: Role, robot: int = 0) -> None:
        contype, conaffinity = contact_bits(role, robot, len(self.sim.robots))
        for g in self.sim.objects[obj].geoms:
            self.sim.model.geom_contype[g] = contype
            self.sim.model.geom_conaffinity[g] = conaffinity

    # -- judging --------------------------------------------------------------------------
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
