"""A plan laid out on one clock: what the robots, the objects and the DFA do at time t.

Pure (numpy only): the viewer samples a :class:`Timeline` and draws the
:class:`Moment` it gets; tests check the sampling without a browser. The plan runs step
by step (:meth:`~ltlmanip.plan.Plan.steps`, one action per step for one robot), each
step starting at its :meth:`~ltlmanip.plan.Plan.step_starts` entry; every action of a
step starts with it, and a robot without an action in it, or whose action has ended,
rests where it is.
"""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass

import numpy as np

from ltlmanip.errors import UnknownNameError
from ltlmanip.plan import Plan, PlanAction
from ltlmanip.scene import SOLE_ROBOT, Scene

MIN_ACTION_TIME = 0.5
"""Seconds shown for a step without motion (task-only plans, instant grasps)."""
FINAL_DWELL = 1.0
"""Seconds the end state stays on screen before playback loops."""


@dataclass(frozen=True)
class Moment:
    """The state of the world at one instant of the plan."""

    time: float
    """Seconds from the start of the plan."""
    step: int
    """Index of the step under way; the number of steps once the plan is done."""
    action: int
    """Index of the (first) action of the step under way; ``len(actions)`` once done."""
    configs: tuple[tuple[float, ...], ...]
    """Each robot's configuration over its planning joints (``RobotSpec.joints``), in
    :attr:`Timeline.robots` order."""
    held_by: tuple[str | None, ...]
    """Per robot (same order): the object travelling with its gripper, if any."""
    grasps: tuple[str | None, ...]
    """Per robot: the name of the grasp its held object is held by (None: the first)."""
    resting: tuple[tuple[str, str], ...]
    """(object, location) of every object resting somewhere, sorted."""
    dfa_state: int
    """DFA state reached so far (``dfa_run`` entry); -1 if the plan has no run."""
    letter: tuple[str, ...]
    """Propositions true now (the word's letter reached so far)."""

    @property
    def config(self) -> tuple[float, ...]:
        """The first robot's configuration (the only one of a one-robot scene)."""
        return self.configs[0] if self.configs else ()

    @property
    def held(self) -> str | None:
        """What the first robot holds."""
        return self.held_by[0] if self.held_by else None

    @property
    def grasp(self) -> str | None:
        """The grasp of what the first robot holds."""
        return self.grasps[0] if self.grasps else None


@dataclass(frozen=True)
class _Step:
    start: float
    duration: float
    first: int
    """Index of its first action."""
    times: tuple[np.ndarray, ...]
    """Per robot: its waypoint times from the step's start. Shape: (n_waypoints,)."""
    configs: tuple[np.ndarray, ...]
    """Per robot: its configurations. Shape: (n_waypoints, n_joints)."""
    held_by: tuple[str | None, ...]
    grasps: tuple[str | None, ...]
    resting: tuple[tuple[str, str], ...]


class Timeline:
    """Samples a plan (or just a scene) at any time in ``[0, duration]``."""

    def __init__(self, scene: Scene, plan: Plan | None = None):
        if plan is not None:
            check_plan_fits(scene, plan)
        self.scene = scene
        self.plan = plan
        self.actions: tuple[PlanAction, ...] = plan.actions if plan else ()
        self.robots: tuple[str, ...] = scene.robot_names or (
            plan.robots if plan is not None else (SOLE_ROBOT,)
        )
        """The robots drawn, in scene order (the plan's when the scene has none)."""
        specs = {r.name: r for r in scene.robots}
        joints = {r: specs[r].joints if r in specs else () for r in self.robots}
        q = {r: np.array(specs[r].start if r in specs else (), dtype=float) for r in self.robots}
        resting = {o.name: o.initial for o in scene.objects}
        held: dict[str, tuple[str | None, str | None]] = {r: (None, None) for r in self.robots}
        self._steps: list[_Step] = []
        self.step_of: tuple[int, ...] = ()
        """The step index of each action."""
        groups = plan.steps() if plan is not None else ()
        starts = plan.step_starts() if plan is not None else (0.0,)
        t, first, of = 0.0, 0, []
        for k, group in enumerate(groups):
            duration = max(starts[k + 1] - starts[k], MIN_ACTION_TIME)
            step, q, resting, held = self._step(group, t, duration, first, q, joints, resting, held)
            self._steps.append(step)
            of += [k] * len(group)
            t += duration
            first += len(group)
        self.step_of = tuple(of)
        self._starts = [s.start for s in self._steps]
        self.plan_duration = t
        self._final = _Step(
            start=t,
            duration=FINAL_DWELL,
            first=len(self.actions),
            times=tuple(np.zeros(1) for _ in self.robots),
            configs=tuple(q[r][None, :] for r in self.robots),
            held_by=tuple(held[r][0] for r in self.robots),
            grasps=tuple(held[r][1] for r in self.robots),
            resting=_sorted(resting),
        )
        self.duration = t + (FINAL_DWELL if self.actions else 0.0)

    def _step(self, group, t, duration, first, q, joints, resting, held):
        """The step of ``group`` starting at ``t``, and the (configurations, resting,
        held) it ends with."""
        times, configs = {}, {}
        for r in self.robots:
            times[r], configs[r] = np.zeros(1), q[r][None, :]
        for action in group:
            if action.robot in configs:
                times[action.robot], configs[action.robot] = _path(
                    action, q[action.robot], joints[action.robot]
                )
        during, resting_during = _objects_during(group, resting, held)
        step = _Step(
            start=t,
            duration=duration,
            first=first,
            times=tuple(times[r] for r in self.robots),
            configs=tuple(configs[r] for r in self.robots),
            held_by=tuple(during[r][0] for r in self.robots),
            grasps=tuple(during[r][1] for r in self.robots),
            resting=_sorted(resting_during),
        )
        after, held_after = dict(resting_during), dict(during)
        for action in group:
            if action.obj is None or action.robot not in held_after:
                continue
            if action.kind == "grasp":
                after.pop(action.obj, None)
                held_after[action.robot] = (action.obj, action.grasp)
            elif action.kind == "place":
                if action.location is not None:
                    after[action.obj] = action.location
                held_after[action.robot] = (None, None)
        return step, {r: configs[r][-1] for r in self.robots}, after, held_after

    def action_start(self, index: int) -> float:
        """Time at which action ``index`` (its step) begins."""
        if index >= len(self.step_of):
            return self.plan_duration
        return self._steps[self.step_of[index]].start

    def at(self, time: float) -> Moment:
        """The moment at ``time`` (clamped to the timeline)."""
        time = min(max(float(time), 0.0), self.duration)
        if self._steps and time < self.plan_duration:
            index = max(bisect_right(self._starts, time) - 1, 0)
            step = self._steps[index]
        else:
            index, step = len(self._steps), self._final
        configs = tuple(
            tuple(float(v) for v in _interpolate(ts, cs, time - step.start))
            for ts, cs in zip(step.times, step.configs, strict=True)
        )
        state, letter = self._logic(index)
        return Moment(
            time=time,
            step=index,
            action=step.first,
            configs=configs,
            held_by=step.held_by,
            grasps=tuple(
                g if h is not None else None for h, g in zip(step.held_by, step.grasps, strict=True)
            ),
            resting=step.resting,
            dfa_state=state,
            letter=letter,
        )

    def sample_times(self, fps: float) -> list[float]:
        """Times covering the whole timeline at ``fps``, always including each step start."""
        n = max(int(np.ceil(self.duration * fps)), 1)
        times = {round(i / fps, 6) for i in range(n + 1)}
        times |= {round(s.start, 6) for s in self._steps}
        return sorted(t for t in times if t <= self.duration)

    def _logic(self, step: int) -> tuple[int, tuple[str, ...]]:
        """DFA state and letter reached when ``step`` begins (the word has a letter per step)."""
        plan = self.plan
        if plan is None or not plan.word:
            return -1, ()
        i = min(step, len(plan.word) - 1)
        state = plan.dfa_run[min(step, len(plan.dfa_run) - 1)] if plan.dfa_run else -1
        return state, tuple(plan.word[i])


