"""One call for commands that end by showing a plan (``plan --view`` / ``plan --html``)."""

from __future__ import annotations

import threading
from collections.abc import Callable
from pathlib import Path

from ltlmanip.plan import Plan
from ltlmanip.scene import Scene
from ltlmanip.view._record import write_html
from ltlmanip.view._server import serve


def show_plan(
    scene: Scene,
    plan: Plan | None = None,
    *,
    html: str | Path | None = None,
    force: bool = False,
    view: bool | None = None,
    host: str = "127.0.0.1",
    port: int | None = None,
    announce: Callable[[str], None] = print,
    until: threading.Event | None = None,
) -> Path | None:
    """Write ``html`` (if given) and/or serve the live view until interrupted.

    ``view`` defaults to True when no ``html`` is given. The live view's URL is
    passed to ``announce``; serving blocks until Ctrl-C (KeyboardInterrupt is
    re-raised after the server stopped) or until ``until`` is set.
    Returns the written HTML path, if any.
    """
    written = write_html(scene, plan, html, force=force) if html is not None else None
    if written is not None:
        announce(f"wrote {written}")
    if view is None:
        view = html is None
    if view:
        server = serve(scene, plan, host=host, port=port)
        announce(f"viewer at {server.url} (Ctrl-C to stop)")
        try:
            stop = until or threading.Event()
            while not stop.wait(0.5):
                pass
        finally:
            server.stop()
    return written
