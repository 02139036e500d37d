"""The compiled kernels directly: the rotation vector the IK descends on, and the descent's
limits handling (the FK and Jacobian kernels are tested through ``test_robot_fk``); and
the kernels where numba has nowhere to cache them."""

import json
import os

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


@pytest.mark.slow
def test_kernels_compile_for_the_run_when_numba_has_nowhere_to_cache_them(tmp_path):
    """A read-only install and an unwritable home: a warning, then the same numbers."""
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    import ltlmanip

    site = tmp_path / "site"
    shutil.copytree(
        Path(ltlmanip.__file__).parent, site / "ltlmanip", ignore=shutil.ignore_patterns("*.py[co]")
    )
    shutil.rmtree(site / "ltlmanip" / "robot" / "__pycache__", ignore_errors=True)
    (site / "ltlmanip" / "robot" / "__pycache__").write_text("")  # numba cannot write here
    (tmp_path / "home").write_text("")  # nor under $HOME/.cache
    code = (
        "from ltlmanip.robot import link_pose, load_robot\n"
        f"m = load_robot({str(PANDA)!r}, ee_link='panda_tcp', joints={JOINTS!r})\n"
        f"print(link_pose(m, {list(START)!r}).tolist())\n"
    )
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "XDG_"))}
    env.update(PYTHONPATH=str(site), HOME=str(tmp_path / "home" / "nowhere"))
    proc = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    assert "NUMBA_CACHE_DIR" in proc.stderr
    model = load_robot(PANDA, ee_link="panda_tcp", joints=JOINTS)
    assert np.array(json.loads(proc.stdout)).tolist() == link_pose(model, START).tolist()
