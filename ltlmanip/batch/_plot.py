"""Plots of task time and |P| against scene size (``pip install 'ltlmanip[plot]'``).

One colour per (abstraction, search); the x axis is the scene size
(objects, locations) of the runs, ordered by objects then locations, as in
the thesis' Table 5.2 sweep; points with the same number of objects are
joined. Error bars are one standard deviation.
"""

from __future__ import annotations

import statistics
from collections import defaultdict
from pathlib import Path

from ltlmanip.errors import InputError

PANELS = (("task_time", "task planning time (s)"), ("generated", "|P| (product nodes generated)"))


def plot_scaling(rows: list[dict], path: str | Path) -> Path:
    """Write a two-panel figure (PNG, SVG or PDF by suffix) and return its path."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise InputError("--plot needs matplotlib: pip install 'ltlmanip[plot]'") from None
    series, sizes = _series(rows)
    if not sizes:
        raise InputError("--plot: no finished run has a scene size and the plotted metrics")
    xs = {size: i for i, size in enumerate(sizes)}
    fig, axes = plt.subplots(1, len(PANELS), figsize=(11, 4))
    for ax, (metric, title) in zip(axes, PANELS, strict=True):
        for k, (name, by_size) in enumerate(sorted(series.items())):
            color = f"C{k}"
            for n_obj in sorted({s[0] for s in by_size}):  # a line per object count
                pts = sorted(
                    (xs[s], v) for s, v in by_size.items() if s[0] == n_obj and v.get(metric)
                )
                if not pts:
                    continue
                ax.errorbar(
                    [x for x, _ in pts],
                    [statistics.fmean(v[metric]) for _, v in pts],
                    yerr=[_sd(v[metric]) for _, v in pts],
                    marker="o",
                    capsize=3,
                    color=color,
                    label=name if n_obj == min(s[0] for s in by_size) else None,
                )
        ax.set_xticks(range(len(sizes)), [f"{o} obj\n{n} loc" for o, n in sizes])
        ax.set_xlabel("scene size")
        ax.set_ylabel(title)
        ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _series(rows: list[dict]):
    series: dict[str, dict] = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    sizes = set()
    for r in rows:
        if r.get("n_objects") is None or r.get("n_locations") is None:
            continue
        if r.get("status") not in ("complete", "partial", "task_only"):
            continue
        size = (r["n_objects"], r["n_locations"])
        sizes.add(size)
        name = f"{r['abstraction']} / {r['search']}"
        for metric, _ in PANELS:
            if isinstance(r.get(metric), int | float):
                series[name][size][metric].append(float(r[metric]))
    return series, sorted(sizes)


def _sd(values: list[float]) -> float:
    return statistics.stdev(values) if len(values) > 1 else 0.0
