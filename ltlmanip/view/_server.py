"""The live view: a viser server showing a scene and playing a plan with GUI controls."""

from __future__ import annotations

import logging
import threading
import time

from ltlmanip.plan import Plan
from ltlmanip.scene import Scene
from ltlmanip.view._draw import SceneDrawing
from ltlmanip.view._panel import actions_markdown, stats_markdown, status_markdown
from ltlmanip.view._quiet import start_server, stop_server
from ltlmanip.view._timeline import Timeline

log = logging.getLogger(__name__)

SPEEDS = ("0.25x", "0.5x", "1x", "2x", "4x")
TICK = 1.0 / 30.0
"""Seconds between playback updates."""


class ViewServer:
    """A running view. ``url`` is where to point a browser; ``stop()`` shuts it down."""

    def __init__(
        self,
        scene: Scene,
        plan: Plan | None = None,
        *,
        host: str = "127.0.0.1",
        port: int | None = None,
        autoplay: bool = True,
    ):
        self.timeline = Timeline(scene, plan)
        self.server = start_server(host, port)
        self.server.gui.configure_theme(control_width="large")
        self.drawing = SceneDrawing(self.server, scene)
        self._lock = threading.Lock()
        self._time = 0.0
        self._playing = autoplay and plan is not None
        self._speed = 1.0
        self._panel_key: tuple[int, int, tuple[str | None, ...]] | None = None
        self._stop = threading.Event()
        self._build_gui(plan)
        self.seek(0.0)
        self._thread = threading.Thread(target=self._run, name="ltlmanip-view", daemon=True)
        self._thread.start()

    @property
    def url(self) -> str:
        host = self.server.get_host()
        host = "127.0.0.1" if host in ("0.0.0.0", "") else host
        return f"http://{host}:{self.server.get_port()}"

    @property
    def time(self) -> float:
        """Current playback time in seconds."""
        return self._time

    def play(self) -> None:
        self._playing = self.timeline.duration > 0
        self._sync_play_button()

    def pause(self) -> None:
        self._playing = False
        self._sync_play_button()

    def seek(self, t: float) -> None:
        """Show the plan at time ``t`` (seconds, clamped)."""
        with self._lock:
            self._time = min(max(float(t), 0.0), self.timeline.duration)
            moment = self.timeline.at(self._time)
            with self.server.atomic():
                self.drawing.show(moment)
            if self._slider is not None:
                # viser 1.1 defines the value setter after another method, so mypy sees
                # the property as read-only (it is not: this is viser's own API).
                self._slider.value = round(self._time, 2)  # type: ignore[misc]
            key = (moment.step, moment.dfa_state, moment.held_by)
            if key != self._panel_key:
                self._actions_md.content = actions_markdown(self.timeline, moment)
                self._panel_key = key
            self._status_md.content = status_markdown(self.timeline, moment)

    def stop(self) -> None:
        """Stop playback and the server (idempotent)."""
        self._stop.set()
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(timeout=2.0)
        stop_server(self.server)

    def __enter__(self) -> ViewServer:
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    def _build_gui(self, plan: Plan | None) -> None:
        gui = self.server.gui
        self._slider = None
        self._play_button = None
        if plan is not None:
            with gui.add_folder("Playback"):
                self._play_button = gui.add_button("Pause" if self._playing else "Play")
                self._play_button.on_click(lambda _: self._toggle())
                self._slider = gui.add_slider(
                    "time (s)", 0.0, round(self.timeline.duration, 2), 0.05, 0.0
                )
                self._slider.on_update(self._on_slider)
                speed = gui.add_dropdown("speed", SPEEDS, initial_value="1x")
                speed.on_update(lambda e: setattr(self, "_speed", float(e.target.value[:-1])))
        self._status_md = gui.add_markdown("")
        with gui.add_folder("Actions"):
            self._actions_md = gui.add_markdown("")
        if plan is not None:
            with gui.add_folder("Planner iterations", expand_by_default=False):
                gui.add_markdown(stats_markdown(plan))

    def _toggle(self) -> None:
        if self._playing:
            self.pause()
        else:
            self.play()

    def _sync_play_button(self) -> None:
        if self._play_button is not None:
            self._play_button.label = "Pause" if self._playing else "Play"

    def _on_slider(self, event) -> None:
        if event.client is None:  # our own update from seek()
            return
        self.pause()
        self.seek(event.target.value)

    def _run(self) -> None:
        last = time.monotonic()
        while not self._stop.wait(TICK):
            now = time.monotonic()
            dt, last = now - last, now
            if not self._playing:
                continue
            t = self._time + dt * self._speed
            if t > self.timeline.duration:
                t = 0.0
            try:
                self.seek(t)
            except Exception:  # keep the server alive; the log says what broke
                log.exception("playback update failed")
                self._playing = False


def serve(
    scene: Scene, plan: Plan | None = None, *, host: str = "127.0.0.1", port: int | None = None
) -> ViewServer:
    """Start the live view on ``host``:``port`` (a free port if None); returns at once."""
    return ViewServer(scene, plan, host=host, port=port)
