"""Headless Chromium: screenshots and DOM dumps of the view, for tests and docs.

Flags as in DEVELOPERS.md. Chromium's virtual time makes a page's clock (and so
the self-contained page's playback) advance by exactly ``budget_ms``.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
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
    "--hide-scrollbars",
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


def _run(url: str, extra: list[str], budget_ms: int, timeout: float) -> subprocess.CompletedProcess:
    with tempfile.TemporaryDirectory(prefix="ltlmanip-chromium-") as profile:
        cmd = [
            find_chromium(),
            *FLAGS,
            f"--user-data-dir={profile}",
            f"--virtual-time-budget={budget_ms}",
            *extra,
            url,
        ]
        return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, check=False)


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
    proc = _run(url, extra, budget_ms, timeout)
    if not out.exists():
        raise LtlManipError(f"chromium wrote no screenshot of {url}: {proc.stderr[-800:]}")
    return out


def dump_dom(url: str, *, budget_ms: int = 4000, timeout: float = 120.0) -> str:
    """The page's DOM as HTML after ``budget_ms`` of virtual time."""
    proc = _run(url, ["--dump-dom", "--window-size=1280,800"], budget_ms, timeout)
    if proc.returncode != 0 or not proc.stdout:
        raise LtlManipError(f"chromium could not dump {url}: {proc.stderr[-800:]}")
    return proc.stdout
