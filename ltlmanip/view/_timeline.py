"""A plan laid out on one clock: what the robot, the objects and the DFA do at time t.

Pure (numpy only): the viewer samples a :class:`Timeline` and draws the
:class:`Moment` it gets; tests check the sampling without a browser.
"""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass

import numpy as np

from ltlmanip.errors import UnknownNameError
from ltlmanip.plan import Plan, PlanAction
from ltlmanip.scene import Scene

MIN_ACTION_TIME = 0.5
"""Seconds shown for an action without motion (task-only plans, instant grasps)."""
FINAL_DWELL = 1.0
"""Seconds the end state stays on screen before playback loops."""


@dataclass(frozen=True)
class Moment:
    """The state of the world at one instant of the plan."""

    time: float
    """Seconds from the start of the plan."""
    action: int
    """Index of the action under way; ``len(actions)`` once the plan is done."""
    config: tuple[float, ...]
    """Configuration over the scene's planning joints (``RobotSpec.joints``)."""
    held: str | None
    """Object travelling with the gripper, if any."""
    resting: tuple[tuple[str, str], ...]
    """(object, location) of every object resting somewhere, sorted."""
    dfa_state: int
    """DFA state reached so far (``dfa_run`` entry); -1 if the plan has no run."""
    letter: tuple[str, ...]
    """Propositions true now (the word's letter reached so far)."""
    grasp: str | None = None
    """Name of the grasp ``held`` is held by (None: the object's first grasp)."""


@dataclass(frozen=True)
class _Span:
    start: float
    duration: float
    times: np.ndarray
    """Waypoint times relative to ``start``. Shape: (n_waypoints,)."""
    configs: np.ndarray
    """Full planning-joint configurations. Shape: (n_waypoints, n_joints)."""
    held: str | None
    resting: tuple[tuple[str, str], ...]


class Timeline:
    """Samples a plan (or just a scene) at any time in ``[0, duration]``."""

    def __init__(self, scene: Scene, plan: Plan | None = None):
        if plan is not None:
            check_plan_fits(scene, plan)
        self.scene = scene
        self.plan = plan
        self.actions: tuple[PlanAction, ...] = plan.actions if plan else ()
        joints = scene.robot.joints if scene.robot else ()
        start = np.array(scene.robot.start if scene.robot else (), dtype=float)
        resting = {o.name: o.initial for o in scene.objects}
        self._spans: list[_Span] = []
        t, q, held = 0.0, start, None
        grasp: str | None = None
        self._grasps: list[str | None] = []
        """Per action, the grasp of the object held during it (the last grasp action's)."""
        for action in self.actions:
            span, q, resting, held = _span(action, t, q, joints, resting, held)
            self._spans.append(span)
            self._grasps.append(grasp)
            if action.kind == "grasp":
                grasp = action.grasp
            t += span.duration
        self._grasps.append(grasp)
        self._starts = [s.start for s in self._spans]
        self.plan_duration = t
        self._final = _Span(
            start=t,
            duration=FINAL_DWELL,
            times=np.zeros(1),
            configs=q[None, :],
            held=held,
            resting=_sorted(resting),
        )
        self.duration = t + (FINAL_DWELL if self.actions else 0.0)

    def action_start(self, index: int) -> float:
        """Time at which action ``index`` begins."""
        return self._spans[index].start if index < len(self._spans) else self.plan_duration

    def at(self, time: float) -> Moment:
        """The moment at ``time`` (clamped to the timeline)."""
        time = min(max(float(time), 0.0), self.duration)
        if self._spans and time < self.plan_duration:
            index = max(bisect_right(self._starts, time) - 1, 0)
            span = self._spans[index]
        else:
            index, span = len(self._spans), self._final
        config = _interpolate(span.times, span.configs, time - span.start)
        state, letter = self._logic(index)
        return Moment(
            time=time,
            action=index,
            config=tuple(float(v) for v in config),
            held=span.held,
            resting=span.resting,
            dfa_state=state,
            letter=letter,
            grasp=self._grasps[index] if span.held else None,
        )

    def sample_times(self, fps: float) -> list[float]:
        """Times covering the whole timeline at ``fps``, always including each action start."""
        n = max(int(np.ceil(self.duration * fps)), 1)
        times = {round(i / fps, 6) for i in range(n + 1)}
        times |= {round(s.start, 6) for s in self._spans}
        return sorted(t for t in times if t <= self.duration)

    def _logic(self, index: int) -> tuple[int, tuple[str, ...]]:
        plan = self.plan
        if plan is None or not plan.word:
            return -1, ()
        i = min(index, len(plan.word) - 1)
        state = plan.dfa_run[min(index, len(plan.dfa_run) - 1)] if plan.dfa_run else -1
        return state, tuple(plan.word[i])


