"""Joint positions, velocities and accelerations of a plan over time, with the limits
(``ltlmanip plot``; ``pip install 'ltlmanip[plot]'``)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from ltlmanip.errors import InputError
from ltlmanip.plan._export import timed_trajectories
from ltlmanip.plan._model import Plan
from ltlmanip.trajectory import Points, dense

COLUMNS = (
    ("position", "lower", "upper", "rad / m"),
    ("velocity", "velocity", "velocity", "rad/s / m/s"),
    ("acceleration", "acceleration", "acceleration", "rad/s² / m/s²"),
)


def plot_joints(plan: Plan, path: str | Path, *, source: str = "<plan>") -> Path:
    """Write one row per joint, one column per quantity (PNG, SVG or PDF by suffix)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise InputError("plot needs matplotlib: pip install 'ltlmanip[plot]'") from None
    trajs = timed_trajectories(plan, source=source)
    names = trajs[0].joint_names
    limits = plan.options.get("limits", {})
    fig, axes = plt.subplots(
        len(names), 3, figsize=(13, 1.7 * len(names) + 0.6), sharex=True, squeeze=False
    )
    start, starts = 0.0, []
    for traj in trajs:  # the quintic between points, drawn finely
        p = dense(Points.of(traj.times, traj.positions, traj.velocities, traj.accelerations))
        for j in range(len(names)):
            for col, values in enumerate((p.q, p.v, p.a)):
                axes[j, col].plot(start + p.t, values[:, j], color="C0", lw=1)
        starts.append(start)
        start += traj.duration
    for j, name in enumerate(names):
        for col, (what, lo_key, hi_key, unit) in enumerate(COLUMNS):
            ax = axes[j, col]
            if lo_key in limits and hi_key in limits:
                lo = limits[lo_key][j] * (-1 if lo_key == hi_key else 1)
                for y in (lo, limits[hi_key][j]):
                    ax.axhline(y, color="C3", ls="--", lw=0.8)
            for t in starts[1:]:
                ax.axvline(t, color="0.85", lw=0.6, zorder=0)
            ax.grid(True, alpha=0.3)
            if j == 0:
                ax.set_title(f"{what} ({unit})")
            if col == 0:
                ax.set_ylabel(name, fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(
        f"{len(trajs)} motions, {start:.1f} s; dashed: limits; grey: action boundaries",
        fontsize=9,
    )
    fig.tight_layout()
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
    os.close(fd)
    try:  # never a half-written figure at ``path``
        fig.savefig(tmp, dpi=100)
        os.replace(tmp, path)
    finally:
        plt.close(fig)
        Path(tmp).unlink(missing_ok=True)
    return path
