"""Two robots moving at once: the pair check finds the first meeting sample, as brute force does."""

import numpy as np
import pytest
from _two_arm_scene import DOWN, SIDEWAYS, START, brute_first_contact, tcp_config, two_arm_scene

from ltlmanip.collision import CollisionWorld, checked_pairs, interpolate
from ltlmanip.errors import UnknownNameError
from ltlmanip.robot import load_robot_spec

SAMPLES = 60


@pytest.fixture(scope="module")
def two():
    scene = two_arm_scene()
    left, right = (load_robot_spec(s) for s in scene.robots)
    world = CollisionWorld(
        scene, left, checked_pairs(left), clearance=0.005, name="left", others={"right": right}
    )
    return scene, left, right, world


def timed(model, goal_xyz, rotation=DOWN) -> np.ndarray:
    """SAMPLES configurations from the start to the gripper at ``goal_xyz`` (turned by
    ``rotation``), equally timed."""
    goal = tcp_config(model, goal_xyz, rotation=rotation)
    Q = interpolate(START, goal, 1e-3)
    return Q[np.linspace(0, len(Q) - 1, SAMPLES).round().astype(int)]


@pytest.mark.parametrize("held", [None, ("bar", "top")], ids=["empty", "holding"])
@pytest.mark.parametrize("margin", [0.0, 0.005])
@pytest.mark.parametrize("reference", [True, False], ids=["reference", "fitted"])
def test_crossing_arms_meet_where_brute_force_says(two, held, margin, reference):
    scene, left, right, world = two
    QL, QR = timed(left, (0.45, -0.1, 0.3)), timed(right, (0.45, 0.1, 0.3))
    check = world.pair_checker("right", held=held, margin=margin, reference=reference)
    found = check.contact(QL, QR)
    expected = brute_first_contact(
        scene, (left, "left", QL, held), (right, "right", QR, None), margin
    )
    assert expected is not None and 0 < expected[0] < SAMPLES - 1
    assert found is not None
    assert (found.sample, *found.parts) == expected
    assert found.message.startswith(f"{expected[1]} and {expected[2]} ")
    assert found.message.endswith(f" at sample {expected[0]}")
    assert check.first_contact(QL[: found.sample], QR[: found.sample]) is None


@pytest.mark.parametrize("reference", [True, False], ids=["reference", "fitted"])
def test_arms_on_their_own_sides_never_meet(two, reference):
    scene, left, right, world = two
    QL, QR = timed(left, (0.55, 0.3, 0.3)), timed(right, (0.55, -0.3, 0.3))
    check = world.pair_checker("right", held=("bar", "top"), margin=0.005, reference=reference)
    assert check.contact(QL, QR) is None
    args = (left, "left", QL, ("bar", "top")), (right, "right", QR, None)
    assert brute_first_contact(scene, *args, 0.005) is None
    assert check.explain(QL[-1], QR[-1]) == "apart"


def test_fitted_spheres_send_fewer_samples_to_fcl(two):
    _, left, right, world = two
    QL, QR = timed(left, (0.45, -0.1, 0.3)), timed(right, (0.45, 0.1, 0.3))
    ref = world.pair_checker("right", margin=0.001)
    fitted = world.pair_checker("right", margin=0.001, reference=False)
    assert ref.first_contact(QL, QR) == fitted.first_contact(QL, QR)
    assert fitted.narrow <= ref.narrow


def test_a_held_object_is_what_meets(two):
    scene, left, right, world = two
    # the left arm ends with the bar pointing at the right gripper's end position
    QL = timed(left, (0.5, 0.2, 0.3), SIDEWAYS)
    QR = timed(right, (0.5, 0.0, 0.3))
    bar = ("bar", "top")
    assert world.pair_checker("right").contact(QL, QR) is None
    found = world.pair_checker("right", held=bar, margin=0.0).contact(QL, QR)
    assert found is not None and found.parts[0] == "left/holds bar"
    args = (left, "left", QL, bar), (right, "right", QR, None)
    assert (found.sample, *found.parts) == brute_first_contact(scene, *args, 0.0)


def test_the_pair_checker_is_cached_and_refuses_unknown_robots_and_lengths(two):
    world = two[-1]
    assert world.pair_checker("right") is world.pair_checker("right", margin=0.005)
    with pytest.raises(UnknownNameError, match=r"unknown robot 'left'.*valid robots: right"):
        world.pair_checker("left")
    with pytest.raises(ValueError, match="3 samples of one robot against 2"):
        world.pair_checker("right").first_contact(np.zeros((3, 7)), np.zeros((2, 7)))
