"""Parts of a process's start-up, this tree against a baseline tree, in alternating fresh
processes (the parts ``bench_startup.py``'s whole processes are made of).

    python bench/bench_startup_parts.py --baseline DIR [--rounds 9]

Per round and tree, one process each (run from an empty directory, ``PYTHONPATH=tree``):

- importing numba, then the first FK call on the bundled Panda (which imports ltlmanip's
  kernel module and starts numba's CPU target), and whether ``scipy.linalg`` was imported;
- ``load_plan`` of the serving plan (written once by this tree; both trees read the same
  file, so the baseline must read this tree's plan version).

The table gives medians over the rounds, milliseconds.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))

from bench_startup import USER_ENV  # noqa: E402  (processes as on a user's machine)

NUMBA = """
import json, sys, time
t0 = time.perf_counter()
import numba
t1 = time.perf_counter()
from ltlmanip.robot import frames, load_robot
m = load_robot(sys.argv[1], ee_link="panda_tcp", joints=[f"panda_joint{i}" for i in range(1, 8)])
t2 = time.perf_counter()
frames(m, (m.lower + m.upper) / 2)
t3 = time.perf_counter()
print(json.dumps({"import numba": t1 - t0, "first FK call": t3 - t2,
                  "scipy.linalg": "scipy.linalg" in sys.modules}))
"""

LOAD = """
import json, sys, time
from ltlmanip.plan import load_plan
t0 = time.perf_counter()
load_plan(sys.argv[1])
t1 = time.perf_counter()
print(json.dumps({"load_plan": t1 - t0}))
"""


def run(code: str, tree: Path, arg: str, cwd: Path) -> dict:
    env = dict(USER_ENV, PYTHONPATH=str(tree))
    out = subprocess.run(
        [sys.executable, "-c", code, arg], env=env, cwd=cwd, capture_output=True, text=True
    )
    if out.returncode != 0:
        raise RuntimeError(f"{tree}: {out.stderr[-500:]}")
    return json.loads(out.stdout)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", type=Path, required=True)
    ap.add_argument("--rounds", type=int, default=9)
    args = ap.parse_args()
    trees = {"baseline": args.baseline.resolve(), "new": ROOT}
    panda = str(ROOT / "scenes" / "robots" / "panda.urdf")
    print(f"# bench_startup_parts: {args.rounds} rounds; load {os.getloadavg()}")
    with tempfile.TemporaryDirectory() as t:
        work = Path(t)
        plan = work / "plan.json"
        subprocess.run(
            [sys.executable, "-m", "ltlmanip.cli.main", "plan", str(ROOT / "scenes/serving.toml"),
             str(ROOT / "specs/serving_phi4.ltl"), "-o", str(plan), "-q", "--seed", "0"],
            env=dict(USER_ENV, PYTHONPATH=str(ROOT)), cwd=work, check=True, capture_output=True,
        )  # fmt: skip
        got: dict[str, list[dict]] = {k: [] for k in trees}
        for tree in trees.values():  # warm-up: byte code and numba caches
            run(NUMBA, tree, panda, work)
        for _ in range(args.rounds):
            for name, tree in trees.items():
                got[name].append(
                    {**run(NUMBA, tree, panda, work), **run(LOAD, tree, str(plan), work)}
                )
    print(f"# load at the end {os.getloadavg()}")
    parts = ("import numba", "first FK call", "load_plan")
    print("| tree | " + " | ".join(f"{p} (ms)" for p in parts) + " | scipy.linalg imported |")
    print("|---|" + "---|" * (len(parts) + 1))
    for name, rows in got.items():
        cells = [f"{1000 * statistics.median(r[p] for r in rows):.1f}" for p in parts]
        linalg = sum(r["scipy.linalg"] for r in rows)
        print(f"| {name} | " + " | ".join(cells) + f" | {linalg} of {len(rows)} |")


if __name__ == "__main__":
    main()
