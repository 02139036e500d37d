"""The step scheduler (delays that keep two timed arms apart) and the validator's robot-robot
check, on two real Pandas reaching over the same spot of one table."""

from __future__ import annotations

import pytest
from _two_arm_scene import START, tcp_config, two_arm_scene

from ltlmanip.automaton import build_dfa
from ltlmanip.ltl import parse
from ltlmanip.motion import build_backend
from ltlmanip.plan import (
    Plan,
    PlanAction,
    PlanStatus,
    StepTimer,
    Totals,
    delayed,
    validate_plan,
)
from ltlmanip.synergy import RobotMotion
from ltlmanip.world import Parked, World

FORMULA = parse("F cup_l@left")
DFA = build_dfa(FORMULA)
MIDDLE = (0.5, 0.0, 0.3)
"""Above the table's middle, where both grippers go (and would meet)."""


@pytest.fixture(scope="module")
def setup():
    scene = two_arm_scene()
    backends = {n: build_backend(scene, robot=n) for n in scene.robot_names}
    yield scene, backends
    for b in backends.values():
        b.close()


def _reach(scene, backends, name: str, other: str) -> RobotMotion:
    """``name`` reaches over the middle and back, the other arm parked at its start."""
    q = tcp_config(backends[name].model, MIDDLE)
    world = World.initial((o.name, o.initial) for o in scene.objects).view(name, {other: START})
    return RobotMotion(
        robot=name,
        kind="move",
        obj=None,
        source=None,
        location="middle",
        path=(START, q, START),
        world=world,
    )


def _plan(scene, motions, delays) -> Plan:
    timer = StepTimer({n: scene.one_robot(n) for n in scene.robot_names}, BACKENDS)
    actions = tuple(
        PlanAction(
            kind="move",
            obj=None,
            location=m.location,
            source=None,
            trajectory=delayed(timer.trajectory(m), d),
            placements=m.world.placements,
            robot=m.robot,
            step=0,
        )
        for m, d in zip(motions, delays, strict=True)
    )
    letter = ("cup_l@left",)
    z = DFA.step(DFA.initial, letter)
    return Plan(
        status=PlanStatus.COMPLETE,
        inputs={},
        options={"clearance": scene.planner.clearance},
        actions=actions,
        word=(letter, letter),
        dfa_run=(z, DFA.step(z, letter)),
        iterations=(),
        totals=Totals(
            dfa_size=1, generated=0, task_time=0, motion_time=0, iterations=0, wall_time=0
        ),
        robots=scene.robot_names,
    )


BACKENDS: dict = {}


def test_the_second_arm_waits_until_the_first_is_out_of_its_way_and_validate_agrees(setup):
    scene, backends = setup
    BACKENDS.update(backends)
    timer = StepTimer({n: scene.one_robot(n) for n in scene.robot_names}, backends)
    left, right = _reach(scene, backends, "left", "right"), _reach(scene, backends, "right", "left")
    assert timer.refuse(left) is None and timer.refuse(right) is None
    delays = timer.delays([left, right])
    assert isinstance(delays, tuple) and delays[0] == 0.0
    duration = timer.trajectory(left).duration
    assert 0.0 < delays[1] <= duration + 1e-9  # it waits, but no longer than the left arm moves
    # the validator, on its own: together they collide only with each other; delayed, none
    dfa, formula = DFA, FORMULA
    together = validate_plan(scene, dfa, _plan(scene, [left, right], (0.0, 0.0)), backends)
    assert not together.ok
    assert all("left/" in f and "right/" in f for f in together.findings), together.findings
    apart = validate_plan(
        scene, dfa, _plan(scene, [left, right], delays), backends, formula=formula
    )
    assert apart.ok, apart.findings


def test_a_parked_robot_is_in_the_world_a_motion_is_timed_in(setup):
    scene, backends = setup
    timer = StepTimer({n: scene.one_robot(n) for n in scene.robot_names}, backends)
    q_right = tcp_config(backends["right"].model, MIDDLE)
    motion = _reach(scene, backends, "left", "right")
    blocked = RobotMotion(
        robot="left",
        kind="move",
        obj=None,
        source=None,
        location="middle",
        path=motion.path,
        world=motion.world.__class__(
            motion.world.placements, None, None, (Parked("right", q_right),)
        ),
    )
    assert timer.refuse(motion) is None
    assert timer.refuse(blocked) is not None and "right/" in timer.refuse(blocked)
