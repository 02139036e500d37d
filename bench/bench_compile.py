"""Where a cold ``ltlmanip plan`` spends its numba compile time, per kernel entry point.

    python bench/bench_compile.py [--baseline DIR] [--scene serving] [--repeats 1]

Per tree (this one, and ``--baseline``, e.g. a checkout of the last landed commit; the
trees alternate): one ``ltlmanip plan SCENE SPEC`` process with an empty numba cache
(``NUMBA_CACHE_DIR`` pointed at a fresh directory, so neither tree's own cache is read
or touched), then a second one on the cache the first filled (the next run's start).
Each process times every numba compilation from the inside (``Dispatcher.compile``,
nested calls included: a kernel compiles the callees it calls on its first call), in
CPU seconds of the process (numba compiles on one thread; CPU seconds move less than
wall seconds on a busy machine).

Tables: per entry point (a kernel the Python code calls; the order of their first calls),
the seconds of its first call's compilation, callees included (cold), or of loading it
from the cache (warm); per ltlmanip kernel, the signatures compiled (more than one: a
second argument layout or a literal argument crept in) and its own seconds (callees
excluded). Then the processes' wall seconds, the plan's own ``totals.wall_time`` and
the sum of the compile (load) seconds. ``--repeats`` repeats the pair of processes.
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
SPECS = {"serving": "serving_phi4", "shelf": "shelf", "cabinet": "cabinet", "clutter": "clutter"}
"""Scene -> spec (``specs/<spec>.ltl``)."""


def child(argv: list[str], report: Path) -> None:
    """Run ``ltlmanip`` with ``argv`` in this process, timing every numba compilation;
    write the events (depth, kernel, signature, CPU seconds) and the total to ``report``."""
    from numba.core.dispatcher import Dispatcher

    events: list[tuple[int, str, str, float] | None] = []
    depth = [0]
    compile_ = Dispatcher.compile

    def timed(self, sig):
        t0 = time.process_time()
        at = len(events)
        events.append(None)
        depth[0] += 1
        try:
            return compile_(self, sig)
        finally:
            depth[0] -= 1
            f = self.py_func
            events[at] = (depth[0], f"{f.__module__}.{f.__qualname__}", str(sig),
                          time.process_time() - t0)  # fmt: skip

    Dispatcher.compile = timed
    from ltlmanip.cli._lifetime import ProcessOwner, single_threaded_blas
    from ltlmanip.cli.main import cli

    single_threaded_blas()
    t0 = time.perf_counter()
    code = cli.main(argv, standalone_mode=False, obj=ProcessOwner())
    wall = time.perf_counter() - t0
    report.write_text(json.dumps({"events": events, "wall": wall, "code": code}))


def run(tree: Path, cache: Path, scene: str, work: Path) -> dict:
    """One plan process of ``tree`` on the numba cache ``cache``: its events and times."""
    sc, sp = ROOT / "scenes" / f"{scene}.toml", ROOT / "specs" / f"{SPECS[scene]}.ltl"
    out, report = work / "plan.json", work / "report.json"
    argv = ["plan", str(sc), str(sp), "-o", str(out), "--force", "-q"]
    env = dict(os.environ, PYTHONPATH=str(tree), NUMBA_CACHE_DIR=str(cache))
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", str(report), "--", *argv]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, env=env, cwd=work, capture_output=True, text=True, check=False)
    process = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"{tree}: plan exited {proc.returncode}: {proc.stderr[-600:]}")
    got = json.loads(report.read_text())
    got["process"] = process
    got["wall_time"] = json.loads(out.read_text())["totals"]["wall_time"]
    return got


def per_entry(events: list) -> dict[str, float]:
    """Entry point -> seconds of its first call's compilation (callees included)."""
    out: dict[str, float] = {}
    for depth, name, _, dt in events:
        if depth == 0 and name.startswith("ltlmanip."):
            out[name] = out.get(name, 0.0) + dt
    return out


def per_kernel(events: list) -> dict[str, tuple[int, float]]:
    """ltlmanip kernel -> (signatures compiled, own seconds: its callees' excluded)."""
    sigs: dict[str, set[str]] = {}
    own: dict[str, float] = {}
    for i, (depth, name, sig, dt) in enumerate(events):
        children = 0.0  # the direct callees, listed after their caller one level deeper
        for d2, _, _, t2 in events[i + 1 :]:
            if d2 <= depth:
                break
            if d2 == depth + 1:
                children += t2
        if name.startswith("ltlmanip."):
            sigs.setdefault(name, set()).add(sig)
            own[name] = own.get(name, 0.0) + dt - children
    return {k: (len(sigs[k]), own[k]) for k in sigs}


def short(name: str) -> str:
    return name.removeprefix("ltlmanip.")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", type=Path, help="tree to compare with")
    parser.add_argument("--scene", default="serving", choices=list(SPECS))
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--child", type=Path, help=argparse.SUPPRESS)
    args, rest = parser.parse_known_args()
    if args.child is not None:
        child(rest[1:] if rest[:1] == ["--"] else rest, args.child)
        return
    trees = {"new": ROOT} if args.baseline is None else {"baseline": args.baseline.resolve(),
                                                          "new": ROOT}  # fmt: skip
    runs: dict[str, list[tuple[dict, dict]]] = {name: [] for name in trees}
    print("load average at start: " + ", ".join(f"{x:.2f}" for x in os.getloadavg()))
    for _ in range(args.repeats):
        for name, tree in trees.items():
            with tempfile.TemporaryDirectory() as tmp:
                work, cache = Path(tmp), Path(tmp) / "numba"
                cold = run(tree, cache, args.scene, work)
                warm = run(tree, cache, args.scene, work)
                runs[name].append((cold, warm))
    print("load average at end: " + ", ".join(f"{x:.2f}" for x in os.getloadavg()) + "\n")
    for name in trees:
        cold, warm = runs[name][-1]
        ce, we = per_entry(cold["events"]), per_entry(warm["events"])
        print(f"{name} ({trees[name]}), last round, scene {args.scene}\n")
        print("| entry point | cold compile CPU s | warm load CPU s |\n|---|---|---|")
        for k, v in ce.items():
            print(f"| {short(k)} | {v:.2f} | {we.get(k, 0.0):.2f} |")
        print("\n| kernel | signatures | own cold CPU s |\n|---|---|---|")
        for k, (n, t) in sorted(per_kernel(cold["events"]).items(), key=lambda kv: -kv[1][1]):
            print(f"| {short(k)} | {n}{' (!)' if n > 1 else ''} | {t:.2f} |")
        print()
    head = ("tree", "cold: compile CPU s", "cold: process s", "cold: wall_time",
            "warm: load CPU s", "warm: process s", "warm: wall_time")  # fmt: skip
    print("| " + " | ".join(head) + " |\n|" + "---|" * len(head))
    for name in trees:
        rs = runs[name]

        def med(f) -> float:
            return statistics.median(f(c, w) for c, w in rs)  # noqa: B023

        cells = [
            med(lambda c, w: sum(per_entry(c["events"]).values())),
            med(lambda c, w: c["process"]),
            med(lambda c, w: c["wall_time"]),
            med(lambda c, w: sum(per_entry(w["events"]).values())),
            med(lambda c, w: w["process"]),
            med(lambda c, w: w["wall_time"]),
        ]
        print(f"| {name} | " + " | ".join(f"{x:.2f}" for x in cells) + " |")
    print(f"\n{args.repeats} round(s) per tree (medians); compile s: the entry points' sum")


if __name__ == "__main__":
    main()
