"""Independent validation of a plan: replay it in the scene, check everything.

Shares nothing with the planner but the scene, the DFA and a collision
checker: the world of every action is rebuilt from the replay (not read from
the plan), every trajectory is re-validated densely, and the word the replay
produces must be accepted by the DFA.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import cast

import numpy as np

from ltlmanip import ltl
from ltlmanip.automaton import Dfa
from ltlmanip.plan._model import Plan, PlanAction, PlanStatus
from ltlmanip.scene import Scene
from ltlmanip.trajectory import (
    LIMIT_TOLERANCE,
    RATE_SUBSAMPLES,
    Points,
    at_times,
    dense,
    dense_path,
)
from ltlmanip.world import Config, MotionBackend, MultiRobotBackend, World, WorldState

START_TOLERANCE = 1e-6
"""Max joint gap (rad / m) between one trajectory's end and the next one's start."""
POSITION_TOLERANCE = 0.005
"""Max distance (m) between the gripper and a grasp/place pose at contact."""
ANGLE_TOLERANCE = 0.05
"""Max rotation (rad) between the gripper and a grasp/place pose at contact."""
REST_TOLERANCE = 1e-6
"""Max |joint velocity| (rad/s or m/s) where the robot must be at rest."""


@dataclass(frozen=True)
class ValidationReport:
    ok: bool
    findings: tuple[str, ...]
    """What failed and where; empty when ``ok``."""
    actions: int
    """Actions replayed."""
    waypoints: int
    """Trajectory points whose motion was checked (densely, between the points too)."""
    accepted: bool
    """The replayed word is accepted by the DFA."""


class _Replay:
    def __init__(self, scene: Scene, dfa, plan: Plan, checkers, formula=None):
        self.scene, self.dfa, self.plan = scene, dfa, plan
        self.checkers: dict[str, MotionBackend] = checkers
        """Robot name -> its backend (empty: the task level only)."""
        self.formula = formula
        self.findings: list[str] = []
        self.world = World.initial((o.name, o.initial) for o in scene.objects)
        """The replay's own world, stepped by each action (never read from the plan)."""
        self.configs: dict[str, Config] = {
            name: tuple(c.start_config) for name, c in checkers.items()
        }
        """Where each robot is (it starts at its start configuration)."""
        self.robot = next(iter(checkers), None)
        """The robot of the action being checked."""
        self.step_world: World = self.world
        """The world at the start of the step being checked."""
        self.step: tuple[PlanAction, ...] = ()
        self.waypoints = 0
        self.clearance = float(plan.options.get("clearance", 0.0))
        """Metres the plan keeps in free motion (plans before it kept none)."""

    def letter(self) -> tuple:
        return self.world.letter(self.scene, self.dfa.propositions)

    def fail(self, where: str, what: str) -> None:
        self.findings.append(f"{where}: {what}")

    @property
    def checker(self) -> MotionBackend | None:
        return self.checkers.get(self.robot) if self.robot is not None else None

    @property
    def q(self) -> Config | None:
        return self.configs.get(self.robot) if self.robot is not None else None

    @q.setter
    def q(self, value: Config) -> None:
        assert self.robot is not None
        self.configs[self.robot] = value

    def run(self) -> ValidationReport:
        letters = [self.letter()]
        i = 0
        several = len(self.plan.robots) > 1
        for step in self.plan.steps():
            self.step_world, self.step = self.world, step
            starts = dict(self.configs)
            for action in step:
                i += 1
                where = f"action {i} ({action.kind})"
                if several:
                    where = f"action {i} ({action.robot} {action.kind}, step {action.step})"
                if not self.known_robot(where, action):
                    continue
                self.robot = action.robot
                self.action(where, action)
            if len(self.checkers) > 1:
                self.robots_apart(step, starts, i)
            letters.append(self.letter())
        state = self.dfa.initial
        run = []
        for letter in letters:
            state = self.dfa.step(state, letter)
            run.append(state)
        accepted = self.dfa.is_accepting(state)
        if self.formula is not None:  # the spec itself, evaluated on the word: no automaton
            holds = ltl.evaluate(self.formula, letters)
            if holds != accepted:
                self.fail(
                    "word",
                    f"the DFA {'accepts' if accepted else 'rejects'} the replayed word but the "
                    f"formula {'holds' if holds else 'does not hold'} on it (a bug in ltlmanip)",
                )
            accepted = accepted and holds
        if not accepted:
            self.fail(
                "word", f"the replayed word ends in DFA state {state}, which is not accepting"
            )
        if tuple(letters) != tuple(tuple(x) for x in self.plan.word):
            self.fail("word", "the plan's word differs from the word of the replay")
        # a lazy DFA numbers its states as it meets them: only a minimal one's run compares
        if isinstance(self.dfa, Dfa) and tuple(run) != tuple(self.plan.dfa_run):
            self.fail(
                "dfa_run",
                f"the plan's DFA run {list(self.plan.dfa_run)} differs from the replay's {run}",
            )
        return ValidationReport(
            ok=not self.findings,
            findings=tuple(self.findings),
            actions=len(self.plan.actions),
            waypoints=self.waypoints,
            accepted=accepted,
        )

    def known_robot(self, where: str, action: PlanAction) -> bool:
        if action.robot in self.plan.robots and (
            not self.checkers or action.robot in self.checkers
        ):
            return True
        self.fail(where, f"unknown robot {action.robot!r}; robots: {', '.join(self.plan.robots)}")
        return False

    def view(self, action: PlanAction, *, after: bool = False) -> WorldState:
        """What ``action``'s robot is checked against, before its contact or ``after`` it.

        Objects rest where the step found them, with two changes that last the whole
        step (they happen at some instant of it): what the step's other actions place
        rests at its new place, and what they grasp rests where it was. The robot holds
        what it held when the step began; after its own contact, a grasp holds the object
        and a place has set it down.
        """
        start = self.step_world
        rest = dict(start.placements)
        for b in self.step:
            if b is not action and b.kind == "place" and b.obj and b.location:
                rest[b.obj] = b.location
        base = start.view(action.robot)
        held, grasp = base.held, base.grasp
        if after and action.kind == "grasp" and action.obj is not None:
            rest.pop(action.obj, None)
            held, grasp = action.obj, action.grasp
        elif after and action.kind == "place" and action.obj and action.location:
            rest[action.obj] = action.location
            held, grasp = None, None
        return WorldState(tuple(sorted(rest.items())), held, grasp)

    def action(self, where: str, action: PlanAction) -> None:
        world = self.world
        resting = tuple(o for o in self.step_world.placements if o[0] != action.obj)
        if action.placements and tuple(sorted(action.placements)) != resting:
            self.fail(where, "the plan's object placements differ from the replay's")
        if action.kind in ("grasp", "place"):
            self.manipulate(where, action)
            return
        problems = world.problems(
            action.kind, action.obj, None, grasp=action.grasp, robot=action.robot
        )
        for problem in problems:
            self.fail(where, problem)
        self.trajectory(where, action, self.view(action))

    def robots_apart(self, step: tuple[PlanAction, ...], starts: dict, last: int) -> None:
        """Every two robots over the whole step, at the union of their dense sample times.

        A robot without an action rests where the step found it; one whose action ends
        early rests at its end. An object a robot grasps or places counts as held by it
        for its whole action (and as resting for the others, :meth:`view`), a superset
        of where it is at any instant. Free motions keep the plan's clearance from each
        other; a grasp/place approach is checked for contact.
        """
        from itertools import combinations

        where = f"step {step[0].step if step[0].step is not None else last}"
        tracks = {}
        for name in sorted(self.checkers):
            mine = [a for a in step if a.robot == name]
            if len(mine) > 1:
                self.fail(where, f"robot {name} has {len(mine)} actions in one step")
                return
            a = mine[0] if mine else None
            traj = a.trajectory if a is not None else None
            if a is not None and traj is not None and traj.timed:
                points = Points.of(traj.times, traj.positions, traj.velocities, traj.accelerations)
                held = (a.obj, a.grasp) if a.kind != "move" and a.obj else None
                margin = self.clearance if a.kind in ("move", "hold") else 0.0
            else:
                q = np.asarray([starts[name]], dtype=float)
                points = Points.of([0.0], q, q * 0, q * 0)
                h = self.step_world.holding(name)
                held = (h.obj, h.grasp) if h else None
                margin = self.clearance
            tracks[name] = (points, held, margin)
        for a_name, b_name in combinations(sorted(tracks), 2):
            pa, held_a, ma = tracks[a_name]
            pb, held_b, mb = tracks[b_name]
            t = np.union1d(np.union1d(dense_path(pa)[0], dense_path(pb)[0]), [0.0])
            qa, qb = at_times(pa, t), at_times(pb, t)
            found = cast(MultiRobotBackend, self.checkers[a_name]).first_robot_contact(
                qa, b_name, qb, held=held_a, held_other=held_b, clearance=min(ma, mb)
            )
            if found is not None:
                self.fail(where, f"t = {t[found.sample]:.3f} s of the step: {found.message}")

    def manipulate(self, where: str, action: PlanAction) -> None:
        obj, loc = action.obj, action.location
        if obj is None or not self.world.knows(obj):
            known = ", ".join(o.name for o in self.scene.objects)
            self.fail(where, f"unknown object {obj!r}; objects: {known}")
            return
        if loc not in {location.name for location in self.scene.locations}:
            self.fail(where, f"unknown location {loc!r}")
            return
        grasps = [g.name for g in self.scene.object(obj).grasps]
        grasp = action.grasp or grasps[0]
        if grasp not in grasps:
            self.fail(where, f"unknown grasp {grasp!r} of {obj!r}; its grasps: {', '.join(grasps)}")
            return
        before, robot = self.world, action.robot
        for problem in before.problems(action.kind, obj, loc, grasp=grasp, robot=robot):
            self.fail(where, problem)
        self.world = before.apply(action.kind, obj, loc, grasp=grasp, robot=robot)
        action = replace(action, grasp=grasp)
        world_in, world_out = self.view(action), self.view(action, after=True)
        contact = (obj, loc, grasp, world_in, world_out)
        self.trajectory(where, action, world_in, contact=contact)

    def trajectory(self, where, action: PlanAction, world: WorldState, contact=None) -> None:
        traj = action.trajectory
        if self.checker is None or self.q is None:
            return
        if traj is None or not traj.positions:
            self.fail(where, "has no trajectory")
            return
        checker = self.checker
        if tuple(traj.joint_names) != tuple(checker.joint_names):
            self.fail(
                where,
                f"trajectory joints {list(traj.joint_names)} are not the planning "
                f"joints {list(checker.joint_names)}",
            )
            return
        if len(traj.times) != len(traj.positions) or any(
            b < a for a, b in zip(traj.times, traj.times[1:], strict=False)
        ):
            self.fail(where, "trajectory times are missing or decrease")
        gap = max(abs(a - b) for a, b in zip(traj.positions[0], self.q, strict=True))
        if gap > START_TOLERANCE:
            self.fail(where, f"starts {gap:.3g} away from where the previous action ended")
        samples = self.executed(where, traj)
        self.within_joint_limits(where, *samples)
        if contact is None:
            self.collision_free(where, samples[1], world, dense=traj.timed)
        else:
            self.controller(where, action.kind, traj, samples, *contact)
        self.waypoints += len(traj.positions)
        self.q = tuple(traj.positions[-1])

    def executed(self, where: str, traj) -> tuple[np.ndarray, np.ndarray]:
        """What the robot executes, densely sampled (times, positions); its velocities and
        accelerations checked on a grid of their own."""
        if not traj.timed:
            self.fail(
                where,
                "has no velocities or accelerations (plan format version 1: piecewise linear, "
                "unbounded acceleration at every corner); re-plan it with this ltlmanip",
            )
            q = np.asarray(traj.positions, dtype=float)  # waypoints: checked edge by edge
            return np.asarray(traj.times, dtype=float), q
        points = Points.of(traj.times, traj.positions, traj.velocities, traj.accelerations)
        if np.any(np.diff(points.t) <= 0):
            self.fail(where, "trajectory times do not increase strictly")
            return points.t[:1], points.q[:1]
        for end, k in (("starts", 0), ("ends", -1)):
            if np.max(np.abs(points.v[k])) > REST_TOLERANCE:
                self.fail(where, f"{end} moving (|v| = {np.max(np.abs(points.v[k])):.3g})")
        self.within_rates(where, dense(points, per_interval=RATE_SUBSAMPLES))
        return dense_path(points)

    def within_rates(self, where: str, samples: Points) -> None:
        """Velocity and acceleration bounds (the scene's scaled limits) on the fine grid."""
        assert self.checker is not None and self.scene.robot is not None
        robot = self.spec()
        bounds = (
            ("velocity", samples.v, self.checker.velocity_limits, robot.velocity_scale),
            ("acceleration", samples.a, self.checker.acceleration_limits, robot.acceleration_scale),
        )
        for what, values, limits, scale in bounds:
            limit = np.asarray(limits) * scale
            ratio = np.abs(values) / limit
            i, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
            if ratio[i, j] > 1 + LIMIT_TOLERANCE:
                self.fail(
                    where,
                    f"t = {samples.t[i]:.3f} s: joint {self.checker.joint_names[j]} {what} "
                    f"{values[i, j]:.4g} exceeds its limit {limit[j]:.4g} "
                    f"({scale:g} x {limits[j]:g})",
                )

    def spec(self):
        """The scene's entry of the robot being checked."""
        if self.robot in self.scene.robot_names:
            return self.scene.robot_named(self.robot)
        return self.scene.robot

    def within_joint_limits(self, where: str, t: np.ndarray, q: np.ndarray) -> None:
        """Samples at times ``t`` with positions ``q`` within the joint limits."""
        assert self.checker is not None
        lo, hi = np.asarray(self.checker.joint_limits, dtype=float).T
        out = (q < lo - 1e-9) | (q > hi + 1e-9)
        if out.any():
            i, j = np.argwhere(out)[0]
            self.fail(
                where,
                f"t = {t[i]:.3f} s: joint {self.checker.joint_names[j]} = "
                f"{q[i, j]:.4f} outside [{lo[j]}, {hi[j]}]",
            )

    def collision_free(self, where: str, Q: np.ndarray, world, *, dense: bool, **allowance):
        """Dense samples checked one by one, or (``dense`` False) a polyline edge by edge.

        Free motion keeps the plan's clearance; a grasp/place approach (an ``allowance``)
        is checked for contact. FCL alone judges (``reference``): nothing of the
        planner's broad phase is used.
        """
        assert self.checker is not None
        allowance["clearance"] = 0.0 if allowance else self.clearance
        allowance["reference"] = True
        if not dense:
            problem = self.checker.check_path(tuple(map(tuple, Q)), world, **allowance)
            if problem:
                self.fail(where, f"collision check failed: {problem}")
            return
        bad = self.checker.first_invalid(Q, world, **allowance)
        if bad is not None:
            why = self.checker.check_path((tuple(Q[bad]),), world, **allowance)
            self.fail(where, f"collision check failed: sample {bad} of {len(Q)}: {why}")

    def controller(self, where, kind, traj, samples, obj, loc, grasp, world_in, world_out) -> None:
        """A grasp/place: reach the grasp pose, stop, then leave with/without the object.

        Up to contact the gripper may touch the object at rest (grasp) or the
        held object its support (place); after contact the other way round.
        """
        t, q = samples
        k, dist, angle = self.contact(traj.positions, obj, loc, grasp)
        if dist > POSITION_TOLERANCE or angle > ANGLE_TOLERANCE:
            self.fail(
                where,
                f"never reaches the pose of grasp {grasp!r} of {obj!r} at {loc!r} "
                f"(closest: {dist * 1000:.1f} mm, {angle:.3f} rad)",
            )
        if traj.timed:
            speed = max(abs(v) for v in traj.velocities[k])
            if speed > REST_TOLERANCE:
                self.fail(where, f"does not stop at the contact (|v| = {speed:.3g})")
            at = np.searchsorted(t, traj.times[k])
            before, after = q[: at + 1], q[at:]
        else:
            before, after = q[: k + 1], q[k:]
        resting_first = kind == "grasp"
        for part, world, resting in (
            (before, world_in, resting_first),
            (after, world_out, not resting_first),
        ):
            allowance = {"touches": obj} if resting else {"support": loc}
            self.collision_free(where, part, world, dense=traj.timed, **allowance)

    def contact(self, positions, obj: str, loc: str, grasp: str) -> tuple[int, float, float]:
        """Waypoint closest to ``grasp`` of ``obj`` at ``loc``: (index, metres, radians)."""
        assert self.checker is not None
        T_object_gripper = self.scene.object(obj).grasp_named(grasp).pose.matrix()
        target = self.scene.location(loc).pose.matrix() @ T_object_gripper
        poses = self.checker.ee_poses(np.asarray(positions, dtype=float))
        dist = np.linalg.norm(poses[:, :3, 3] - target[:3, 3], axis=1)
        cos = (np.einsum("mij,ij->m", poses[:, :3, :3], target[:3, :3]) - 1) / 2
        angle = np.arccos(np.clip(cos, -1.0, 1.0))
        rows = zip(dist.tolist(), angle.tolist(), range(len(dist)), strict=True)
        d, a, i = min(rows, default=(math.inf, math.inf, 0))
        return i, d, a


def validate_plan(
    scene: Scene,
    dfa,
    plan: Plan,
    checker: MotionBackend | Mapping[str, MotionBackend] | None,
    *,
    formula: ltl.Formula | None = None,
) -> ValidationReport:
    """Replay ``plan`` in ``scene``; ``checker`` None checks the task level only.

    ``checker`` is the robot's backend, or for several robots a mapping from each robot
    of ``plan.robots`` to its backend: every robot is then also checked against every
    other one (links and held objects, FCL) at the union of their dense sample times.

    The replayed word must be accepted by ``dfa`` and, given the spec's co-safe
    ``formula``, satisfy it by direct evaluation (no automaton). The plan's DFA run
    is compared with the replay's when ``dfa`` is a minimal :class:`Dfa`.
    """
    if checker is None and plan.status is not PlanStatus.TASK_ONLY:
        raise ValueError("a motion plan needs a collision checker to validate")
    if checker is None:
        checkers: dict[str, MotionBackend] = {}
    elif isinstance(checker, Mapping):
        checkers = dict(checker)
    else:
        checkers = {name: checker for name in plan.robots}
    return _Replay(scene, dfa, plan, checkers, formula).run()
