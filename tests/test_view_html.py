"""The self-contained page, opened in real headless Chromium with no server running."""

from __future__ import annotations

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
