"""Checks every timed trajectory must pass, and a small hand-timed plan (no planner)."""

from __future__ import annotations

import numpy as np

from ltlmanip.plan import Plan, PlanAction, PlanStatus, Totals, Trajectory
from ltlmanip.trajectory import (
    LIMIT_TOLERANCE,
    RATE_SUBSAMPLES,
    Limits,
    Part,
    Points,
    dense,
    time_motion,
)

PANDA_VELOCITY = (2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61)
PANDA_ACCELERATION = (15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0)
JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
LIMITS = Limits.scaled(
    PANDA_VELOCITY,
    PANDA_ACCELERATION,
    [
        (-2.9, 2.9),
        (-1.76, 1.76),
        (-2.9, 2.9),
        (-3.07, -0.07),
        (-2.9, 2.9),
        (-0.02, 3.75),
        (-2.9, 2.9),
    ],
    velocity_scale=0.5,
    acceleration_scale=0.5,
)


def points(traj: Trajectory) -> Points:
    return Points.of(traj.times, traj.positions, traj.velocities, traj.accelerations)


def assert_within_limits(traj: Trajectory, velocity, acceleration) -> None:
    """Rest at both ends; velocity/acceleration bounds on the fine grid; finite differences
    of the stored points agree with the stored velocities and accelerations."""
    assert traj.timed
    p = points(traj)
    assert np.all(np.diff(p.t) > 0)
    assert np.max(np.abs(p.v[[0, -1]])) < 1e-6
    if len(p) < 2:  # a motion that does not move
        return
    fine = dense(p, per_interval=RATE_SUBSAMPLES)
    assert np.all(np.abs(fine.v) <= np.asarray(velocity) * (1 + LIMIT_TOLERANCE))
    assert np.all(np.abs(fine.a) <= np.asarray(acceleration) * (1 + LIMIT_TOLERANCE))
    # finite differences: over each interval, the change of position (velocity) matches
    # the integral of the stored velocity (acceleration) by the trapezoid rule, corrected
    # with the end derivatives (exact for cubics); errors are relative to the limit x h.
    # The velocity rule drops the jerk correction h^2 (j1 - j0) / 12, which for a quintic
    # near a start from rest reaches about 0.15 x limit x h (seen on the shelf plan): 0.25
    # still fails any tampering that scales the stored rates (errors of order 1).
    h = np.diff(p.t)[:, None]
    dq = np.diff(p.q, axis=0) - h * (p.v[1:] + p.v[:-1]) / 2 - h * h * (p.a[:-1] - p.a[1:]) / 12
    dv = np.diff(p.v, axis=0) - h * (p.a[1:] + p.a[:-1]) / 2
    assert np.max(np.abs(dq) / (h * np.asarray(velocity))) < 0.01
    assert np.max(np.abs(dv) / (h * np.asarray(acceleration))) < 0.25


def timed(waypoints, first_invalid=lambda Q: None, **kw) -> Trajectory:
    return as_trajectory(
        time_motion([Part(tuple(map(tuple, waypoints)), first_invalid, **kw)], LIMITS)
    )


def as_trajectory(motion) -> Trajectory:
    """A :class:`~ltlmanip.trajectory.TimedMotion` as the Panda's plan trajectory."""
    p = motion.points
    return Trajectory(
        JOINTS,
        tuple(map(tuple, p.q.tolist())),
        tuple(p.t.tolist()),
        tuple(map(tuple, p.v.tolist())),
        tuple(map(tuple, p.a.tolist())),
    )


A = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)
B = (0.6, -0.3, 0.2, -2.0, 0.1, 1.9, 0.5)
C = (0.9, 0.1, -0.2, -1.6, 0.3, 2.1, 0.9)


def timed_plan() -> Plan:
    """A move A -> B -> C and a hold back C -> A, hand-timed, with the limits recorded."""
    move = PlanAction("move", None, "T1", None, timed([A, B, C]))
    hold = PlanAction("hold", "can", "T2", "T1", timed([C, A]))
    return Plan(
        PlanStatus.COMPLETE,
        {"scene": "none.toml"},
        {
            "limits": {
                "lower": list(LIMITS.lower),
                "upper": list(LIMITS.upper),
                "velocity": list(LIMITS.velocity),
                "acceleration": list(LIMITS.acceleration),
            }
        },
        (move, hold),
        ((), (), ()),
        (0, 0, 0),
        (),
        Totals(2, 0, 0.0, 0.0, 0, 0.0),
    )


def as_version_2(plan: Plan) -> Plan:
    """``plan`` (one robot) written as a version-2 file, before robots and steps, read back."""
    from ltlmanip.plan import plan_from_dict, plan_to_dict

    doc = plan_to_dict(plan)
    doc["version"] = 2
    del doc["robots"]
    for action in doc["actions"]:
        del action["robot"], action["step"]
    return plan_from_dict(doc)
