"""Speed of ``ltlmanip validate --physics`` on the serving φ4 plan; prints a table.

    python bench/bench_physics.py [--plan plan.json] [--scene scenes/serving.toml]
        [--spec specs/serving_phi4.ltl] [--repeats 3]

Without --plan the plan is made first (``ltlmanip plan``, into a temp dir).
Rows: the MuJoCo model build, the simulation (with its real-time factor:
simulated seconds per wall second), the whole replay, the plain ``validate``
(FCL dense re-validation, the baseline) and ``validate --physics`` end to end
as a subprocess (Python start-up and imports included), each the median of
--repeats runs in this process on a machine that may be shared.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from ltlmanip.plan import load_plan
from ltlmanip.scene import load_scene
from ltlmanip.sim import replay_plan

ROOT = Path(__file__).resolve().parents[1]


def wall(cmd: list[str]) -> float:
    t = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        sys.exit(f"{' '.join(cmd)} exited {proc.returncode}:\n{proc.stdout}{proc.stderr}")
    return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--plan")
    ap.add_argument("--scene", default=str(ROOT / "scenes" / "serving.toml"))
    ap.add_argument("--spec", default=str(ROOT / "specs" / "serving_phi4.ltl"))
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    cli = [sys.executable, "-m", "ltlmanip"]
    tmp = tempfile.TemporaryDirectory()
    plan_path = args.plan or str(Path(tmp.name) / "plan.json")
    if not args.plan:
        wall([*cli, "plan", args.scene, args.spec, "-o", plan_path, "-q"])
    scene, plan = load_scene(args.scene), load_plan(plan_path)

    build, replay, simulate, factor = [], [], [], []
    for _ in range(args.repeats):
        t = time.perf_counter()
        report = replay_plan(scene, plan)
        replay.append(time.perf_counter() - t)
        build.append(report.build_time)
        simulate.append(report.simulate_time)
        factor.append(report.sim_time / report.simulate_time)
    validate = [*cli, "validate", args.scene, args.spec, plan_path]
    plain = [wall(validate) for _ in range(args.repeats)]
    physics = [wall([*validate, "--physics"]) for _ in range(args.repeats)]
    base = statistics.median(plain)

    def row(name: str, values: list[float], note: str) -> tuple[str, str, str, str]:
        m = statistics.median(values)
        return name, f"{m:.2f} s", f"{m / base:.2f}", note

    rows = [
        row("MuJoCo model build", build, f"{report.engine}"),
        row(
            "simulate",
            simulate,
            f"{report.sim_time:.1f} s simulated in {report.steps} steps of "
            f"{report.settings.timestep * 1000:g} ms, {statistics.median(factor):.0f}x real time",
        ),
        row("replay_plan total", replay, "build + FK + simulate + judge"),
        row("validate (baseline)", plain, "subprocess: FCL dense re-validation, DFA"),
        row("validate --physics", physics, "subprocess, end to end (target < 10 s)"),
    ]
    print(
        f"{Path(args.scene).name} + {Path(args.spec).name}: {len(plan.actions)} actions, "
        f"physics {report.status.value}, max TCP error {report.max_tracking_error * 1000:.1f} mm, "
        f"max object end error {max((o.error for o in report.objects), default=0) * 1000:.1f} mm; "
        f"median of {args.repeats} (load average {os.getloadavg()[0]:.1f} on "
        f"{os.cpu_count()} cores)"
    )
    w = [max(len(r[i]) for r in [("measure", "wall", "x validate", ""), *rows]) for i in range(3)]
    print(f"{'measure'.ljust(w[0])}  {'wall'.rjust(w[1])}  {'x validate'.rjust(w[2])}  notes")
    for name, value, ratio, note in rows:
        print(f"{name.ljust(w[0])}  {value.rjust(w[1])}  {ratio.rjust(w[2])}  {note}")
    tmp.cleanup()


if __name__ == "__main__":
    main()
