"""Two arms against one: the executed plan's length (makespan) and the planning time.

    python bench/bench_two_arms.py [--seeds 0 1 2] [--scene serving_two_arms] [--spec NAME]
                                   [--one left]

For each seed, interleaved in one run: ``ltlmanip plan`` of the bundled two-arm scene
with both arms acting, and with one arm acting (``--robots ONE``, the other parked at its
start), each a whole process with validation; then ``validate --physics`` of both plans.
Prints per seed the executed length of each plan (the end of its last trajectory, s),
the ratio two / one, the plans' ``wall_time`` and the process walls, and whether each
plan validated and replayed in MuJoCo; then the medians.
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
CLI = [sys.executable, "-m", "ltlmanip.cli.main"]


def run(cmd: list[str]) -> tuple[float, int, str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, check=False)
    return time.perf_counter() - t0, proc.returncode, proc.stderr.strip().splitlines()[-1:]


def executed_length(doc: dict) -> float:
    """End of the last trajectory on the plan's clock: steps back to back, each as long as
    its slowest action (one robot: each action its own step)."""
    total, steps = 0.0, {}
    for i, a in enumerate(doc["actions"]):
        key = ("own", i) if a.get("step") is None else a["step"]
        points = (a.get("trajectory") or {}).get("points") or [{"time": 0.0}]
        steps[key] = max(steps.get(key, 0.0), points[-1]["time"])
    for duration in steps.values():
        total += duration
    return total


def one(scene: Path, spec: Path, seed: int, robots: str | None, out: Path) -> dict:
    cmd = [*CLI, "plan", str(scene), str(spec), "-o", str(out), "--force", "-q"]
    cmd += ["--seed", str(seed)] + (["--robots", robots] if robots else [])
    wall, code, err = run(cmd)
    row = {"code": code, "process": wall, "error": [e[:120] for e in err]}
    if code != 0:
        return row
    doc = json.loads(out.read_text())
    row.update(length=executed_length(doc), wall_time=doc["totals"]["wall_time"])
    _, code, err = run([*CLI, "validate", "--physics", str(scene), str(spec), str(out)])
    row.update(physics=code, physics_error=err)
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--scene", default="serving_two_arms")
    parser.add_argument("--spec", default=None, help="specs/NAME.ltl [default: the scene's]")
    parser.add_argument("--one", default="left", help="the robot of the one-arm plan")
    args = parser.parse_args()
    scene = ROOT / "scenes" / f"{args.scene}.toml"
    spec = ROOT / "specs" / f"{args.spec or args.scene}.ltl"
    print(f"load average {os.getloadavg()[0]:.2f}; {scene.name}, {spec.name}, one arm = {args.one}")
    head = "seed | two arms: length, wall_time, process, physics | one arm: same | ratio"
    print(head)
    ratios, walls = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for seed in args.seeds:
            two = one(scene, spec, seed, None, Path(tmp) / "two.json")
            single = one(scene, spec, seed, args.one, Path(tmp) / "one.json")
            cells = []
            for row in (two, single):
                if row["code"] != 0:
                    cells.append(f"exit {row['code']} {row['error']}")
                    continue
                ok = (
                    "ok" if row["physics"] == 0 else f"exit {row['physics']} {row['physics_error']}"
                )
                cells.append(
                    f"{row['length']:.2f} s, {row['wall_time']:.2f} s, {row['process']:.2f} s, {ok}"
                )
            ratio = ""
            if two["code"] == 0 and single["code"] == 0:
                ratios.append(two["length"] / single["length"])
                walls.append(two["wall_time"])
                ratio = f"{ratios[-1]:.3f}"
            print(f"{seed} | {cells[0]} | {cells[1]} | {ratio}", flush=True)
    if ratios:
        print(
            f"median ratio two / one arm: {statistics.median(ratios):.3f} over {len(ratios)} "
            f"seeds; median two-arm wall_time {statistics.median(walls):.2f} s; "
            f"load average {os.getloadavg()[0]:.2f}"
        )


if __name__ == "__main__":
    main()