def check_plan_fits(scene: Scene, plan: Plan) -> None:
    """Raise UnknownNameError if the plan names objects, locations or joints the scene lacks."""
    objects = [o.name for o in scene.objects]
    locations = [loc.name for loc in scene.locations]
    joints = scene.robot.joints if scene.robot else ()
    for i, action in enumerate(plan.actions):
        where = f"plan action {i + 1} ({action.kind})"
        named_objects = [action.obj, *(o for o, _ in action.placements)]
        for name in named_objects:
            if name is not None and name not in objects:
                raise UnknownNameError("object", name, objects, where=where)
        named_locations = [action.location, action.source, *(loc for _, loc in action.placements)]
        for name in named_locations:
            if name is not None and name not in locations:
                raise UnknownNameError("location", name, locations, where=where)
        if action.trajectory is not None and action.trajectory.positions:
            for name in action.trajectory.joint_names:
                if name not in joints:
                    raise UnknownNameError("joint", name, joints, where=where)


def _span(action, t, q_prev, joints, resting, held):
    """The span of one action, and the (configuration, resting, held) it ends with."""
    times, configs = np.zeros(1), q_prev[None, :]
    traj = action.trajectory
    if traj is not None and traj.positions and joints:
        configs = np.repeat(q_prev[None, :], len(traj.positions), axis=0)
        index = {name: i for i, name in enumerate(joints)}
        for col, name in enumerate(traj.joint_names):
            if name in index:
                configs[:, index[name]] = [p[col] for p in traj.positions]
        times = np.asarray(traj.times, dtype=float)
    duration = max(float(times[-1]) - float(times[0]), MIN_ACTION_TIME)
    times = times - times[0]
    held_during, resting_during = _objects_during(action, resting, held)
    span = _Span(
        start=t,
        duration=duration,
        times=times,
        configs=configs,
        held=held_during,
        resting=_sorted(resting_during),
    )
    after = dict(resting_during)
    held_after = held_during
    if action.kind == "grasp" and action.obj is not None:
        after.pop(action.obj, None)
        held_after = action.obj
    elif action.kind == "place" and action.obj is not None:
        if action.location is not None:
            after[action.obj] = action.location
        held_after = None
    return span, configs[-1], after, held_after


def _objects_during(
    action: PlanAction, resting: dict[str, str], held: str | None
) -> tuple[str | None, dict[str, str]]:
    """(held object, object -> location at rest) while ``action`` runs.

    The plan's ``placements`` say which objects rest during the action; without
    them the kinds do: an object rests while grasped and travels during hold/place.
    """
    if action.placements:
        placed = dict(action.placements)
        moving = [o for o in (action.obj, held) if o is not None and o not in placed]
        return (moving[0] if moving else None), placed
    if action.kind in ("hold", "place") and action.obj is not None:
        return action.obj, {o: loc for o, loc in resting.items() if o != action.obj}
    return held, dict(resting)


def _sorted(resting: dict[str, str]) -> tuple[tuple[str, str], ...]:
    return tuple(sorted(resting.items()))


def _interpolate(times: np.ndarray, configs: np.ndarray, t: float) -> np.ndarray:
    """Piecewise-linear interpolation of configurations at ``t``."""
    if configs.shape[1] == 0:
        return configs[0]
    if len(times) == 1 or t <= times[0]:
        return configs[0]
    return np.array([np.interp(t, times, configs[:, j]) for j in range(configs.shape[1])])
