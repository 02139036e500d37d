"""The compiled kernels directly: the rotation vector the IK descends on, and the descent's
limits handling (the FK and Jacobian kernels are tested through ``test_robot_fk``)."""

import numpy as np
import pytest
from _motion_scene import JOINTS, PANDA, START

from ltlmanip.robot import link_pose, load_robot
from ltlmanip.robot._ik import MAX_ITER, POS_TOL, ROT_TOL, W_ROT
from ltlmanip.robot._kernels import ik_solve, rotvec


def rodrigues(w) -> np.ndarray:
    angle = float(np.linalg.norm(w))
    if angle == 0.0:
        return np.eye(3)
    k = np.asarray(w) / angle
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


@pytest.mark.parametrize("angle", [0.0, 1e-9, 0.3, 2.0, np.pi - 1e-4, np.pi - 1e-8, np.pi])
def test_rotation_vector_of_the_descent_recovers_the_rotation(angle):
    rng = np.random.default_rng(int(angle * 1e3))
    for _ in range(20):
        R = rodrigues(rng.normal(size=3))
        axis = rng.normal(size=3)
        R_t = rodrigues(angle * axis / np.linalg.norm(axis)) @ R
        w = np.empty(3)
        got = rotvec(R_t, R, w, 0)
        assert got == pytest.approx(angle, abs=1e-7)
        assert np.abs(rodrigues(w) @ R - R_t).max() < 1e-7


def test_descent_stays_within_the_limits_and_reports_its_true_error():
    """From seeds beyond the limits, and towards a target out of reach."""
    model = load_robot(PANDA, ee_link="panda_tcp", joints=JOINTS)
    frame, T_fl = model.link_target(None)
    rng = np.random.default_rng(5)
    lo, hi = model.lower, model.upper
    for _ in range(30):
        T = link_pose(model, rng.uniform(lo, hi))
        q0 = rng.uniform(lo - 1.0, hi + 1.0)  # outside: clipped first
        q, perr, rerr, it = ik_solve(
            q0, lo, hi, T, *model.kin, frame, T_fl, POS_TOL, ROT_TOL, W_ROT, MAX_ITER
        )
        assert np.all(q >= lo) and np.all(q <= hi) and 0 <= it <= MAX_ITER
        A = link_pose(model, q)
        assert perr == pytest.approx(float(np.linalg.norm(A[:3, 3] - T[:3, 3])), abs=1e-12)
    T = link_pose(model, START)
    T[:3, 3] = (1.5, 0.0, 0.3)  # out of reach
    q, perr, rerr, _ = ik_solve(
        np.array(START), lo, hi, T, *model.kin, frame, T_fl, POS_TOL, ROT_TOL, W_ROT, MAX_ITER
    )
    assert np.all(q >= lo) and np.all(q <= hi)
    assert perr > POS_TOL or rerr > ROT_TOL
