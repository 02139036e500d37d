"""Headless Chromium: screenshots and DOM dumps of the view, for tests and docs.

Flags as in DEVELOPERS.md. Chromium's virtual time makes a page's clock (and so
the self-contained page's playback) advance by exactly ``budget_ms``.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import signal
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

from ltlmanip.errors import LtlManipError

CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome")
FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
)


class BrowserMissingError(LtlManipError):
    """No headless Chromium on PATH."""


def find_chromium() -> str:
    """Path of a Chromium binary; raises BrowserMissingError naming what to install."""
    for name in CHROMIUM_NAMES:
        path = shutil.which(name)
        if path:
            return path
    raise BrowserMissingError(
        f"no Chromium found on PATH (looked for {', '.join(CHROMIUM_NAMES)}); "
        "install it, e.g. `apt-get install -y chromium`"
    )


def _run(url: str, extra: list[str], budget_ms: int, timeout: float) -> tuple[int, str, str]:
    """(exit code, stdout, stderr tail) of one headless Chromium run."""
    with tempfile.TemporaryDirectory(prefix="ltlmanip-chromium-") as profile:
        cmd = [
            find_chromium(),
            *FLAGS,
            f"--user-data-dir={profile}",
            f"--virtual-time-budget={budget_ms}",
            *extra,
            url,
        ]
        out_path, err_path = Path(profile) / "stdout.txt", Path(profile) / "stderr.txt"
        with out_path.open("w") as out, err_path.open("w") as err:
            # Files, not pipes: Chromium's helper processes may outlive it holding pipes open.
            proc = subprocess.Popen(
                cmd, stdin=subprocess.DEVNULL, stdout=out, stderr=err, start_new_session=True
            )
            try:
                code = proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
                raise LtlManipError(
                    f"chromium did not finish {url} within {timeout:.0f} s"
                ) from None
        return code, out_path.read_text(), err_path.read_text()[-800:]


def screenshot(
    url: str,
    out: str | Path,
    *,
    budget_ms: int = 4000,
    size: tuple[int, int] = (1280, 800),
    timeout: float = 120.0,
) -> Path:
    """Save a PNG of ``url`` after ``budget_ms`` of virtual time."""
    out = Path(out).resolve()
    extra = [f"--screenshot={out}", f"--window-size={size[0]},{size[1]}"]
    out.unlink(missing_ok=True)
    _, _, err = _run(url, extra, budget_ms, timeout)
    if not out.exists():
        raise LtlManipError(f"chromium wrote no screenshot of {url}: {err}")
    return out


def dump_dom(url: str, *, budget_ms: int = 4000, timeout: float = 120.0) -> str:
    """The page's DOM as HTML after ``budget_ms`` of virtual time."""
    code, dom, err = _run(url, ["--dump-dom", "--window-size=1280,800"], budget_ms, timeout)
    if code != 0 or not dom:
        raise LtlManipError(f"chromium could not dump {url}: {err}")
    return dom


