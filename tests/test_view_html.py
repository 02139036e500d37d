"""The self-contained page, opened in real headless Chromium with no server running."""

from __future__ import annotations

import numpy as np
import pytest
from _browser import assert_scene_drawn, changed_fraction, page, pixels  # noqa: F401
from _view_scene import view_plan, view_scene

from ltlmanip.errors import OutputExistsError
from ltlmanip.view import write_html

LOADED = (
    "!!document.getElementById('ltlmanip-panel') && !!document.querySelector('canvas')"
    " && !!document.querySelector('.mantine-Slider-root')"
)
PLAYBACK_TIME = (
    "document.querySelector('.mantine-Slider-root').parentElement.querySelector('input').value"
)


def test_write_html_refuses_to_overwrite(tmp_path):
    out = tmp_path / "v.html"
    out.write_text("keep me")
    with pytest.raises(OutputExistsError, match="--force"):
        write_html(view_scene(), None, out)
    assert out.read_text() == "keep me"


def test_page_embeds_everything(tmp_path):
    out = write_html(view_scene(), view_plan(), tmp_path / "v.html")
    text = out.read_text()
    assert "__VISER_EMBED_DATA__" in text and "ltlmanipSeek" in text
    assert "<script src=" not in text  # nothing fetched from elsewhere


@pytest.mark.slow
def test_page_plays_the_plan_without_a_server(tmp_path, page):  # noqa: F811
    out = write_html(view_scene(), view_plan(move_time=1.0), tmp_path / "plan.html")
    page.goto(out.as_uri() + "?t=0.5")
    page.wait_for(LOADED, what="the scene, the playback bar and the action panel")
    early = pixels(page.settled_capture())
    assert page.evaluate(PLAYBACK_TIME) == "0.5"
    panel = page.evaluate("document.getElementById('ltlmanip-panel').innerText")
    assert "move → counter" in panel and "DFA state q0" in panel

    page.evaluate("window.ltlmanipSeek(2.0)")
    page.wait_for(f"{PLAYBACK_TIME} === '2.0'", what="the seek to t=2.0")
    late = pixels(page.settled_capture())
    panel = page.evaluate("document.getElementById('ltlmanip-panel').innerText")
    assert "holding: can" in panel and "DFA state q1" in panel

    assert_scene_drawn(early)
    assert_scene_drawn(late)
    moved = changed_fraction(early, late)
    assert moved > 0.005, f"the arm did not visibly move between t=0.5 and t=2.0 ({moved:.2%})"


@pytest.mark.slow
def test_a_two_robot_page_shows_both_arms_moving_together(tmp_path, page):  # noqa: F811
    from _browser import scene_region
    from _two_arms import free_moves_plan, two_arm_scene

    scene = two_arm_scene()
    plan = free_moves_plan(scene)  # each arm swings outward, away from the other
    out = write_html(scene, plan, tmp_path / "arms.html")
    page.goto(out.as_uri() + "?t=0.0")
    page.wait_for(LOADED, what="the scene, the playback bar and the action panel")
    page.dismiss_notifications()
    home = pixels(page.settled_capture())
    panel = page.evaluate("document.getElementById('ltlmanip-panel').innerText")
    assert "left: move" in panel and "right: move" in panel
    assert "holding: left: nothing, right: nothing" in panel

    page.evaluate("window.ltlmanipSeek(1.4)")  # both swung out (the step ends at 1.49 s)
    page.wait_for(f"{PLAYBACK_TIME} === '1.4'", what="the seek to t=1.4")
    swung = pixels(page.settled_capture())
    assert_scene_drawn(home)
    assert_scene_drawn(swung)
    # The camera looks from the front: right (y < 0) on the left half, left on the right.
    moved = np.abs(scene_region(home) - scene_region(swung)).sum(axis=2) > 60
    w = moved.shape[1]
    halves = {"right": moved[:, : w // 2].mean(), "left": moved[:, w // 2 :].mean()}
    for robot, share in halves.items():
        assert share > 0.005, f"arm {robot} did not visibly move in its half ({share:.2%})"
