"""Timing a plan's motions: each path becomes a timed trajectory under the scene's limits.

Every timed trajectory is re-checked densely in the world it was planned in,
through the motion backend; a grasp/place stops at its contact waypoint. The
synergy loop times each segment as it solves it (:meth:`MotionTimer.accept`),
so a path whose timed trajectory would fail validation is planned again.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

from ltlmanip.plan._model import Trajectory
from ltlmanip.scene import Scene
from ltlmanip.world import Config, MotionBackend, WorldState

if TYPE_CHECKING:
    from ltlmanip.trajectory import PieceMemo, Points


class MotionTimer:
    """Times each motion of a plan under the scene's limits, checked by the backend."""

    def __init__(self, scene: Scene, backend: MotionBackend):
        from ltlmanip.trajectory import Limits

        robot = scene.robot
        assert robot is not None
        self.backend = backend
        self.names = tuple(backend.joint_names)
        self.robot = robot
        self.limits = Limits.scaled(
            backend.velocity_limits,
            backend.acceleration_limits,
            backend.joint_limits,
            velocity_scale=robot.velocity_scale,
            acceleration_scale=robot.acceleration_scale,
        )
        self.memo: PieceMemo | None = None  # the plan's pieces (made when a motion is first timed)
        self.seconds = 0.0
        """Wall time spent timing and re-checking (s)."""
        self.corners = 0
        """Waypoints where smoothing fell back to a stop."""
        self._segments: dict[tuple, tuple[Trajectory, str | None]] = {}
        """(path, world) -> its timed trajectory and why it fails the dense check (or None)."""

    def limits_record(self) -> dict:
        """What every trajectory respects (``plan.options.limits``): URDF/scene limits and
        the scales they were multiplied by."""
        limits, robot = self.limits, self.robot
        return {
            "lower": list(limits.lower),
            "upper": list(limits.upper),
            "velocity": list(limits.velocity),
            "acceleration": list(limits.acceleration),
            "velocity_scale": robot.velocity_scale,
            "acceleration_scale": robot.acceleration_scale,
        }

    def accept(self, path: tuple[Config, ...], world: WorldState) -> str | None:
        """Time a segment's ``path`` now; why its timed trajectory fails the validator's
        dense check in ``world``, or None when it passes (the synergy loop's path check).

        Timing checks only what smoothing moved off the validated polyline; this
        checks every sample the validator will, so that no plan is written that
        its own validation rejects. The trajectory is kept for :meth:`segment`.
        """
        return self._segment(path, world)[1]

    def segment(self, path: tuple[Config, ...], world: WorldState) -> Trajectory:
        """The timed trajectory of a move or hold (timed once, by :meth:`accept` or now)."""
        if not path:  # an unsolved segment of a partial plan
            return Trajectory(joint_names=self.names, positions=(), times=())
        return self._segment(path, world)[0]

    def _segment(self, path, world: WorldState) -> tuple[Trajectory, str | None]:
        from ltlmanip.trajectory import Part, dense

        key = (tuple(path), world)
        if key not in self._segments:
            # the loop checked every edge of this path densely in this world
            traj, points = self._timed([Part(tuple(path), self._check(world), validated=True)])
            t0 = time.perf_counter()
            samples = dense(points)  # the trajectory's own values: the validator's samples
            bad = self.backend.first_invalid(samples.q, world)
            why = None
            if bad is not None:
                reason = self.backend.check_path((tuple(samples.q[bad]),), world)
                why = f"timed sample {bad} of {len(samples)} collides: {reason}"
            self.seconds += time.perf_counter() - t0
            self._segments[key] = (traj, why)
        return self._segments[key]

    def controller(self, path, action, before: WorldState, after: WorldState) -> Trajectory:
        """Grasp/place: stop at the contact (the middle waypoint); touches as validated.

        The approach was checked with the manipulated object alone, so all of it is re-checked.
        """
        c = len(path) // 2
        grasp = action.kind == "grasp"
        first, second = _allowance(grasp, action), _allowance(not grasp, action)
        return self._time(
            [self._part(path[: c + 1], before, first), self._part(path[c:], after, second)]
        )

    def _part(self, waypoints, world: WorldState, allowance: dict):
        """A part re-checked in full in ``world`` with ``allowance`` (its identity)."""
        from ltlmanip.trajectory import Part

        check = self._check(world, **allowance)
        return Part(tuple(waypoints), check, world=(world, *sorted(allowance.items())))

    def _check(self, world: WorldState, **allowance):
        return lambda Q: self.backend.first_invalid(Q, world, **allowance)

    def _time(self, parts) -> Trajectory:
        return self._timed(parts)[0]

    def _timed(self, parts) -> tuple[Trajectory, Points]:
        """The timed trajectory of ``parts``, and its points as arrays."""
        from ltlmanip.trajectory import time_motion

        t0 = time.perf_counter()
        if self.memo is None:
            from ltlmanip.trajectory import PieceMemo, piece_timer

            self.memo = PieceMemo(piece_timer(self.limits), self.limits)
        timed = time_motion(parts, self.limits, memo=self.memo)
        self.seconds += time.perf_counter() - t0
        self.corners += timed.corners
        p = timed.points
        traj = Trajectory(
            joint_names=self.names,
            positions=tuple(map(tuple, p.q.tolist())),
            times=tuple(p.t.tolist()),
            velocities=tuple(map(tuple, p.v.tolist())),
            accelerations=tuple(map(tuple, p.a.tolist())),
        )
        return traj, p


def _allowance(resting: bool, action) -> dict:
    """What a grasp/place may touch: the object at rest, or the held object its support."""
    if resting:
        return {"touches": action.obj}
    return {"support": action.location}
