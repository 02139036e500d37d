"""Pixel statistics of viewer screenshots, and the Chromium fixture for the browser tests."""

from __future__ import annotations

import io
import os

import numpy as np
import pytest
from PIL import Image

from ltlmanip.view._screenshot import BrowserMissingError, BrowserPage, find_chromium

SIZE = (960, 600)
REQUIRE = "LTLMANIP_REQUIRE_BROWSER"
"""Set to ``1`` (as ``.ci/run`` does after installing Chromium) to fail, not skip, without it."""


def require_chromium() -> None:
    """Skip the test when no Chromium is on PATH; fail it instead when ``$REQUIRE`` is ``1``."""
    try:
        find_chromium()
    except BrowserMissingError as err:
        if os.environ.get(REQUIRE) == "1":
            pytest.fail(f"browser test, and {REQUIRE}=1: {err}")
        pytest.skip(f"browser test: {err} (set {REQUIRE}=1 to fail instead)")


@pytest.fixture
def page():
    """A headless Chromium page (see :func:`require_chromium` for a missing Chromium)."""
    require_chromium()
    with BrowserPage(size=SIZE, timeout=180.0) as p:
        yield p


def pixels(png: bytes) -> np.ndarray:
    """RGB array of a PNG. Shape: (height, width, 3)."""
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=np.int16)


def scene_region(img: np.ndarray) -> np.ndarray:
    """The middle of the canvas: clear of the side panel, notifications and the playback bar."""
    h, w, _ = img.shape
    return img[int(0.30 * h) : int(0.88 * h), int(0.05 * w) : int(0.72 * w)]


def assert_scene_drawn(img: np.ndarray) -> None:
    """The scene region is not blank: many pixels differ from the page background."""
    region = scene_region(img)
    background = img[2, 2]
    differs = np.abs(region - background).sum(axis=2) > 30
    assert differs.mean() > 0.10, f"only {differs.mean():.1%} of the scene region is drawn"
    assert region.std() > 15, f"scene region is nearly uniform (std {region.std():.1f})"


def changed_fraction(a: np.ndarray, b: np.ndarray) -> float:
    """Share of scene-region pixels that differ clearly between two screenshots."""
    diff = np.abs(scene_region(a) - scene_region(b)).sum(axis=2) > 60
    return float(diff.mean())
