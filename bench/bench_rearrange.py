"""Rearrangement (issue 20): k objects, k bins, each object on another's bin. Prints a table.

    python bench/bench_rearrange.py                          # every row
    python bench/bench_rearrange.py --ks 4 6 8 --forms final --orders cycle
    python bench/bench_rearrange.py --no-fd --searches gbfs --ks 10 20 30
    python bench/bench_rearrange.py --write DIR --ks 8       # only write the scene and specs

Scenes are written with the scene generator's parts (``ltlmanip.scene._generate``):
objects ``o1..ok``, bins ``b1..bk`` (location ``b<i>`` carries label ``b<i>``),
``k`` free unlabelled spots ``f1..fk``, all one move from the area ``I`` (the
serving-style star). Object i starts on bin i+1 (``cycle``) or on a random
other object's bin (``perm``: a random derangement, seed 0). Spec forms:
``final`` ``F(o1@b1 & ... & ok@bk)``, ``each`` ``F o1@b1 & ... & F ok@bk`` (its
minimal DFA has 2^k states), ``order`` ``F(o1@b1 & F(o2@b2 & ...))``.

Each entry is a whole process run from the files, timed here in this run:
``ltlmanip plan --task-only`` with ``--search astar`` (exact), ``wastar
--weight 1.25`` (bounded) and ``gbfs`` (satisficing; its proven lower bound in
brackets), and Fast Downward's driver on ``export-pddl``'s files (translator
included) with ``astar(lmcut())`` and ``lazy_greedy([ff()], preferred=[ff()])``.
Each is capped by ``--cap`` seconds (the export too); ``cap`` marks a run
killed there. Cells: cost, |P| (ours), seconds, peak RSS (``os.wait4``).
``--baseline DIR`` also runs our searches with ``PYTHONPATH=DIR`` (another
checkout, e.g. the landed tree), in the same run, as columns ``<search> (base)``.
The export writes a conjunction as its conjuncts' DFAs, read in turn
(``pddl/_export.py``): each-eventually is k two-state components, so FD has a task on
every row (before, its minimal DFA passed the export's budget from k = 11).
"""

from __future__ import annotations

import argparse
import math
import os
import random
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))
sys.path.insert(0, str(ROOT / "tests"))

from _rearrangement import (  # noqa: E402
    eventually_spec,
    final_spec,
    ordered_spec,
    rearrangement_scene,
)
from bench_clutter import LAZY_FF, LMCUT, USER_ENV, Run, downward, ours, run_process  # noqa: E402

KS = [4, 6, 8, 10, 12, 16, 20, 30]
FORMS = ("final", "each", "order")
ORDERS = ("cycle", "perm")
SEARCHES = {
    "astar": ["--search", "astar"],
    "W=1.25": ["--search", "wastar", "--weight", "1.25"],
    "gbfs": ["--search", "gbfs"],
}


def starts(k: int, order: str) -> list[int]:
    """Bin index (0-based) each object starts on: never its own."""
    if order == "cycle":
        return [(i + 1) % k for i in range(k)]
    rng = random.Random(0)
    while True:
        perm = list(range(k))
        rng.shuffle(perm)
        if all(p != i for i, p in enumerate(perm)):
            return perm


def rearrange_scene(k: int, order: str) -> str:
    """The scene TOML: k objects on each other's bins, k bins, k free spots, no robot."""
    return rearrangement_scene(k, starts(k, order))


SPECS = {"final": final_spec, "each": eventually_spec, "order": ordered_spec}
"""Spec form -> the family's spec text (``tests/_rearrangement.py``)."""


def spec_text(k: int, form: str) -> str:
    return SPECS[form](k) + "\n"


def export(scene: Path, spec: Path, cap: float, cwd: Path) -> tuple[Run, Path | None]:
    out = cwd / "pddl"
    cmd = [sys.executable, "-m", "ltlmanip.cli.main", "export-pddl", str(scene), str(spec),
           "-o", str(out), "--force"]  # fmt: skip
    code, _, seconds, peak = run_process(cmd, cap, cwd)
    if code is None:
        return Run(None, None, math.inf, peak, "cap"), None
    if code != 0:
        return Run(None, None, seconds, peak, f"exit {code}"), None
    return Run(0.0, None, seconds, peak), out


def _cell(run: Run) -> str:
    if run.note == "cap":
        return f"> cap ({run.peak_mb:.0f} MB)"
    if run.cost is None:
        return run.note or "-"
    size = f", {run.generated:,}" if run.generated is not None else ""
    note = f" {run.note}" if run.note else ""
    return f"{run.cost:g}{note}{size}, {run.seconds:.2f} s, {run.peak_mb:.0f} MB"


