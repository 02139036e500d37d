"""Joint positions, velocities and accelerations of a plan over time, with the limits
(``ltlmanip plot``; ``pip install 'ltlmanip[plot]'``).

One robot: one row per joint. Several: one panel per robot, each a row per joint, all
on the plan's clock (:func:`ltlmanip.plan._clock.robot_tracks`: a robot that waits is
drawn at rest); grey lines mark where steps begin.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from ltlmanip.errors import InputError
from ltlmanip.plan._clock import RobotTrack, robot_tracks
from ltlmanip.plan._model import Plan
from ltlmanip.trajectory import dense

COLUMNS = (
    ("position", "lower", "upper", "rad / m"),
    ("velocity", "velocity", "velocity", "rad/s / m/s"),
    ("acceleration", "acceleration", "acceleration", "rad/s² / m/s²"),
)
ROW_HEIGHT = 1.7
"""Inches per joint row."""


def plot_joints(plan: Plan, path: str | Path, *, source: str = "<plan>") -> Path:
    """Write the figure (PNG, SVG or PDF by suffix)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise InputError("plot needs matplotlib: pip install 'ltlmanip[plot]'") from None
    tracks = robot_tracks(plan, source=source)
    starts = plan.step_starts()
    rows = [len(tr.joint_names) for tr in tracks]
    size = (13, ROW_HEIGHT * sum(rows) + 0.6 * len(tracks))
    if len(plan.robots) == 1:
        fig, axes = plt.subplots(rows[0], 3, figsize=size, sharex=True, squeeze=False)
        _panel(axes, tracks[0], _limits(plan, tracks[0].robot), starts)
        what = f"{len(plan.actions)} motions, {starts[-1]:.1f} s"
        fig.suptitle(f"{what}; dashed: limits; grey: action boundaries", fontsize=9)
        fig.tight_layout()
    else:
        fig = plt.figure(figsize=size, layout="constrained")
        panels = fig.subfigures(len(tracks), 1, height_ratios=rows, squeeze=False)[:, 0]
        for sub, tr, n in zip(panels, tracks, rows, strict=True):
            axes = sub.subplots(n, 3, sharex=True, squeeze=False)
            _panel(axes, tr, _limits(plan, tr.robot), starts)
            sub.suptitle(f"robot {tr.robot}", fontsize=10, fontweight="bold")
        what = (
            f"{len(plan.actions)} motions in {len(starts) - 1} steps by {len(tracks)} robots, "
            f"{starts[-1]:.1f} s"
        )
        fig.suptitle(f"{what}; dashed: limits; grey: step boundaries", fontsize=9)
    return _save(plt, fig, Path(path))


def _limits(plan: Plan, robot: str) -> dict:
    """The limits ``robot``'s trajectories were timed with (``options.limits``: flat for
    one robot, by robot name for several)."""
    limits = plan.options.get("limits", {})
    return limits if "lower" in limits else limits.get(robot, {})


def _panel(axes, track: RobotTrack, limits: dict, starts) -> None:
    """One robot's joints, a row each: the quintic between points drawn finely."""
    p = dense(track.points)
    for j, name in enumerate(track.joint_names):
        for col, (values, (what, lo_key, hi_key, unit)) in enumerate(
            zip((p.q, p.v, p.a), COLUMNS, strict=True)
        ):
            ax = axes[j, col]
            ax.plot(p.t, values[:, j], color="C0", lw=1)
            if lo_key in limits and hi_key in limits:
                lo = limits[lo_key][j] * (-1 if lo_key == hi_key else 1)
                for y in (lo, limits[hi_key][j]):
                    ax.axhline(y, color="C3", ls="--", lw=0.8)
            for t in starts[1:-1]:
                ax.axvline(t, color="0.85", lw=0.6, zorder=0)
            ax.grid(True, alpha=0.3)
            if j == 0:
                ax.set_title(f"{what} ({unit})")
            if col == 0:
                ax.set_ylabel(name, fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")


def _save(plt, fig, path: Path) -> Path:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
    os.close(fd)
    try:  # never a half-written figure at ``path``
        fig.savefig(tmp, dpi=100)
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        Path(tmp).unlink(missing_ok=True)
    return path
