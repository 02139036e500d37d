"""Cluttered tables (issue 11): task search as objects and locations grow. Prints a table.

    python bench/bench_clutter.py                      # every row, both tasks
    python bench/bench_clutter.py --task serving --rows 8x20 12x40
    python bench/bench_clutter.py --no-fd --no-dijkstra
    python bench/bench_clutter.py --no-lmcut --no-dijkstra --repeat 5   # the speed targets
    python bench/bench_clutter.py --loop --rows 12x40   # re-searches after weight changes
    python bench/bench_clutter.py --parts --rows 8x20 12x40   # the heuristic's build, bans

Scenes come from ``ltlmanip.scene._generate.clutter_scene``: serving phi4
(can, snack, tipjar + m - 3 boxes) or the occupied bar phi2 (drink1, drink2,
snack, tipjar + m - 4 boxes), boxes first on the free labelled spots, then
on unlabelled ones, n locations. Each entry is a whole process run from the
files, timed here in this run: ``ltlmanip plan --task-only`` (exact astar,
wastar W = 1.25 and 2, dijkstra capped by ``--cap`` seconds and
``--max-memory``) and Fast Downward's driver on ``export-pddl``'s files
(translator included) with ``astar(lmcut())`` and
``lazy_greedy([ff()], preferred=[ff()])``, capped the same way. Peak memory
is the process's maximum RSS from ``os.wait4`` (FD: the driver and the
planner processes it waited for). Needs ``pip install 'ltlmanip[bench]'``
for FD. Every configuration runs ``--repeat`` times, interleaved, and the
median is shown; the first round also writes the byte-code caches.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ltlmanip.scene._generate import clutter_scene  # noqa: E402

ROWS = [(5, 12), (8, 20), (10, 30), (12, 40), (16, 60), (20, 100)]
SPECS = {"serving": "serving_phi4", "bar": "bar_phi2"}
LMCUT = "astar(lmcut())"
LAZY_FF = "lazy_greedy([ff()], preferred=[ff()])"
USER_ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
"""The environment of the timed processes, as on a user's machine: Python may cache byte code.
(With PYTHONDONTWRITEBYTECODE set, as in some sandboxes, an editable install recompiles its
modules in every process, which adds to every run: docs/benchmarks.md. FD's files were
compiled by pip.)"""


@dataclass(frozen=True)
class Run:
    cost: float | None
    """Plan cost (None: no plan, or stopped)."""
    generated: int | None
    """|P| for our searches."""
    seconds: float
    """Whole-process wall seconds (inf: past the cap)."""
    peak_mb: float
    """Maximum resident set size, MB."""
    note: str = ""


def run_process(
    cmd: list[str], cap: float, cwd: Path, env: dict | None = None
) -> tuple[int | None, str, float, float]:
    """(exit code or None if killed at the cap, stdout+stderr, seconds, peak RSS MB).

    The process runs in a session of its own, killed whole at the cap (nothing it
    started outlives it); ``env`` defaults to :data:`USER_ENV`."""
    out = cwd / "out.txt"
    with out.open("w") as sink:
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, cwd=cwd, stdout=sink, stderr=subprocess.STDOUT,
                                start_new_session=True, env=env or USER_ENV)  # fmt: skip
        killed = threading.Event()

        def kill() -> None:
            killed.set()
            os.killpg(proc.pid, signal.SIGKILL)

        timer = threading.Timer(cap, kill)
        timer.start()
        _, status, usage = os.wait4(proc.pid, 0)
        seconds = time.perf_counter() - t0
        timer.cancel()
        proc.returncode = os.waitstatus_to_exitcode(status)
    text = out.read_text()
    return (None if killed.is_set() else proc.returncode), text, seconds, usage.ru_maxrss / 1024


def ours(
    scene: Path, spec: Path, args: list[str], cap: float, cwd: Path, env: dict | None = None
) -> Run:
    """``plan --task-only`` as a whole process (``env``: as for :func:`run_process`)."""
    cmd = [sys.executable, "-m", "ltlmanip.cli.main", "plan", str(scene), str(spec),
           "--task-only", *args]  # fmt: skip
    code, text, seconds, peak = run_process(cmd, cap, cwd, env)
    if code is None:
        return Run(None, None, math.inf, peak, "cap")
    found = re.search(r"cost ([0-9.]+); \|P\| = (\d+)", text)
    if code != 0 or found is None:
        return Run(None, None, seconds, peak, f"exit {code}")
    bound = re.search(r"minimum >= ([0-9.]+)", text)  # gbfs proves a lower bound
    return Run(float(found.group(1)), int(found.group(2)), seconds, peak,
               f"[>= {bound.group(1)}]" if bound else "")  # fmt: skip


def downward(domain: Path, problem: Path, search: str, cap: float, cwd: Path) -> Run:
    from ltlmanip.pddl import parse_plan_cost
    from ltlmanip.pddl._downward import find_fast_downward

    driver = find_fast_downward()
    if driver is None:
        return Run(None, None, math.nan, 0.0, "no FD")
    plan = cwd / "sas_plan"
    plan.unlink(missing_ok=True)
    cmd = [sys.executable, str(driver), str(domain), str(problem), "--search", search]
    code, _, seconds, peak = run_process(cmd, cap, cwd)
    if code is None:
        return Run(None, None, math.inf, peak, "cap")
    if not plan.exists():
        return Run(None, None, seconds, peak, f"exit {code}")
    return Run(parse_plan_cost(plan), None, seconds, peak)


def bench_row(task: str, m: int, n: int, args, tmp: Path) -> dict[str, Run]:
    """Every configuration of one row, ``args.repeat`` rounds interleaved; the median run."""
    from ltlmanip.api import load_problem
    from ltlmanip.pddl import export_pddl, write_pddl

    scene = tmp / f"clutter_{task}_{m}_{n}.toml"
    scene.write_text(clutter_scene(m, n, task=task), encoding="utf-8")
    spec = ROOT / "specs" / f"{SPECS[task]}.ltl"
    mem = ["--max-memory", args.max_memory]
    configs = {
        "astar": lambda: ours(scene, spec, mem, args.cap, tmp),
        "W=1.25": lambda: ours(
            scene, spec, [*mem, "--search", "wastar", "--weight", "1.25"], args.cap, tmp
        ),
        "W=2": lambda: ours(
            scene, spec, [*mem, "--search", "wastar", "--weight", "2"], args.cap, tmp
        ),
    }
    once = {}
    if args.dijkstra:
        once["dijkstra"] = lambda: ours(scene, spec, [*mem, "--search", "dijkstra"], args.cap, tmp)
    if args.fd:
        problem = load_problem(scene, spec)
        task_pddl = export_pddl(problem.scene, problem.dfa, abstraction="manip")
        domain, prob = write_pddl(task_pddl, tmp / "pddl", force=True)
        if args.lmcut:
            once["FD LM-cut"] = lambda: downward(domain, prob, LMCUT, args.cap, tmp)
        configs["FD lazy FF"] = lambda: downward(domain, prob, LAZY_FF, args.cap, tmp)
    rounds: dict[str, list[Run]] = {name: [] for name in configs}
    for _ in range(args.repeat):
        for name, run in configs.items():
            rounds[name].append(run())
    runs = {name: _median(found) for name, found in rounds.items()}
    runs.update({name: run() for name, run in once.items()})
    return runs


def _median(runs: list[Run]) -> Run:
    """The run of median seconds (a capped run counts as inf)."""
    return sorted(runs, key=lambda r: r.seconds)[len(runs) // 2]


def bench_parts(task: str, m: int, n: int, tmp: Path) -> None:
    """The heuristic's build in parts, in this process (scipy imported first), best of 3, and
    the sync after banning the snack at one, then both, of cus3's spots (bar only)."""
    import numpy as np
    import scipy.sparse.csgraph  # noqa: F401  (its import is not a part of the build)

    from ltlmanip.abstraction import ABSTRACTIONS
    from ltlmanip.api import load_problem
    from ltlmanip.planning import Weights
    from ltlmanip.planning._heuristic import ProductHeuristic
    from ltlmanip.planning._layers import relaxed_values
    from ltlmanip.planning._relaxed import RelaxedGraph

    scene = tmp / f"parts_{task}_{m}_{n}.toml"
    scene.write_text(clutter_scene(m, n, task=task), encoding="utf-8")
    problem = load_problem(scene, ROOT / "specs" / f"{SPECS[task]}.ltl")
    for name in ("manip", "naive"):
        graph = ABSTRACTIONS[name](problem.scene, tuple(problem.dfa.propositions))
        h = ProductHeuristic(graph, problem.dfa)
        args = (h.graph.src, h.graph.dst, np.asarray(h.cost), np.asarray(h._node_letter),
                np.asarray(h._table), np.asarray(h._accepting))  # fmt: skip
        relaxed = min(_seconds(RelaxedGraph, graph) for _ in range(3))
        values = min(_seconds(relaxed_values, *args) for _ in range(3))
        bans = ["-", "-"]
        if task == "bar":
            weights = Weights(graph)
            spots = [loc.name for loc in problem.scene.locations if "cus3" in loc.labels]
            for i, spot in enumerate(spots[:2]):
                weights.ban_pair("snack", spot)
                bans[i] = f"{_seconds(h.sync, weights.overrides, weights.banned_ids):.3f}"
        print(f"| {task} | {m} / {n} | {name} | {h.num_nodes:,} x {len(h.states)} "
              f"| {len(h.graph.src):,} | {relaxed:.3f} | {values:.3f} | {bans[0]} | {bans[1]} |",
              flush=True)  # fmt: skip


