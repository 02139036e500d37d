"""The synergy loop over the hard-scene suite, with its mechanisms switched off one at a time.

Every (scene, configuration) is a fresh process (OMPL seeds once per
process), run to completion or proof of no plan; every plan is validated
independently (outside the timings). Configurations, all in the same run so
their ratios are meaningful on a noisy machine:

    full        the default loop: segment cache, resumed queries, per-pair bans,
                grasp choice, A*
    no-cache    solved segments are planned again in every guide (cache=False)
    no-resume   a timed-out query asked again starts from an empty tree
    transition  infeasible grasps/places learned per transition, not per pair
    thesis      thesis-like: per transition, no resume, first grasp only, Dijkstra

Columns: status, iterations, segments solved (cached) / timed out /
infeasible summed over iterations, pairs banned, Ttask, Tmotion, wall (the
loop, without process start-up), and how many of the complete plans
validated ('2/2'; '-': no plan, or a partial one at the time limit). Means
over the seeds; status lists every seed's outcome.

    python bench/bench_loop.py [--seeds 0] [--configs full,transition] [--scenes shelf,roof]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

SCENES = ("shelf", "cabinet", "clutter", "two_tables", "roof", "no_plan")
"""The hard suite: scenes/<name>.toml with specs/<name>.ltl."""

CONFIGS: dict[str, dict] = {
    "full": {},
    "no-cache": {"cache": False},
    "no-resume": {"resume": False},
    "transition": {"learn": "transition"},
    "thesis": {"learn": "transition", "resume": False, "grasps": "first", "search": "dijkstra"},
}
"""Configuration name -> LoopConfig switches (and 'search', a PlanOptions field)."""


def child(scene: str, config: str, seed: int, time_limit: float) -> dict:
    """One run in this process; returns the row's numbers."""
    from ltlmanip.api import PlanOptions, load_problem, plan_problem
    from ltlmanip.errors import NoPlanError
    from ltlmanip.motion import build_backend
    from ltlmanip.plan import PlanStatus
    from ltlmanip.plan._validate import validate_plan
    from ltlmanip.synergy._loop import LoopConfig

    switches = dict(CONFIGS[config])
    search = switches.pop("search", "astar")
    problem = load_problem(ROOT / f"scenes/{scene}.toml", ROOT / f"specs/{scene}.ltl")
    options = PlanOptions(
        search=search, seed=seed, time_limit=time_limit, loop=LoopConfig(**switches)
    )
    backend = build_backend(problem.scene, seed=seed)
    t0 = time.perf_counter()
    try:
        plan = plan_problem(problem, options, backend=backend)
    except NoPlanError as err:
        wall = time.perf_counter() - t0
        its, status, valid = err.iterations, "no_plan", None
        task = sum(i.task_time for i in its)
    else:
        wall = time.perf_counter() - t0
        its, status = plan.iterations, plan.status.value
        task = plan.totals.task_time
        complete = plan.status is PlanStatus.COMPLETE  # a partial plan is cut short
        valid = (
            validate_plan(problem.scene, problem.dfa, plan, backend, formula=problem.formula).ok
            if complete
            else None
        )
    finally:
        backend.close()
    return {
        "status": status,
        "iterations": len(its),
        "solved": sum(i.solved for i in its),
        "cached": sum(i.cached for i in its),
        "timed_out": sum(i.timed_out for i in its),
        "infeasible": sum(i.infeasible for i in its),
        "banned": sum(i.banned_pairs for i in its),
        "task": task,
        "motion": sum(i.motion_time for i in its),
        "wall": wall,
        "valid": valid,
    }


def run(scene: str, config: str, seed: int, time_limit: float) -> dict:
    cmd = [sys.executable, __file__, "--child", scene, config, str(seed), str(time_limit)]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise SystemExit(f"{scene} {config} seed {seed} failed:\n{proc.stderr}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def _mean(rows: list[dict], key: str) -> float:
    return statistics.mean(r[key] for r in rows)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--seeds", default="0", help="comma-separated OMPL seeds (means over them)")
    ap.add_argument("--configs", default=",".join(CONFIGS))
    ap.add_argument("--scenes", default=",".join(SCENES))
    ap.add_argument("--time-limit", type=float, default=60.0, help="seconds per run")
    ap.add_argument("--child", nargs=4, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        scene, config, seed, limit = args.child
        print(json.dumps(child(scene, config, int(seed), float(limit))))
        return
    seeds = [int(s) for s in args.seeds.split(",")]
    configs = args.configs.split(",")
    header = (
        f"{'scene':<11} {'config':<11} {'status':<9} {'iters':>6} {'solved':>7} {'cached':>6} "
        f"{'t/out':>5} {'infeas':>6} {'banned':>6} {'Ttask':>7} {'Tmotion':>7} {'wall':>7} "
        f"{'valid':>5}"
    )
    print(header)
    print("-" * len(header))
    totals: dict[str, list[dict]] = {c: [] for c in configs}
    for scene in args.scenes.split(","):
        for config in configs:
            rows = [run(scene, config, seed, args.time_limit) for seed in seeds]
            totals[config] += rows
            status = "/".join(sorted({r["status"] for r in rows}))
            checked = [r["valid"] for r in rows if r["valid"] is not None]
            shown = f"{sum(checked)}/{len(checked)}" if checked else "-"
            print(
                f"{scene:<11} {config:<11} {status:<9} {_mean(rows, 'iterations'):>6.1f} "
                f"{_mean(rows, 'solved'):>7.1f} {_mean(rows, 'cached'):>6.1f} "
                f"{_mean(rows, 'timed_out'):>5.1f} {_mean(rows, 'infeasible'):>6.1f} "
                f"{_mean(rows, 'banned'):>6.1f} {_mean(rows, 'task'):>7.2f} "
                f"{_mean(rows, 'motion'):>7.2f} {_mean(rows, 'wall'):>7.2f} {shown:>5}",
                flush=True,
            )
    print()
    base = totals.get("full")
    print(f"{'config':<11} {'iters':>6} {'wall':>8}   ratio to full (iterations, wall)")
    for config, rows in totals.items():
        its, wall = sum(r["iterations"] for r in rows), sum(r["wall"] for r in rows)
        ratio = ""
        if base:
            b_its, b_wall = sum(r["iterations"] for r in base), sum(r["wall"] for r in base)
            ratio = f"{its / b_its:5.2f}x {wall / b_wall:5.2f}x"
        print(f"{config:<11} {its:>6} {wall:>8.2f}   {ratio}")


if __name__ == "__main__":
    main()