class BrowserPage:
    """One headless Chromium page driven over the DevTools protocol.

    Unlike ``--screenshot`` runs this waits in real time for the page to settle,
    so a software-rendered WebGL canvas is captured after it finished drawing.
    """

    def __init__(self, *, size: tuple[int, int] = (1280, 800), timeout: float = 120.0):
        import websockets.sync.client  # viser's dependency; only used here

        self.timeout = timeout
        self._profile = tempfile.TemporaryDirectory(prefix="ltlmanip-chromium-")
        cmd = [
            find_chromium(),
            *FLAGS,
            f"--user-data-dir={self._profile.name}",
            "--remote-debugging-port=0",
            f"--window-size={size[0]},{size[1]}",
            "about:blank",
        ]
        log = open(Path(self._profile.name) / "stderr.txt", "w")  # noqa: SIM115
        self._proc = subprocess.Popen(
            cmd, stdin=subprocess.DEVNULL, stdout=log, stderr=log, start_new_session=True
        )
        port = self._devtools_port()
        page = self._page_ws(port)
        self._ws = websockets.sync.client.connect(page, max_size=None, open_timeout=timeout)
        self._id = 0
        self.call("Page.enable")
        self.call(
            "Emulation.setDeviceMetricsOverride",
            width=size[0],
            height=size[1],
            deviceScaleFactor=1,
            mobile=False,
        )

    def _devtools_port(self) -> int:
        marker = Path(self._profile.name) / "DevToolsActivePort"
        deadline = time.monotonic() + self.timeout
        while time.monotonic() < deadline:
            if marker.exists() and marker.read_text().strip():
                return int(marker.read_text().split()[0])
            if self._proc.poll() is not None:
                break
            time.sleep(0.1)
        self.close()
        raise LtlManipError("chromium did not open its DevTools port")

    def _page_ws(self, port: int) -> str:
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as r:
            targets = json.load(r)
        return next(t["webSocketDebuggerUrl"] for t in targets if t["type"] == "page")

    def call(self, method: str, **params) -> dict:
        """Send one DevTools command and return its result (events are skipped)."""
        self._id += 1
        self._ws.send(json.dumps({"id": self._id, "method": method, "params": params}))
        while True:
            msg = json.loads(self._ws.recv(timeout=self.timeout))
            if msg.get("id") == self._id:
                if "error" in msg:
                    raise LtlManipError(f"chromium {method}: {msg['error']}")
                return msg.get("result", {})

    def goto(self, url: str) -> None:
        self.call("Page.navigate", url=url)

    def evaluate(self, expression: str):
        """Value of a JavaScript expression in the page."""
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        return result.get("result", {}).get("value")

    def wait_for(self, expression: str, *, what: str) -> None:
        """Poll until ``expression`` is truthy; raise naming ``what`` on timeout."""
        deadline = time.monotonic() + self.timeout
        while not self.evaluate(expression):
            if time.monotonic() > deadline:
                raise LtlManipError(f"page never showed {what} within {self.timeout:.0f} s")
            time.sleep(0.2)

    def dismiss_notifications(self) -> None:
        """Close viser's toasts (e.g. 'Software WebGL rendering detected')."""
        self.evaluate(
            "document.querySelectorAll('.mantine-Notification-closeButton')"
            ".forEach(function (b) { b.click(); })"
        )

    def capture(self) -> bytes:
        """PNG bytes of the page as it is now."""
        return base64.b64decode(self.call("Page.captureScreenshot", format="png")["data"])

    def settled_capture(self, *, interval: float = 0.7, tries: int = 30) -> bytes:
        """Capture until two consecutive screenshots are identical (drawing finished)."""
        previous = self.capture()
        for _ in range(tries):
            time.sleep(interval)
            current = self.capture()
            if current == previous:
                return current
            previous = current
        return previous

    def close(self) -> None:
        ws = getattr(self, "_ws", None)
        if ws is not None:
            ws.close()
        if self._proc.poll() is None:
            os.killpg(self._proc.pid, signal.SIGKILL)
            self._proc.wait()
        self._profile.cleanup()

    def __enter__(self) -> BrowserPage:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def page_screenshot(
    html: str | Path, out: str | Path, *, at: float, size: tuple[int, int] = (1280, 800)
) -> Path:
    """Screenshot a page written by ``write_html``, paused at ``at`` seconds (docs images)."""
    out = Path(out)
    with BrowserPage(size=size, timeout=300.0) as page:
        page.goto(f"{Path(html).resolve().as_uri()}?t={at}")
        page.wait_for(
            "!!document.getElementById('ltlmanip-panel')"
            " && !!document.querySelector('.mantine-Slider-root')",
            what="the plan's panel and playback bar",
        )
        time.sleep(1.0)
        page.dismiss_notifications()
        out.write_bytes(page.settled_capture())
    return out


if __name__ == "__main__":  # python -m ltlmanip.view._screenshot PAGE.html OUT.png SECONDS
    import sys

    print(page_screenshot(sys.argv[1], sys.argv[2], at=float(sys.argv[3])))
