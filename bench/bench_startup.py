"""Start-up's share of whole ``plan`` and ``validate`` processes, this tree against a baseline
tree (e.g. a checkout of the last landed commit), interleaved in one run.

    python bench/bench_startup.py --baseline DIR [--other NAME=DIR] [--scenes serving shelf]
        [--repeats 3]

Per scene and tree: one warm-up ``plan`` (it fills numba's kernel cache and Python's byte
code caches, as a user's first run does), then ``--repeats`` rounds of the command a user
runs, ``ltlmanip plan SCENE SPEC -o P --force -q --seed S`` (validation included), and
``ltlmanip validate SCENE SPEC P`` of that plan, the trees alternating. Each process runs
from an empty directory (``python -m`` would otherwise import the package in the current
directory, not the tree's). The table gives medians: the ``plan`` process's wall and CPU
seconds, the plan's own ``totals.wall_time``, their ratio, and the ``validate`` process's
wall and CPU seconds with its ratio to the baseline's. ``--other`` adds trees (e.g. the
branch before a change) to the same interleaved run.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENES = {"serving": "serving_phi4", "shelf": "shelf", "cabinet": "cabinet", "clutter": "clutter"}
"""Scene -> spec (``specs/<spec>.ltl``)."""
USER_ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
"""As on a user's machine: Python may cache byte code (see docs/benchmarks.md)."""


def timed(cmd: list[str], tree: Path, cwd: Path) -> tuple[float, float, int]:
    """(wall seconds, CPU seconds of the child, exit code)."""
    env = dict(USER_ENV, PYTHONPATH=str(tree))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    if proc.returncode != 0:
        print(f"{tree}: {' '.join(cmd[3:5])} exited {proc.returncode}: {proc.stderr[-300:]}")
    return wall, cpu, proc.returncode


def one(tree: Path, scene: str, seed: int, work: Path) -> dict[str, float] | None:
    """One round: the plan process, then the validate process of its plan."""
    sc, sp = ROOT / "scenes" / f"{scene}.toml", ROOT / "specs" / f"{SCENES[scene]}.ltl"
    out = work / f"{tree.name}-{scene}.json"
    cli = [sys.executable, "-m", "ltlmanip.cli.main"]
    plan = [*cli, "plan", str(sc), str(sp), "-o", str(out), "--force", "-q", "--seed", str(seed)]
    wall, cpu, code = timed(plan, tree, work)
    if code != 0:
        return None
    vwall, vcpu, code = timed([*cli, "validate", str(sc), str(sp), str(out)], tree, work)
    if code != 0:
        return None
    wall_time = json.loads(out.read_text())["totals"]["wall_time"]
    return {"plan": wall, "plan_cpu": cpu, "wall_time": wall_time, "validate": vwall,
            "validate_cpu": vcpu}  # fmt: skip


def which(tree: Path, work: Path) -> str:
    """Where ``import ltlmanip`` finds the package with ``PYTHONPATH=tree``."""
    code = "import ltlmanip; print(ltlmanip.__file__)"
    env = dict(USER_ENV, PYTHONPATH=str(tree))
    return subprocess.run([sys.executable, "-c", code], env=env, cwd=work, capture_output=True,
                          text=True, check=True).stdout.strip()  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", type=Path, required=True, help="tree to compare with")
    parser.add_argument("--scenes", nargs="+", default=list(SCENES), choices=list(SCENES))
    parser.add_argument("--other", nargs="*", default=[], metavar="NAME=DIR",
                        help="more trees, compared like this one")  # fmt: skip
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    trees = {"baseline": args.baseline.resolve()}
    for item in args.other:
        name, _, path = item.partition("=")
        trees[name] = Path(path).resolve()
    trees["new"] = ROOT
    rows: dict[tuple[str, str], list[dict[str, float]]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for name, tree in trees.items():
            print(f"{name}: {which(tree, work)}")
        print("load average at start: " + ", ".join(f"{x:.2f}" for x in os.getloadavg()))
        for scene in args.scenes:
            for tree in trees.values():
                one(tree, scene, args.seed, work)  # warm-up: caches filled as by a first run
        for _ in range(args.repeats):
            for scene in args.scenes:
                for name, tree in trees.items():
                    got = one(tree, scene, args.seed, work)
                    if got is not None:
                        rows.setdefault((scene, name), []).append(got)
        print("load average at end: " + ", ".join(f"{x:.2f}" for x in os.getloadavg()) + "\n")
    head = ("scene", "tree", "plan process (CPU)", "plan wall_time", "process / wall_time",
            "validate process (CPU)", "validate / baseline's (CPU)")  # fmt: skip
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for scene in args.scenes:
        base = rows.get((scene, "baseline"))
        mb = {k: statistics.median(r[k] for r in base) for k in base[0]} if base else None
        for name in trees:
            rs = rows.get((scene, name))
            if not rs:
                continue
            m = {k: statistics.median(r[k] for r in rs) for k in rs[0]}
            vs = ""
            if mb is not None:
                r, c = m["validate"] / mb["validate"], m["validate_cpu"] / mb["validate_cpu"]
                vs = f"{r:.2f} ({c:.2f})"
            cells = [
                f"{m['plan']:.2f} ({m['plan_cpu']:.2f})",
                f"{m['wall_time']:.2f}",
                f"{m['plan'] / m['wall_time']:.2f}",
                f"{m['validate']:.2f} ({m['validate_cpu']:.2f})",
                vs,
            ]
            print(f"| {scene} | {name} | " + " | ".join(cells) + " |")
    print(f"\n{len(next(iter(rows.values()), []))} rounds per cell (medians); seed {args.seed}")


if __name__ == "__main__":
    main()