def _seconds(work, *args) -> float:
    t0 = time.perf_counter()
    work(*args)
    return time.perf_counter() - t0


def bench_loop(task: str, m: int, n: int, tmp: Path) -> None:
    """Searches as the synergy loop runs them: one context, weights changed in between."""
    import random

    from ltlmanip.abstraction import ABSTRACTIONS
    from ltlmanip.api import load_problem
    from ltlmanip.planning import Weights, bind_search
    from ltlmanip.synergy._segments import Segment, cut_guide

    scene = tmp / f"loop_{task}_{m}_{n}.toml"
    scene.write_text(clutter_scene(m, n, task=task), encoding="utf-8")
    problem = load_problem(scene, ROOT / "specs" / f"{SPECS[task]}.ltl")
    graph = ABSTRACTIONS["manip"](problem.scene, tuple(problem.dfa.propositions))
    weights = Weights(graph)
    search = bind_search("astar")
    rng = random.Random(0)
    changes = ["first search (heuristic built)"]
    for it in range(6):
        t0 = time.perf_counter()
        result = search(graph, problem.dfa, weights)
        seconds = time.perf_counter() - t0
        print(f"| {task} | {m} / {n} | {it + 1} | {changes[-1]} | {result.stats.cost:g} "
              f"| {result.stats.generated:,} | {seconds:.3f} |", flush=True)  # fmt: skip
        if result.guide is None:
            break
        segments = [x for x in cut_guide(graph.object_names, result.guide.nodes,
                    result.guide.states) if isinstance(x, Segment)]  # fmt: skip
        seg = segments[rng.randrange(len(segments))]
        kind = ("solved: weight 0", "timed out: weight + 1", "infeasible: weight inf",
                "pair banned")[it % 4]  # fmt: skip
        if it % 4 == 0:
            weights.set_many(seg.transitions, 0.0)
        elif it % 4 == 1:
            for u, v in seg.transitions:
                weights.add(u, v, 1.0)
        elif it % 4 == 2:
            weights.set_many(seg.transitions, math.inf)
        else:
            act = next(a for a in result.guide.actions if a.kind == "place")
            weights.ban_pair(act.obj, act.location)
            kind = f"pair banned ({act.obj}, {act.location})"
        changes.append(kind)


