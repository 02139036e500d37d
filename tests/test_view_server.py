"""The live view: a real viser server seen by real headless Chromium."""

from __future__ import annotations

import time

import numpy as np
import pytest
from _browser import assert_scene_drawn, changed_fraction, page, pixels  # noqa: F401
from _view_scene import view_plan, view_scene

from ltlmanip.errors import InputError
from ltlmanip.view import serve

PANEL = "document.body.innerText"


def test_serve_picks_a_free_port_and_stops():
    with serve(view_scene()) as server:
        assert server.url.startswith("http://127.0.0.1:")
        assert int(server.url.rsplit(":", 1)[1]) > 0


def test_a_taken_port_is_a_clear_error():
    with serve(view_scene()) as first:
        port = int(first.url.rsplit(":", 1)[1])
        with pytest.raises(InputError, match=f"port {port} .* in use"):
            serve(view_scene(), port=port)


def test_seek_and_playback_move_the_clock():
    with serve(view_scene(), view_plan(move_time=1.0)) as server:
        server.pause()
        server.seek(2.25)
        assert server.time == 2.25
        server.seek(99.0)
        assert server.time == server.timeline.duration
        server.seek(0.0)
        server.play()
        end = time.monotonic() + 60  # wait for the playback thread's tick; only ends a hang
        while server.time == 0.0:
            assert time.monotonic() < end, "playback did not advance the clock"
            time.sleep(0.01)


def test_held_object_rides_with_the_gripper():
    scene = view_scene()
    with serve(scene, view_plan(move_time=1.0)) as server:
        server.pause()
        can = server.drawing.objects["can"]
        server.seek(0.5)  # moving to the counter: the can rests there
        assert can.visible and np.allclose(can.position, scene.location("counter").pose.xyz)
        t = server.timeline.action_start(2) + 0.5  # halfway through "hold can -> trash"
        server.seek(t)
        moment = server.timeline.at(t)
        assert moment.held == "can"
        T_world_ee = server.drawing.robot.T_world_ee(moment.config)
        T_world_can = T_world_ee @ np.linalg.inv(scene.object("can").grasp.matrix())
        assert can.visible and np.allclose(can.position, T_world_can[:3, 3], atol=1e-6)
        assert not np.allclose(can.position, scene.location("counter").pose.xyz, atol=0.05)


@pytest.mark.slow
def test_live_view_shows_scene_timeline_and_motion(page):  # noqa: F811
    with serve(view_scene(), view_plan(move_time=1.0)) as server:
        server.pause()
        server.seek(0.5)
        page.goto(server.url)
        page.wait_for(
            f"!!document.querySelector('canvas') && {PANEL}.includes('DFA state')",
            what="the canvas and the status panel",
        )
        early = pixels(page.settled_capture())
        text = page.evaluate(PANEL)
        assert "time (s)" in text and "speed" in text, "no playback controls in the panel"
        assert "move → counter" in text

        server.seek(2.0)
        page.wait_for(
            f"{PANEL}.includes('holding** can') || {PANEL}.includes('holding can')",
            what="the status after seeking to t=2.0",
        )
        late = pixels(page.settled_capture())
        assert "q1" in page.evaluate(PANEL)

    assert_scene_drawn(early)
    assert_scene_drawn(late)
    moved = changed_fraction(early, late)
    assert moved > 0.005, f"the arm did not visibly move between t=0.5 and t=2.0 ({moved:.2%})"


def test_two_robots_are_drawn_and_each_carries_its_cup():
    from _two_arms import pick_and_place_plan, two_arm_scene

    from ltlmanip.view._panel import status_markdown

    scene = two_arm_scene()
    plan = pick_and_place_plan(scene)
    with serve(scene, plan) as server:
        server.pause()
        assert [r.spec.name for r, _ in server.drawing.robots] == ["left", "right"]
        starts = plan.step_starts()
        t = (starts[2] + starts[3]) / 2  # both carrying
        server.seek(t)
        moment = server.timeline.at(t)
        for (robot, _), config, cup in zip(
            server.drawing.robots, moment.configs, ("cupL", "cupR"), strict=True
        ):
            T_world_cup = robot.T_world_ee(config) @ np.linalg.inv(scene.object(cup).grasp.matrix())
            frame = server.drawing.objects[cup]
            assert frame.visible and np.allclose(frame.position, T_world_cup[:3, 3], atol=1e-6)
        assert "holding** left: cupL, right: cupR" in status_markdown(server.timeline, moment)
