"""Render docs/img/hard-<scene>.png for the hard-scene suite (docs/hard-scenes.md).

Plans each scene with the default options, writes its self-contained page and
screenshots it in headless Chromium in the middle of the scene's key action.

    python docs/img/render_hard_scenes.py [SCENE ...]
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from ltlmanip.api import PlanOptions, load_problem, plan_problem
from ltlmanip.errors import NoPlanError
from ltlmanip.view import Timeline, write_html
from ltlmanip.view._screenshot import BrowserPage, page_screenshot

ROOT = Path(__file__).resolve().parents[2]
BEHIND = (-0.9, -0.7, 0.9)
"""Camera from behind the robot: shelves and cabinets open towards it."""
SHOTS = {  # scene -> (action kind, object) shown mid-way, camera direction
    "shelf": (("place", "can"), BEHIND),
    "cabinet": (("place", "can"), BEHIND),
    "clutter": (("place", "cup"), (1.0, -0.6, 0.9)),
    "two_tables": (("hold", "can"), (1.0, -0.2, 0.6)),
    "roof": (("place", "snack"), (1.0, -0.8, 0.55)),
    "no_plan": (None, (1.0, -0.8, 0.55)),
}


def render(name: str, folder: Path) -> Path:
    key, camera = SHOTS[name]
    problem = load_problem(ROOT / f"scenes/{name}.toml", ROOT / f"specs/{name}.ltl")
    try:
        plan = plan_problem(problem, PlanOptions())
    except NoPlanError:
        plan = None  # the scene alone
    html = write_html(problem.scene, plan, folder / f"{name}.html", force=True, camera=camera)
    at = 0.0
    if plan is not None and key is not None:
        timeline = Timeline(problem.scene, plan)
        k = next(i for i, a in enumerate(plan.actions) if (a.kind, a.obj) == key)
        at = (timeline.action_start(k) + timeline.action_start(k + 1)) / 2
    out = ROOT / f"docs/img/hard-{name}.png"
    if plan is None:  # no panel or playback bar to wait for
        with BrowserPage(timeout=300.0) as page:
            page.goto(html.resolve().as_uri())
            time.sleep(3.0)
            page.dismiss_notifications()
            out.write_bytes(page.settled_capture())
        return out
    return page_screenshot(html, out, at=at)


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        for scene in sys.argv[1:] or list(SHOTS):
            print(render(scene, Path(tmp)))
