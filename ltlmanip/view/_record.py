"""A self-contained HTML page that plays a plan with no server (viser's scene serializer)."""

from __future__ import annotations

import logging
from pathlib import Path

import viser

from ltlmanip._output import write_output
from ltlmanip.errors import OutputExistsError
from ltlmanip.plan import Plan
from ltlmanip.scene import Scene
from ltlmanip.view._draw import SceneDrawing
from ltlmanip.view._panel import overlay_js
from ltlmanip.view._quiet import start_server, stop_server
from ltlmanip.view._timeline import Timeline

log = logging.getLogger(__name__)

RECORD_FPS = 20.0
"""Frames per second of plan time written into the page."""


def record_html(
    scene: Scene, plan: Plan | None = None, *, fps: float = RECORD_FPS, camera=None
) -> str:
    """The HTML text of a page showing ``scene`` and playing ``plan`` in a loop.

    ``camera``: direction (x, y, z) from the workspace centre to the camera
    (default :data:`~ltlmanip.view._draw.CAMERA`, in front of the robot).
    """
    timeline = Timeline(scene, plan)
    server = start_server("127.0.0.1", None)
    try:
        drawing = SceneDrawing(server, scene, camera=camera)
        drawing.show(timeline.at(0.0))  # the state the serializer's snapshot starts from
        serializer = server.get_scene_serializer()
        run_js = server._websock_server.queue_message  # the only route for recorded JS
        last_panel = None
        previous = 0.0
        for t in timeline.sample_times(fps):
            serializer.insert_sleep(t - previous)
            previous = t
            moment = timeline.at(t)
            drawing.show(moment)
            panel = (moment.step, moment.held_by, moment.dfa_state)
            if plan is not None and panel != last_panel:
                run_js(viser._messages.RunJavascriptMessage(source=overlay_js(timeline, moment)))
                last_panel = panel
        if plan is not None:
            serializer.insert_sleep(max(timeline.duration - previous, 0.0))
        return _with_seek_param(serializer.as_html())
    finally:
        stop_server(server)


def write_html(
    scene: Scene, plan: Plan | None, path: str | Path, *, force: bool = False, camera=None
) -> Path:
    """Write the self-contained page to ``path``; refuses to overwrite unless ``force``.

    ``camera``: as for :func:`record_html`.
    """
    path = Path(path)
    if path.exists() and not force:
        raise OutputExistsError(path)
    text = record_html(scene, plan, camera=camera)
    write_output(path, text, force=force)
    log.info("wrote %s (%d bytes)", path, len(text))
    return path


_SEEK_JS = """<script>
// ltlmanip: open the page paused at ?t=SECONDS by typing it into viser's playback time box.
// window.ltlmanipSeek(t) does the same from a console (or a test driving the page).
window.ltlmanipSeek = function (t) {
  var tries = 0;
  var timer = setInterval(function () {
    var slider = document.querySelector(".mantine-Slider-root");
    var input = slider && slider.parentElement.querySelector("input");
    if (input || ++tries > 600) clearInterval(timer);
    if (!input) return;
    var setter = Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, "value").set;
    setter.call(input, String(t));
    input.dispatchEvent(new Event("input", { bubbles: true }));
    input.blur();
  }, 50);
};
(function () {
  var t = parseFloat(new URLSearchParams(window.location.search).get("t"));
  if (isFinite(t)) window.ltlmanipSeek(t);
})();
</script>"""


def _with_seek_param(page: str) -> str:
    """Add the ``?t=`` URL parameter (open paused at that time) to viser's page."""
    head, sep, tail = page.rpartition("</body>")
    return head + _SEEK_JS + sep + tail if sep else page + _SEEK_JS
