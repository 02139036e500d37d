"""Whole ``plan`` and ``validate`` processes on the bundled hard scenes, this tree against a
baseline tree (e.g. a checkout of the last landed commit), interleaved in one run.

    python bench/bench_plans.py --baseline DIR [--seeds 0 1] [--scenes serving shelf]

Per scene, medians over the seeds: the plan's own ``wall_time``, the whole ``plan``
process (``--no-validate``), and the whole ``validate`` process; the ratios new / baseline
and the new process over the new ``wall_time`` (start-up's share); and the seconds the
robot moves (the plan's trajectories' durations). A plan or validate process that fails is
printed before the table.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENES = {
    "serving": "serving_phi4",
    "shelf": "shelf",
    "cabinet": "cabinet",
    "clutter": "clutter",
    "two_tables": "two_tables",
    "roof": "roof",
}
USER_ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
"""As on a user's machine: Python may cache byte code (see docs/benchmarks.md)."""


def timed(cmd: list[str], tree: Path) -> tuple[float, int]:
    env = dict(USER_ENV, PYTHONPATH=str(tree))
    t0 = time.perf_counter()
    # from the output's directory: ``python -m`` puts the current directory first on
    # sys.path, so run from a checkout it would import that checkout, not ``tree``
    cwd = Path(cmd[cmd.index("-o") + 1] if "-o" in cmd else cmd[-1]).parent
    proc = subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, text=True, check=False)
    return time.perf_counter() - t0, proc.returncode


def one(tree: Path, scene: str, seed: int, out: Path) -> tuple[float, ...] | None:
    sc, sp = ROOT / "scenes" / f"{scene}.toml", ROOT / "specs" / f"{SCENES[scene]}.ltl"
    cli = [sys.executable, "-m", "ltlmanip.cli.main"]
    plan = [*cli, "plan", str(sc), str(sp), "-o", str(out), "--force", "--seed", str(seed)]
    wall, code = timed([*plan, "-q", "--no-validate"], tree)
    if code != 0:
        print(f"{tree} {scene} seed {seed}: plan exited {code}", flush=True)
        return None
    check, code = timed([*cli, "validate", str(sc), str(sp), str(out)], tree)
    if code != 0:
        print(f"{tree} {scene} seed {seed}: validate exited {code}", flush=True)
    doc = json.loads(out.read_text())
    return doc["totals"]["wall_time"], wall, check, executed(doc)


def executed(doc: dict) -> float:
    """Seconds the robot moves in a plan: its trajectories' durations (plan versions 1-3)."""
    total = 0.0
    for action in doc["actions"]:
        traj = action.get("trajectory")
        if traj:
            total += traj["points"][-1]["time"] if "points" in traj else traj["times"][-1]
    return total


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", type=Path, required=True, help="tree to compare with")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    parser.add_argument("--scenes", nargs="+", default=list(SCENES), choices=list(SCENES))
    args = parser.parse_args()
    print(f"load average at start: {os.getloadavg()[0]:.2f}")
    trees = {"baseline": args.baseline.resolve(), "new": ROOT}
    rows: dict[tuple[str, str], list] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for scene in args.scenes:
            for seed in args.seeds:
                for name, tree in trees.items():
                    got = one(tree, scene, seed, Path(tmp) / f"{name}.json")
                    if got is not None:
                        rows.setdefault((scene, name), []).append(got)
    print(f"load average at end: {os.getloadavg()[0]:.2f}\n")
    head = ("scene", "base wall_time", "new wall_time", "new/base", "base process",
            "new process", "new process/wall_time", "base validate", "new validate",
            "new/base validate", "base executed", "new executed")  # fmt: skip
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for scene in args.scenes:
        a, b = rows.get((scene, "baseline")), rows.get((scene, "new"))
        if not a or not b:
            continue
        m = [[statistics.median(r[i] for r in rs) for i in range(4)] for rs in (a, b)]
        (aw, ap, av, ax), (bw, bp, bv, bx) = m
        cells = (aw, bw, bw / aw, ap, bp, bp / bw, av, bv, bv / av, ax, bx)
        print(f"| {scene} | " + " | ".join(f"{c:.2f}" for c in cells) + " |")


if __name__ == "__main__":
    main()
