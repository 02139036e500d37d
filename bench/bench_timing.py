"""Cost of time-parameterising a plan against its motion planning; prints a table.

    python bench/bench_timing.py [--scene scenes/serving.toml] [--spec specs/serving_phi4.ltl]
                                 [--runs 3]

Each row is one ``plan`` run (seed 0; OMPL honours one seed per process):
Tmotion (the loop's motion-planning time), Ttiming (blending + TOPP-RA +
dense re-check of every timed trajectory, measured in the same run) and their
ratio, with the plan's trajectory points and executed duration. The last
columns split Ttiming into TOPP-RA, the dense collision re-check, and the
rest (sampling, limit checks). TOPP-RA is ltlmanip's numpy one
(``trajectory/_reach.py``); the last line measures what importing toppra, which
plans no longer do, costs a fresh interpreter.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import ltlmanip.trajectory._reach as reach  # noqa: E402
import ltlmanip.trajectory._timing as timing  # noqa: E402
from ltlmanip.api import PlanOptions, plan_files  # noqa: E402

SPENT: dict[str, float] = {}


def instrument(module, name: str, key: str) -> None:
    """Accumulate the wall time of ``module.name`` calls in ``SPENT[key]``."""
    inner = getattr(module, name)

    def timed(*args, **kwargs):
        t = time.perf_counter()
        try:
            return inner(*args, **kwargs)
        finally:
            SPENT[key] = SPENT.get(key, 0.0) + time.perf_counter() - t

    setattr(module, name, timed)


def import_seconds() -> float:
    code = (
        "import time, numpy; t = time.perf_counter(); import toppra; print(time.perf_counter() - t)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(out.stdout)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default=str(ROOT / "scenes" / "serving.toml"))
    ap.add_argument("--spec", default=str(ROOT / "specs" / "serving_phi4.ltl"))
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    instrument(reach.TimeOptimal, "__call__", "topp")
    instrument(timing, "_first_invalid", "check")

    print(f"{Path(args.scene).name} + {Path(args.spec).name}")
    print(
        f"{'run':>4} {'Tmotion s':>10} {'Ttiming s':>10} {'ratio':>6} {'points':>7} {'exec s':>7}"
        f" {'TOPP-RA s':>10} {'re-check s':>10} {'rest s':>7}"
    )
    ratios = []
    for seed in range(args.runs):
        SPENT.clear()
        t0 = time.perf_counter()
        plan = plan_files(args.scene, args.spec, PlanOptions())
        wall = time.perf_counter() - t0
        trajs = [a.trajectory for a in plan.actions if a.trajectory is not None]
        t = plan.totals
        ratios.append(t.timing_time / t.motion_time)
        topp_s, check_s = SPENT.get("topp", 0.0), SPENT.get("check", 0.0)  # absent: never called
        print(
            f"{seed:>4} {t.motion_time:>10.2f} {t.timing_time:>10.2f} {ratios[-1]:>6.2f} "
            f"{sum(len(x.times) for x in trajs):>7} {sum(x.duration for x in trajs):>7.1f}"
            f" {topp_s:>10.2f} {check_s:>10.2f}"
            f" {t.timing_time - topp_s - check_s:>7.2f}   (wall {wall:.1f} s)"
        )
    print(f"median Ttiming / Tmotion: {statistics.median(ratios):.2f}")
    print(f"import toppra in a fresh interpreter: {import_seconds():.2f} s")


if __name__ == "__main__":
    main()