def _round(scene, spec, mem, args, tmp, base_env, fd_cols, k) -> dict[str, Run]:
    """One run of every configuration of a row, in a fixed order."""
    runs = {
        name: ours(scene, spec, [*mem, *SEARCHES[name]], args.cap, tmp) for name in args.searches
    }
    if base_env is not None:
        for name in args.searches:
            runs[f"{name} (base)"] = ours(
                scene, spec, [*mem, *SEARCHES[name]], args.cap, tmp, base_env
            )
    if args.fd and k > args.fd_max_k:
        runs.update(dict.fromkeys(fd_cols, Run(None, None, math.nan, 0.0, "skipped")))
    elif args.fd:
        runs["export-pddl"], out = export(scene, spec, args.cap, tmp)
        for name, search in (("FD LM-cut", LMCUT), ("FD lazy FF", LAZY_FF)):
            if name == "FD LM-cut" and not args.lmcut:
                continue
            if out is None:
                runs[name] = Run(None, None, math.nan, 0.0, "no export")
                continue
            domain, problem = out / "domain.pddl", out / "problem.pddl"
            runs[name] = downward(domain, problem, search, args.cap, tmp)
    return runs


def _median(runs: list[Run]) -> Run:
    """The run of median seconds (a capped run counts as infinitely slow)."""
    return sorted(runs, key=lambda r: (math.isnan(r.seconds), r.seconds))[(len(runs) - 1) // 2]


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--ks", type=int, nargs="+", default=KS)
    ap.add_argument("--forms", nargs="+", choices=FORMS, default=list(FORMS))
    ap.add_argument("--orders", nargs="+", choices=ORDERS, default=list(ORDERS))
    ap.add_argument("--searches", nargs="+", choices=list(SEARCHES), default=list(SEARCHES))
    ap.add_argument("--cap", type=float, default=60.0, help="seconds per process")
    ap.add_argument("--max-memory", default="2G", help="our searches' --max-memory")
    ap.add_argument("--abstraction", choices=("manip", "naive"), default="manip")
    ap.add_argument("--no-fd", dest="fd", action="store_false")
    ap.add_argument("--no-lmcut", dest="lmcut", action="store_false")
    ap.add_argument("--fd-max-k", type=int, default=100,
                    help="skip the export and FD above this k (the export is slow)")  # fmt: skip
    ap.add_argument("--write", type=Path, default=None, help="only write the files there")
    ap.add_argument("--baseline", type=Path, default=None,
                    help="also run our searches from this tree (PYTHONPATH)")  # fmt: skip
    ap.add_argument("--repeat", type=int, default=1,
                    help="rounds per row, interleaved; each cell is the median run")  # fmt: skip
    args = ap.parse_args()
    if args.write is not None:
        args.write.mkdir(parents=True, exist_ok=True)
        for order in args.orders:
            for k in args.ks:
                (args.write / f"rearrange_{order}_{k}.toml").write_text(rearrange_scene(k, order))
        for form in args.forms:
            for k in args.ks:
                (args.write / f"rearrange_{form}_{k}.ltl").write_text(spec_text(k, form))
        return
    warm = "import ltlmanip.api, ltlmanip.cli._plan, ltlmanip.pddl"  # byte-code caches
    subprocess.run([sys.executable, "-c", warm], env=USER_ENV, check=True)
    cols = list(args.searches)
    base_env = None
    if args.baseline is not None:
        base_env = {**USER_ENV, "PYTHONPATH": str(args.baseline.resolve())}
        subprocess.run([sys.executable, "-c", warm], env=base_env, check=True)
        cols += [f"{name} (base)" for name in args.searches]
    n_ours = len(cols)
    if args.fd:
        cols += ["export-pddl"] + ["FD LM-cut"] * args.lmcut + ["FD lazy FF"]
    print(f"\n## Rearrangement ({args.abstraction}): whole-process first guide "
          "(cost [gbfs: proven lower bound], |P|, seconds, peak RSS)")  # fmt: skip
    if args.repeat > 1:
        print(f"median of {args.repeat} interleaved rounds per row")
    print(f"load average at the start: {' / '.join(f'{x:.2f}' for x in os.getloadavg())}\n")
    print("| form | order | k | " + " | ".join(cols) + " |")
    print("|---|---|---|" + "---|" * len(cols))
    mem = ["--max-memory", args.max_memory, "--abstraction", args.abstraction]
    with tempfile.TemporaryDirectory() as tmp_dir:
        tmp = Path(tmp_dir)
        for form in args.forms:
            for order in args.orders:
                for k in args.ks:
                    scene = tmp / f"rearrange_{order}_{k}.toml"
                    scene.write_text(rearrange_scene(k, order), encoding="utf-8")
                    spec = tmp / f"rearrange_{form}_{k}.ltl"
                    spec.write_text(spec_text(k, form), encoding="utf-8")
                    rounds = [
                        _round(scene, spec, mem, args, tmp, base_env, cols[n_ours:], k)
                        for _ in range(args.repeat)
                    ]
                    runs = {c: _median([r[c] for r in rounds]) for c in cols}
                    cells = " | ".join(_cell(runs[c]) for c in cols)
                    print(f"| {form} | {order} | {k} | {cells} |", flush=True)
    print(f"\nload average at the end: {' / '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
