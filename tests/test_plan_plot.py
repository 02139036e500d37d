"""The joint plot is a real PNG (real matplotlib) with a row per joint."""

from __future__ import annotations

from _timed import timed_plan
from PIL import Image

from ltlmanip.plan._plot import plot_joints


def test_the_plot_is_a_png_with_a_row_per_joint(tmp_path):
    out = plot_joints(timed_plan(), tmp_path / "joints.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with Image.open(out) as img:
        width, height = img.size
    assert width > 1000 and height > 7 * 150  # seven joint rows
    assert [p.name for p in tmp_path.iterdir()] == ["joints.png"]  # no temp file left
