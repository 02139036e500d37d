"""Timing and coordinating the robots of a joint step (the joint loop's :class:`StepScheduler`).

Each robot's path is timed by that robot's :class:`MotionTimer` (its own limits), and
re-checked densely in the world it was planned in, the other robots parked in it. Then
each next robot of a step gets the least start delay, on a grid of :data:`DELAY_STEP`
seconds, for which its timed trajectory keeps the clearance from every earlier one at
every instant: the two robots are sampled at the union of their dense sample times
(neither moves more than the dense step between two samples) and checked against each
other by the backends' robot–robot check (FCL). A delay as long as the earlier robots'
actions always passes when the paths were planned against each other parked.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import cast

import numpy as np

from ltlmanip.plan._model import Trajectory
from ltlmanip.plan._timer import MotionTimer
from ltlmanip.scene import Scene
from ltlmanip.synergy import RobotMotion
from ltlmanip.world import MotionBackend, MultiRobotBackend

DELAY_STEP = 0.1
"""Seconds between the start delays tried for a robot that must let another one pass."""
COARSE_STEP = 0.02
"""Max joint step (rad or m) of the samples the delay search checks first; the delay it
finds is then checked at the dense step."""


class StepTimer:
    """Times each robot's motions and finds the delays that keep the robots apart."""

    def __init__(self, scenes: Mapping[str, Scene], backends: Mapping[str, MotionBackend]):
        self.backends = dict(backends)
        self.timers = {name: MotionTimer(scenes[name], b) for name, b in backends.items()}
        self._timed: dict[tuple, tuple[Trajectory | None, str | None]] = {}

    @property
    def seconds(self) -> float:
        return sum(t.seconds for t in self.timers.values())

    def limits_record(self) -> dict:
        """``plan.options.limits``: each robot's limits, by robot name."""
        return {name: t.limits_record() for name, t in self.timers.items()}

    @property
    def corners(self) -> int:
        return sum(t.corners for t in self.timers.values())

    # -- the StepScheduler protocol ---------------------------------------------------------
    def refuse(self, motion: RobotMotion) -> str | None:
        return self._time(motion)[1]

    def delays(self, motions: Sequence[RobotMotion]) -> tuple[float, ...] | str:
        out: list[float] = []
        for i, m in enumerate(motions):
            if i == 0:
                out.append(0.0)
                continue
            found = self._delay(m, motions[:i], out)
            if isinstance(found, str):
                return found
            out.append(found)
        return tuple(out)

    # -- timing ----------------------------------------------------------------------------
    def trajectory(self, motion: RobotMotion) -> Trajectory:
        """The timed trajectory of a motion (timed once)."""
        traj, why = self._time(motion)
        assert traj is not None and why is None, why
        return traj

    def _time(self, motion: RobotMotion) -> tuple[Trajectory | None, str | None]:
        key = (motion.robot, motion.kind, motion.path, motion.world, motion.after)
        if key not in self._timed:
            self._timed[key] = self._timed_now(motion)
        return self._timed[key]

    def _timed_now(self, motion: RobotMotion) -> tuple[Trajectory | None, str | None]:
        from ltlmanip.errors import TimingError

        timer = self.timers[motion.robot]
        if len(motion.path) < 2:
            q = tuple(motion.path[0])
            zero = tuple(0.0 for _ in q)
            rest = Trajectory(
                joint_names=timer.names,
                positions=(q,),
                times=(0.0,),
                velocities=(zero,),
                accelerations=(zero,),
            )
            return rest, None
        if motion.kind in ("move", "hold"):
            traj = timer.segment(motion.path, motion.world)
            return traj, timer.accept(motion.path, motion.world)
        assert motion.after is not None
        try:
            traj = timer.controller(motion.path, motion, motion.world, motion.after)
        except TimingError as err:
            return None, f"its {motion.kind} approach collides: {err}"
        return traj, None

    # -- coordination ----------------------------------------------------------------------
    def _delay(self, m: RobotMotion, earlier, delays) -> float | str:
        from ltlmanip.trajectory import DENSE_STEP

        traj = self.trajectory(m)
        horizon = max(d + self.trajectory(e).duration for e, d in zip(earlier, delays, strict=True))
        for k in range(int(np.ceil(horizon / DELAY_STEP)) + 1):
            d = min(k * DELAY_STEP, horizon)
            coarse = self._apart(m, traj, d, earlier, delays, COARSE_STEP)
            if coarse is None and self._apart(m, traj, d, earlier, delays, DENSE_STEP) is None:
                return d
        why = self._apart(m, traj, horizon, earlier, delays, DENSE_STEP)
        return f"{m.robot} cannot start even after the others end: {why}"

    def _apart(self, m, traj: Trajectory, d: float, earlier, delays, step: float) -> str | None:
        """Why ``m`` started at ``d`` comes too close to one of the ``earlier`` motions."""
        from ltlmanip.trajectory import at_times

        mine = _points(traj)
        backend = cast(MultiRobotBackend, self.backends[m.robot])
        for e, de in zip(earlier, delays, strict=True):
            theirs = _points(self.trajectory(e))
            # both robots over the whole step, each at rest before its start and after its end
            t = np.union1d(_sample_times(mine, step) + d, _sample_times(theirs, step) + de)
            t = np.union1d(t, [0.0])
            qa, qb = at_times(mine, t - d), at_times(theirs, t - de)
            bad = backend.first_robot_contact(
                qa,
                e.robot,
                qb,
                held=_held(m),
                held_other=_held(e),
                clearance=min(_margin(m, backend), _margin(e, backend)),
            )
            if bad is not None:
                return f"at t = {t[bad.sample]:.2f} s of the step: {bad.message}"
        return None


def _margin(m: RobotMotion, backend: MotionBackend) -> float:
    """The clearance a motion keeps; a grasp/place approach is checked for contact only."""
    return backend.clearance if m.kind in ("move", "hold") else 0.0


def _held(m: RobotMotion):
    return None if m.held_during is None else (m.held_during, m.grasp)


def _points(traj: Trajectory):
    from ltlmanip.trajectory import Points

    return Points.of(traj.times, traj.positions, traj.velocities, traj.accelerations)


def _sample_times(p, step: float) -> np.ndarray:
    from ltlmanip.trajectory import dense

    return dense(p, step).t


def delayed(traj: Trajectory, delay: float) -> Trajectory:
    """``traj`` starting ``delay`` seconds late, at rest at its first point until then."""
    if delay <= 0:
        return traj
    q0 = traj.positions[0]
    zero = tuple(0.0 for _ in q0)
    return Trajectory(
        joint_names=traj.joint_names,
        positions=(q0, *traj.positions),
        times=(0.0, *(t + delay for t in traj.times)),
        velocities=(zero, *traj.velocities),
        accelerations=(zero, *traj.accelerations),
    )
