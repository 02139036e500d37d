"""OMPL path simplifiers on the motion queries of the bundled scenes' plans, in one process.

    python bench/bench_simplifiers.py [--scenes two_tables clutter] [--rounds 3]

The queries are ``bench_motion.py``'s (cached under ``$LTLMANIP_CACHE_DIR/bench-motion``;
run that first). Each query is planned by this tree's ``OmplBackend.plan`` (RRTConnect,
2 s budget, the scene's clearance), with the solution shortened by each variant in turn;
rounds alternate the variants. Per variant and round: the median query time, the summed
length in joint space of the returned paths, and the edge checks made (our
``MotionValidator`` calls). ``kept`` is ``motion/_planner.py``'s ``shorten``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))

from bench_motion import collect, path_length, world_of  # noqa: E402

import ltlmanip.motion._planner as planner  # noqa: E402


def _max(s, g):
    s.simplifyMax(g)


def _rope_between(s, g):
    s.reduceVertices(g)
    s.ropeShortcutPath(g)
    s.reduceVertices(g)


def _rope_twice(s, g):
    s.reduceVertices(g)
    s.ropeShortcutPath(g)
    s.reduceVertices(g)
    s.ropeShortcutPath(g)
    s.reduceVertices(g)


def _partial(s, g):
    s.reduceVertices(g)
    s.partialShortcutPath(g)
    s.reduceVertices(g)


VARIANTS = {
    "simplifyMax": _max,
    "kept (rope, reduce)": planner.shorten,
    "reduce, rope, reduce": _rope_between,
    "rope twice": _rope_twice,
    "reduce, partial shortcut, reduce": _partial,
}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", nargs="+", default=["two_tables", "clutter"])
    ap.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2, 3, 4])
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    from ltlmanip.motion import build_backend
    from ltlmanip.scene import load_scene
    from ltlmanip.world import MotionQuery

    checks = [0]
    check_motion = planner._EdgeValidator.checkMotion

    def counted(self, s1, s2):
        checks[0] += 1
        return check_motion(self, s1, s2)

    planner._EdgeValidator.checkMotion = counted  # type: ignore[method-assign]
    print(f"# bench_simplifiers: rounds {args.rounds}; uptime: {os.getloadavg()}")
    print("| scene | simplifier | median ms per round | path length (rad) | edge checks |")
    print("|---|---|---|---|---|")
    for name in args.scenes:
        queries = [q for s in args.seeds for q in collect(name, s)]
        backend = build_backend(load_scene(ROOT / "scenes" / f"{name}.toml"), planner="RRTConnect")
        rows: dict[str, list[tuple[float, float, int]]] = {v: [] for v in VARIANTS}

        def run(q, backend=backend):
            query = MotionQuery(tuple(q["start"]), tuple(q["goal"]), world_of(q))
            t0 = time.perf_counter()
            r = backend.plan(query, 2.0, resume=False, reuse=False)
            return time.perf_counter() - t0, path_length(r.path)

        for q in queries:  # warm: kernels loaded, caches of the world built
            run(q)
        for _ in range(args.rounds):
            for label, variant in VARIANTS.items():
                planner.shorten = variant
                checks[0] = 0
                out = [run(q) for q in queries]
                rows[label].append(
                    (statistics.median(t for t, _ in out), sum(n for _, n in out), checks[0])
                )
        backend.close()
        for label, got in rows.items():
            med = ", ".join(f"{m * 1000:.1f}" for m, _, _ in got)
            length = ", ".join(f"{n:.1f}" for _, n, _ in got)
            made = ", ".join(str(c) for _, _, c in got)
            print(f"| {name} | {label} | {med} | {length} | {made} |")
    planner.shorten = VARIANTS["kept (rope, reduce)"]


if __name__ == "__main__":
    main()
