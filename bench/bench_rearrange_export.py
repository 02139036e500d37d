"""Benchmark issue 20's automaton side on the rearrangement family: export, dfa, lazy DFA.

k objects o1..ok each on another's bin, k bins, k free spots (tests/_rearrangement.py).
Rows, each a whole ``ltlmanip`` process (wall seconds, peak RSS from ``/usr/bin/time``):

- ``export-pddl`` of the final-arrangement and in-order specs for each k;
- ``dfa`` of the each-eventually spec ``F o1@b1 & … & F ok@bk`` (2^k minimal states);
- in process: building the minimal DFA vs stepping the lazy one along 200 random
  words of length 3k (each-eventually spec), and direct evaluation of the same words.

``--baseline DIR`` runs the same processes with ``PYTHONPATH=DIR`` (another checkout,
e.g. the tree before this change) and prints the ratio; rows past ``--timeout`` say so.

    python bench/bench_rearrange_export.py [--ks 4,6,8,10,12,16,20,30] [--baseline DIR]
"""

from __future__ import annotations

import argparse
import os
import random
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

sys.path.insert(0, str(ROOT / "bench"))

from _rearrangement import (  # noqa: E402
    eventually_spec,
    final_spec,
    ordered_spec,
    rearrangement_scene,
)
from bench_clutter import USER_ENV, run_process  # noqa: E402

LTLMANIP = [sys.executable, "-m", "ltlmanip.cli.main"]


def run(argv: list[str], tree: Path, timeout: float) -> tuple[str, float | None, int | None]:
    """(status, seconds, peak KB) of one whole process with ``PYTHONPATH=tree``, killed
    with all it started at ``timeout`` (bench_clutter's :func:`run_process`)."""
    env = dict(USER_ENV, PYTHONPATH=str(tree))
    with tempfile.TemporaryDirectory() as tmp:
        code, _, seconds, peak_mb = run_process([*LTLMANIP, *argv], timeout, Path(tmp), env)
    if code is None:
        return f">{timeout:g}s", None, None
    return f"exit {code}", seconds, round(peak_mb * 1024)


def cell(result: tuple[str, float | None, int | None]) -> str:
    status, seconds, kb = result
    if seconds is None or kb is None:
        return f"{status:>18}"
    mark = "" if status == "exit 0" else f" ({status})"
    return f"{seconds:6.2f} s {kb / 1024:5.0f} MB{mark}"


def ratio(new, old) -> str:
    if new[1] is None or old[1] is None:
        return "    -"
    return f"{old[1] / new[1]:5.1f}x"


def process_rows(ks: list[int], baseline: Path | None, timeout: float, tmp: Path) -> None:
    header = f"{'command':<34} {'this tree':>18}"
    if baseline is not None:
        header += f" {'baseline':>18} {'speed-up':>8}"
    print(header)
    print("-" * len(header))
    for k in ks:
        scene = tmp / f"k{k}.toml"
        scene.write_text(rearrangement_scene(k))
        jobs = []
        for name, form in (("final", final_spec), ("order", ordered_spec)):
            spec = tmp / f"{name}{k}.ltl"
            spec.write_text(form(k) + "\n")
            out = tmp / f"out_{name}{k}"
            argv = ["export-pddl", str(scene), str(spec), "-o", str(out), "--force"]
            jobs.append((f"export-pddl k={k} {name}", argv))
        each = tmp / f"each{k}.ltl"
        each.write_text(eventually_spec(k) + "\n")
        jobs.append((f"dfa k={k} each", ["dfa", str(each)]))
        for label, argv in jobs:
            new = run(argv, ROOT, timeout)
            line = f"{label:<34} {cell(new)}"
            if baseline is not None:
                old = run(argv, baseline, timeout)
                line += f" {cell(old)} {ratio(new, old):>8}"
            print(line, flush=True)


def lazy_rows(ks: list[int]) -> None:
    from ltlmanip.automaton import LazyDfa, build_dfa
    from ltlmanip.errors import DfaTooLargeError
    from ltlmanip.ltl import evaluate, parse

    print()
    header = f"{'each-eventually k':<18} {'minimal build':>14} {'lazy: 200 runs':>15} "
    header += f"{'lazy states':>11} {'evaluate 200':>13}"
    print(header)
    print("-" * len(header))
    for k in ks:
        formula = parse(eventually_spec(k))
        rng = random.Random(k)
        props = [f"o{i}@b{i}" for i in range(1, k + 1)]
        words = [
            [frozenset(p for p in props if rng.random() < 1.5 / k) for _ in range(3 * k)]
            for _ in range(200)
        ]
        t0 = time.perf_counter()
        try:
            build_dfa(formula)
            minimal = f"{time.perf_counter() - t0:11.2f} s"
        except DfaTooLargeError:
            minimal = f"budget {time.perf_counter() - t0:5.2f} s"
        t0 = time.perf_counter()
        lazy = LazyDfa(formula)
        accepted = [lazy.accepts(w) for w in words]
        lazy_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        direct = [evaluate(formula, w) for w in words]
        eval_s = time.perf_counter() - t0
        assert accepted == direct
        print(f"{k:<18} {minimal:>14} {lazy_s:13.3f} s {lazy.size:>11} {eval_s:11.3f} s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ks", default="4,6,8,10,12,16,20,30", help="comma-separated k")
    parser.add_argument("--baseline", type=Path, help="another tree to compare against")
    parser.add_argument("--timeout", type=float, default=120.0, help="seconds per process")
    args = parser.parse_args()
    ks = [int(k) for k in args.ks.split(",")]
    print(f"load average: {os.getloadavg()[0]:.2f} (1 min)")
    with tempfile.TemporaryDirectory() as tmp:
        process_rows(ks, args.baseline, args.timeout, Path(tmp))
    lazy_rows(ks)


if __name__ == "__main__":
    main()
