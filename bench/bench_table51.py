"""Thesis Table 5.1 reproduced: full synergy runs per scenario, ours beside the thesis'.

Each run is a fresh ``ltlmanip plan`` process (OMPL seeds once per process),
so start-up (imports, robot loading) is included in "wall". Columns:
|obj|, |L|, |Aφ|, |P| (summed over iterations), Ttask and Tmotion (means
over the seeds), and the thesis' values. Both the reference search
(Dijkstra, as in the thesis) and our default (A*) are run in the same
session, so their ratio is meaningful on a noisy machine.

    python bench/bench_table51.py [--runs 3] [--planner KPIECE1]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from ltlmanip.scene import load_scene

ROOT = Path(__file__).resolve().parent.parent

ROWS = [
    # name, scene, spec, thesis (|obj|, |L|, |A|, |P|, Ttask, Tmotion)
    ("PR2-1 φ1", "bar_k3_occupied", "bar_phi1", (4, 8, 2, 44100, 2.76, 12.32)),
    ("PR2-1 φ2", "bar_k3_occupied", "bar_phi2", (4, 8, 27, 75511, 33.12, 31.15)),
    ("PR2-2 φ3 k=2", "bar_k2", "bar_phi3_k2", (4, 6, 4, 30888, 1.56, 0.65)),
    ("PR2-2 φ3 k=3", "bar_k3", "bar_phi3_k3", (4, 8, 8, 273564, 17.06, 0.87)),
    ("PR2-2 φ3 k=4", "bar_k4", "bar_phi3_k4", (4, 10, 16, 1692432, 119.46, 1.05)),
    ("Baxter φ4", "serving", "serving_phi4", (3, 6, 27, 19370, 0.94, 0.70)),
]


def run(scene: str, spec: str, search: str, seed: int, planner: str, out: Path) -> dict:
    cmd = [
        sys.executable,
        "-m",
        "ltlmanip",
        "plan",
        f"scenes/{scene}.toml",
        f"specs/{spec}.ltl",
        "-o",
        str(out),
        "--force",
        "-q",
        "--no-validate",
        "--search",
        search,
        "--seed",
        str(seed),
        "--planner",
        planner,
    ]
    subprocess.run(cmd, cwd=ROOT, check=True)
    doc = json.loads(out.read_text())
    return doc


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--planner", default="KPIECE1")
    ap.add_argument("--searches", default="dijkstra,astar")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="bench51-"))
    header = (
        f"{'scenario':<14} {'search':<8} {'|obj|':>5} {'|L|':>4} {'|A|':>4} {'|P|':>9} "
        f"{'Ttask':>8} {'Tmotion':>8} {'wall':>7} {'iters':>5} | thesis: {'|A|':>3} "
        f"{'|P|':>9} {'Ttask':>7} {'Tmotion':>7}"
    )
    print(header)
    print("-" * len(header))
    totals: dict[str, float] = {}
    for name, scene, spec, thesis in ROWS:
        for search in args.searches.split(","):
            docs = [
                run(scene, spec, search, s, args.planner, tmp / "p.json") for s in range(args.runs)
            ]
            t = [d["totals"] for d in docs]
            task = statistics.mean(x["task_time"] for x in t)
            motion = statistics.mean(x["motion_time"] for x in t)
            wall = statistics.mean(x["wall_time"] for x in t)
            gen = statistics.mean(x["generated"] for x in t)
            iters = statistics.mean(x["iterations"] for x in t)
            totals[search] = totals.get(search, 0.0) + task
            sc = load_scene(ROOT / "scenes" / f"{scene}.toml")
            print(
                f"{name:<14} {search:<8} {len(sc.objects):>5} {len(sc.locations):>4} "
                f"{t[0]['dfa_size']:>4} "
                f"{gen:>9.0f} {task:>8.3f} {motion:>8.2f} {wall:>7.2f} {iters:>5.1f} | "
                f"{thesis[2]:>11} {thesis[3]:>9} {thesis[4]:>7.2f} {thesis[5]:>7.2f}"
            )
    if "dijkstra" in totals and "astar" in totals and totals["astar"] > 0:
        print(
            f"\ntotal Ttask: dijkstra {totals['dijkstra']:.3f} s, astar {totals['astar']:.3f} s, "
            f"ratio {totals['dijkstra'] / totals['astar']:.1f}x"
        )


if __name__ == "__main__":
    main()