def check_plan_fits(scene: Scene, plan: Plan) -> None:
    """Raise UnknownNameError if the plan names robots, objects, locations or joints the
    scene lacks."""
    objects = [o.name for o in scene.objects]
    locations = [loc.name for loc in scene.locations]
    robots = {r.name: r.joints for r in scene.robots}
    for i, action in enumerate(plan.actions):
        where = f"plan action {i + 1} ({action.kind})"
        if robots and action.robot not in robots:
            raise UnknownNameError("robot", action.robot, list(robots), where=where)
        named_objects = [action.obj, *(o for o, _ in action.placements)]
        for name in named_objects:
            if name is not None and name not in objects:
                raise UnknownNameError("object", name, objects, where=where)
        named_locations = [action.location, action.source, *(loc for _, loc in action.placements)]
        for name in named_locations:
            if name is not None and name not in locations:
                raise UnknownNameError("location", name, locations, where=where)
        if action.trajectory is not None and action.trajectory.positions:
            joints = robots.get(action.robot, ())
            for name in action.trajectory.joint_names:
                if name not in joints:
                    raise UnknownNameError("joint", name, joints, where=where)


def _path(action: PlanAction, q_prev: np.ndarray, joints) -> tuple[np.ndarray, np.ndarray]:
    """(times from the step's start, configurations) of one robot's action."""
    traj = action.trajectory
    if traj is None or not traj.positions or not joints:
        return np.zeros(1), q_prev[None, :]
    configs = np.repeat(q_prev[None, :], len(traj.positions), axis=0)
    index = {name: i for i, name in enumerate(joints)}
    for col, name in enumerate(traj.joint_names):
        if name in index:
            configs[:, index[name]] = [p[col] for p in traj.positions]
    return np.asarray(traj.times, dtype=float), configs


def _objects_during(group, resting: dict[str, str], held: dict) -> tuple[dict, dict[str, str]]:
    """(robot -> (held object, grasp), object -> location at rest) while a step runs.

    The plan's ``placements`` say which objects rest during an action; without them the
    kinds do: an object rests while grasped and travels during hold/place.
    """
    recorded = [dict(a.placements) for a in group if a.placements]
    placed = dict(resting)
    if recorded:
        placed = {o: loc for o, loc in recorded[0].items() if all(o in r for r in recorded)}
    for a in group:
        if not a.placements and a.kind in ("hold", "place") and a.obj is not None:
            placed.pop(a.obj, None)
    during = dict(held)
    for a in group:
        if a.robot not in during:
            continue
        obj, grasp = held[a.robot]
        if a.placements:
            moving = [o for o in (a.obj, obj) if o is not None and o not in placed]
            during[a.robot] = (moving[0] if moving else None, grasp)
        elif a.kind in ("hold", "place") and a.obj is not None:
            during[a.robot] = (a.obj, grasp)
    return during, placed


def _sorted(resting: dict[str, str]) -> tuple[tuple[str, str], ...]:
    return tuple(sorted(resting.items()))


def _interpolate(times: np.ndarray, configs: np.ndarray, t: float) -> np.ndarray:
    """Piecewise-linear interpolation of configurations at ``t``."""
    if configs.shape[1] == 0:
        return configs[0]
    if len(times) == 1 or t <= times[0]:
        return configs[0]
    return np.array([np.interp(t, times, configs[:, j]) for j in range(configs.shape[1])])
