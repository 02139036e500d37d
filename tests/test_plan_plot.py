"""The joint plot is a real PNG (real matplotlib) with a row per joint."""

from __future__ import annotations

import pytest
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


def test_two_robots_get_a_panel_each_on_the_plans_clock(tmp_path):
    import matplotlib.pyplot as plt
    from _two_arms import pick_and_place_plan, two_arm_scene

    plan = pick_and_place_plan(two_arm_scene())
    figures = []
    original = plt.close
    with pytest.MonkeyPatch.context() as mp:  # look at the figure before it is closed
        mp.setattr(plt, "close", lambda fig=None: figures.append(fig) or original(fig))
        out = plot_joints(plan, tmp_path / "arms.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with Image.open(out) as img:
        assert img.size[1] > 14 * 150  # seven joint rows per robot
    (fig,) = figures
    panels = fig.subfigs
    assert [p._suptitle.get_text() for p in panels] == ["robot left", "robot right"]
    starts = plan.step_starts()
    for panel in panels:
        ax = panel.axes[0]
        lo, hi = ax.get_xlim()
        assert lo <= 0.0 and hi >= starts[-1]  # both on the whole plan's clock
        marks = sorted(
            line.get_xdata()[0]
            for line in ax.lines
            if line.get_linestyle() == "-" and len(set(line.get_xdata())) == 1
        )
        assert marks == pytest.approx(list(starts[1:-1]))  # the step boundaries
    assert "6 steps by 2 robots" in fig._suptitle.get_text()


def test_a_version_2_plan_plots_as_before(tmp_path):
    from _timed import as_version_2

    out = plot_joints(as_version_2(timed_plan()), tmp_path / "v2.png")
    with Image.open(out) as img, Image.open(plot_joints(timed_plan(), tmp_path / "v3.png")) as new:
        assert img.size == new.size