def _cell(run: Run) -> str:
    if run.note == "cap":
        return f"> cap ({run.peak_mb:.0f} MB)"
    if run.cost is None:
        return run.note or "-"
    size = f", {run.generated:,}" if run.generated is not None else ""
    return f"{run.cost:g}{size}, {run.seconds:.2f} s, {run.peak_mb:.0f} MB"


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--task", choices=[*SPECS, "both"], default="both")
    ap.add_argument("--rows", nargs="+", default=[f"{m}x{n}" for m, n in ROWS])
    ap.add_argument("--cap", type=float, default=120.0, help="seconds per process")
    ap.add_argument("--max-memory", default="2G", help="our searches' --max-memory")
    ap.add_argument("--no-fd", dest="fd", action="store_false")
    ap.add_argument("--no-dijkstra", dest="dijkstra", action="store_false")
    ap.add_argument("--no-lmcut", dest="lmcut", action="store_false", help="skip FD's A*+LM-cut")
    ap.add_argument(
        "--repeat",
        type=int,
        default=3,
        help="rounds of our runs and FD lazy FF, interleaved; the median is shown",
    )
    ap.add_argument("--loop", action="store_true", help="only the in-loop re-search table")
    ap.add_argument("--parts", action="store_true",
                    help="only the heuristic's build in parts, and bans (in-process)")  # fmt: skip
    args = ap.parse_args()
    rows = [tuple(int(x) for x in r.split("x")) for r in args.rows]
    tasks = list(SPECS) if args.task == "both" else [args.task]
    if args.parts:
        print("\n## The heuristic's build in parts (seconds, best of 3) and the sync after a ban\n")
        print("| task | m / n | abstraction | relaxed nodes x DFA states | relaxed edges "
              "| relaxed graph | values | ban 1 of 2 cus3 spots | ban both |")  # fmt: skip
        print("|---|---|---|---|---|---|---|---|---|")
        with tempfile.TemporaryDirectory() as tmp:
            for task in tasks:
                for m, n in rows:
                    bench_parts(task, m, n, Path(tmp))
        return
    if args.loop:
        print("\n## Searches in the loop: one context, a weight change before each\n")
        print("| task | m / n | search | after | cost | |P| | seconds |")
        print("|---|---|---|---|---|---|---|")
        with tempfile.TemporaryDirectory() as tmp:
            for task in tasks:
                for m, n in rows:
                    bench_loop(task, m, n, Path(tmp))
        return
    warm = "import ltlmanip.api, ltlmanip.cli._plan, ltlmanip.pddl"  # byte-code caches
    subprocess.run([sys.executable, "-c", warm], env=USER_ENV, check=True)
    print("\n## Cluttered tables: whole-process first guide (cost, |P|, seconds, peak RSS)")
    print(f"median of {args.repeat} interleaved rounds (Dijkstra, LM-cut: one run)\n")
    cols = ["astar", "W=1.25", "W=2"] + ["dijkstra"] * args.dijkstra
    cols += (["FD LM-cut"] * args.lmcut + ["FD lazy FF"]) * args.fd
    print("| task | m / n | " + " | ".join(cols) + " | W=1.25 / lazy FF s |")
    print("|---|---|" + "---|" * len(cols) + "---|")
    with tempfile.TemporaryDirectory() as tmp:
        for task in tasks:
            for m, n in rows:
                runs = bench_row(task, m, n, args, Path(tmp))
                ratio = "-"
                if args.fd and math.isfinite(runs["FD lazy FF"].seconds):
                    ratio = f"{runs['W=1.25'].seconds / runs['FD lazy FF'].seconds:.2f}"
                cells = " | ".join(_cell(runs[c]) for c in cols)
                print(f"| {task} | {m} / {n} | {cells} | {ratio} |", flush=True)


if __name__ == "__main__":
    main()
