"""The plan's clock: configurations, held objects and DFA state at each time (no browser)."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest
from _view_scene import LEFT, RIGHT, START, view_plan, view_scene

from ltlmanip.errors import UnknownNameError
from ltlmanip.plan import PlanAction
from ltlmanip.view import Timeline
from ltlmanip.view._timeline import FINAL_DWELL, MIN_ACTION_TIME


def test_scene_only_timeline_is_static_at_start():
    tl = Timeline(view_scene())
    m = tl.at(3.0)
    assert tl.duration == 0.0
    assert m.config == START
    assert m.resting == (("can", "counter"),)
    assert m.held is None and m.dfa_state == -1


def test_actions_are_laid_end_to_end():
    tl = Timeline(view_scene(), view_plan(move_time=2.0))
    assert [tl.action_start(i) for i in range(5)] == [0.0, 2.0, 2.5, 4.5, 5.0]
    assert tl.plan_duration == 7.0
    assert tl.duration == 7.0 + FINAL_DWELL


def test_configuration_interpolates_along_the_trajectory():
    tl = Timeline(view_scene(), view_plan(move_time=2.0))
    np.testing.assert_allclose(tl.at(0.0).config, START)
    np.testing.assert_allclose(tl.at(1.0).config, (np.array(START) + LEFT) / 2, atol=1e-9)
    np.testing.assert_allclose(tl.at(2.2).config, LEFT)
    np.testing.assert_allclose(tl.at(3.5).config, (np.array(LEFT) + RIGHT) / 2, atol=1e-9)
    np.testing.assert_allclose(tl.at(100.0).config, START)


def test_object_rests_while_grasped_travels_while_held_rests_after_place():
    tl = Timeline(view_scene(), view_plan(move_time=2.0))
    assert tl.at(2.2).held is None and tl.at(2.2).resting == (("can", "counter"),)
    assert tl.at(3.0).held == "can" and tl.at(3.0).resting == ()
    assert tl.at(4.7).held == "can"  # place: still in the gripper until it is let go
    assert tl.at(6.0).held is None and tl.at(6.0).resting == (("can", "trash"),)
    assert tl.at(tl.duration).resting == (("can", "trash"),)


def test_kinds_decide_when_the_plan_has_no_placements():
    plan = view_plan()
    bare = dataclasses.replace(
        plan, actions=tuple(dataclasses.replace(a, placements=()) for a in plan.actions)
    )
    tl = Timeline(view_scene(), bare)
    assert tl.at(2.2).resting == (("can", "counter"),)
    assert tl.at(3.0).held == "can"
    assert tl.at(6.0).resting == (("can", "trash"),) and tl.at(6.0).held is None


def test_dfa_state_and_letter_follow_the_run():
    tl = Timeline(view_scene(), view_plan(move_time=2.0))
    assert (tl.at(0.5).dfa_state, tl.at(0.5).letter) == (0, ())
    assert (tl.at(2.2).dfa_state, tl.at(2.2).letter) == (0, ("cus1",))
    assert tl.at(3.0).dfa_state == 1
    assert (tl.at(tl.duration).dfa_state, tl.at(tl.duration).letter) == (2, ("trash",))


def test_actions_without_motion_still_get_screen_time():
    plan = view_plan()
    task_only = dataclasses.replace(
        plan, actions=tuple(dataclasses.replace(a, trajectory=None) for a in plan.actions)
    )
    tl = Timeline(view_scene(), task_only)
    assert tl.plan_duration == pytest.approx(5 * MIN_ACTION_TIME)
    assert tl.at(1.2).config == START


def test_sample_times_cover_the_timeline_and_every_action_start():
    tl = Timeline(view_scene(), view_plan(move_time=1.0))
    times = tl.sample_times(fps=10)
    assert times[0] == 0.0 and times[-1] == pytest.approx(tl.duration)
    assert all(b > a for a, b in itertools.pairwise(times))
    assert {round(tl.action_start(i), 6) for i in range(5)} <= set(times)


def test_plan_naming_an_unknown_location_is_refused_with_the_valid_names():
    plan = view_plan()
    bad = PlanAction("move", None, "tarsh", None, None)
    with pytest.raises(UnknownNameError, match=r"'tarsh'.*did you mean 'trash'.*counter, trash"):
        Timeline(view_scene(), dataclasses.replace(plan, actions=(bad,)))


# -- two robots (tests/_two_arms.py, plan format 3) ---------------------------------------


def test_two_robots_run_their_steps_together_on_the_plans_clock():
    from _two_arms import RIGHT_DELAY, pick_and_place_plan, two_arm_scene

    scene = two_arm_scene()
    plan = pick_and_place_plan(scene)
    tl = Timeline(scene, plan)
    starts = plan.step_starts()
    assert tl.robots == ("left", "right")
    assert [tl.action_start(i) for i in range(len(plan.actions))] == [
        starts[k] for k, step in enumerate(plan.steps()) for _ in step
    ]
    assert tl.plan_duration == pytest.approx(starts[-1])
    m = tl.at(RIGHT_DELAY / 2)  # left moves at once, right waits at its start
    assert (m.step, m.action) == (0, 0)
    assert m.configs[1] == pytest.approx(START)
    assert m.configs[0] != pytest.approx(START)
    left_home = plan.actions[8]
    assert (left_home.robot, left_home.kind) == ("left", "move")
    in_step_4 = tl.at((starts[4] + starts[5]) / 2)  # left goes home; right rests where it placed
    placed = plan.actions[7].trajectory.positions[-1]
    assert in_step_4.configs[1] == pytest.approx(placed)
    assert in_step_4.step == 4 and in_step_4.action == 8


def test_each_robot_carries_its_own_cup():
    from _two_arms import pick_and_place_plan, two_arm_scene

    scene = two_arm_scene()
    plan = pick_and_place_plan(scene)
    tl = Timeline(scene, plan)
    starts = plan.step_starts()
    going = tl.at(starts[1] / 2)
    assert going.held_by == (None, None) and dict(going.resting) == {"cupL": "L1", "cupR": "R1"}
    carrying = tl.at((starts[2] + starts[3]) / 2)
    assert carrying.held_by == ("cupL", "cupR") and carrying.resting == ()
    assert carrying.held == "cupL"  # the first robot's
    done = tl.at(tl.duration)
    assert done.held_by == (None, None) and dict(done.resting) == {"cupL": "L2", "cupR": "R2"}


def test_a_plan_naming_a_robot_the_scene_lacks_is_refused():
    from _two_arms import free_moves_plan, two_arm_scene

    scene = two_arm_scene()
    plan = free_moves_plan(scene)
    bad = dataclasses.replace(plan.actions[0], robot="lfet")
    with pytest.raises(UnknownNameError, match=r"'lfet'.*did you mean 'left'"):
        Timeline(scene, dataclasses.replace(plan, actions=(bad,)))


def test_a_version_2_plan_plays_as_before():
    from _timed import as_version_2

    plan = view_plan(move_time=2.0)
    old, new = Timeline(view_scene(), as_version_2(plan)), Timeline(view_scene(), plan)
    assert old.duration == new.duration and old.step_of == (0, 1, 2, 3, 4)
    for t in np.linspace(0.0, new.duration, 41):
        assert old.at(t) == new.at(t)
