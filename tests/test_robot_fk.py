"""Numpy FK agrees with yourdfpy; batch FK agrees with single FK."""

import numpy as np
import pytest
import yourdfpy
from _motion_scene import JOINTS, PANDA, ROOT

from ltlmanip.robot import all_link_poses, frames, frames_batch, link_poses_batch, load_robot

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
