"""Compiled FK agrees with yourdfpy and the landed numpy FK, and the numpy engine
(``compiled=False``) with the compiled one bit for bit; batches agree with single calls;
Jacobians agree with finite differences."""

import numpy as np
import pytest
import yourdfpy
from _kin_robots import ROBOTS, kin_robot, landed_frames_batch
from _motion_scene import JOINTS, PANDA, ROOT

from ltlmanip.robot import (
    all_link_poses,
    frames,
    frames_batch,
    jacobian,
    jacobians_batch,
    link_pose,
    link_poses_batch,
    load_robot,
)

RAIL = ROOT / "scenes" / "robots" / "panda_rail.urdf"


@pytest.mark.parametrize(("urdf", "joints"), [(PANDA, JOINTS), (RAIL, ("rail_joint", *JOINTS))])
def test_fk_matches_yourdfpy(urdf, joints):
    model = load_robot(
        urdf, ee_link="panda_tcp", joints=joints, fixed_joints={"panda_finger_joint1": 0.03}
    )
    ref = yourdfpy.URDF.load(str(urdf))
    rng = np.random.default_rng(0)
    for _ in range(25):
        q = rng.uniform(model.lower, model.upper)
        ref.update_cfg(np.r_[q, 0.03])  # actuated joints: planning joints, then the finger
        for link, T in all_link_poses(model, q).items():
            assert np.abs(T - ref.get_transform(link, ref.base_link)).max() < 1e-9, link


def test_batch_equals_single():
    model = load_robot(PANDA, ee_link="panda_tcp", joints=JOINTS)
    Q = np.random.default_rng(1).uniform(model.lower, model.upper, (20, 7))
    F = frames_batch(model, Q)
    for i, q in enumerate(Q):
        assert np.allclose(F[i], frames(model, q), atol=1e-12)
    assert link_poses_batch(model, Q).shape == (20, 4, 4)


def test_model_arrays():
    model = load_robot(PANDA, ee_link="panda_tcp", joints=JOINTS)
    assert model.joint_names == JOINTS
    assert np.allclose(model.velocity, [2.175] * 4 + [2.61] * 3)
    assert model.lower[3] == pytest.approx(-3.0718) and model.upper[5] == pytest.approx(3.7525)
    assert {s.kind for s in model.shapes} <= {"box", "cylinder", "sphere"}


@pytest.mark.parametrize("name", ROBOTS)
def test_compiled_fk_equals_the_landed_numpy_fk(name, tmp_path):
    model = kin_robot(name, tmp_path)
    Q = np.random.default_rng(2).uniform(model.lower, model.upper, (200, model.n_joints))
    F = frames_batch(model, Q)
    assert F.shape == (200, len(model.A), 4, 4)
    assert np.abs(F - landed_frames_batch(model, Q)).max() < 1e-12
    for i in range(0, 200, 7):
        assert np.abs(frames(model, Q[i]) - F[i]).max() < 1e-14
    frame, T_fl = model.link_frame[model.ee_link]
    P = link_poses_batch(model, Q)
    assert np.abs(P - F[:, frame] @ T_fl).max() < 1e-14
    assert np.abs(link_pose(model, tuple(Q[3])) - P[3]).max() < 1e-14


@pytest.mark.parametrize("name", ROBOTS)
def test_the_numpy_engine_gives_the_compiled_numbers_bit_for_bit(name, tmp_path):
    model = kin_robot(name, tmp_path)
    rng = np.random.default_rng(4)
    Q = rng.uniform(model.lower - 0.5, model.upper + 0.5, (300, model.n_joints))
    Q[:7] = np.clip(Q[:7], model.lower, model.upper)
    Q[0] = model.lower  # the limits exactly, and a row of zeros (sin, cos of 0)
    Q[1] = model.upper
    Q[2] = 0.0
    F = frames_batch(model, Q)
    assert frames_batch(model, Q, compiled=False).tobytes() == F.tobytes()
    for link in (None, *sorted(model.link_frame)):
        P = link_poses_batch(model, Q, link)
        assert link_poses_batch(model, Q, link, compiled=False).tobytes() == P.tobytes(), link
    for q in Q[:40]:
        assert frames(model, q, compiled=False).tobytes() == frames(model, q).tobytes()
        assert link_pose(model, q, compiled=False).tobytes() == link_pose(model, q).tobytes()
    ours = all_link_poses(model, Q[5], compiled=False)
    assert all(np.array_equal(T, ours[k]) for k, T in all_link_poses(model, Q[5]).items())
    assert frames_batch(model, Q[:0], compiled=False).shape == (0, len(model.A), 4, 4)


@pytest.mark.parametrize("name", ROBOTS)
def test_jacobians_equal_finite_differences_and_batch_equals_single(name, tmp_path):
    model = kin_robot(name, tmp_path)
    rng = np.random.default_rng(3)
    Q = rng.uniform(model.lower + 1e-3, model.upper - 1e-3, (20, model.n_joints))
    J = jacobians_batch(model, Q)
    assert J.shape == (20, 6, model.n_joints)
    h = 1e-6
    for q, Jq in zip(Q, J, strict=True):
        assert np.abs(jacobian(model, q) - Jq).max() < 1e-14
        T = link_pose(model, q)
        for i in range(model.n_joints):
            dq = np.zeros(model.n_joints)
            dq[i] = h
            Tp, Tm = link_pose(model, q + dq), link_pose(model, q - dq)
            v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
            W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ T[:3, :3].T  # skew(omega)
            w = np.array([W[2, 1], W[0, 2], W[1, 0]])
            assert np.abs(Jq[:3, i] - v).max() < 1e-6, (name, i)
            assert np.abs(Jq[3:, i] - w).max() < 1e-6, (name, i)


def test_wrong_number_of_joint_values_is_refused():
    model = load_robot(PANDA, ee_link="panda_tcp", joints=JOINTS)
    with pytest.raises(ValueError, match="expected 7 joint values"):
        frames(model, [0.0] * 6)
    with pytest.raises(ValueError, match="expected a batch of 7"):
        frames_batch(model, np.zeros((3, 8)))
    with pytest.raises(ValueError, match="expected 7 joint values"):
        link_pose(model, [0.0] * 8, compiled=False)
