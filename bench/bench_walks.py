"""The compiled broad phase alone: certified edge walks and cleared-state slacks on the
bundled scenes' query worlds, this tree against another in the same run. Prints a table.

    python bench/bench_walks.py                                  # this tree only
    python bench/bench_walks.py --landed /work/landed --rounds 5 # against another tree
    python bench/bench_walks.py --scenes clutter two_tables

For each scene, the motion queries of its plans (``bench_motion.py``'s, seeds 0-4,
cached under ``$LTLMANIP_CACHE_DIR/bench-motion``) give the worlds (placements, held
object); in each world, 60 edges of 0.4 rad (largest joint) from the query's start and
300 states around it (both seeded, the same in every tree) go through
``FastChecker.edge_walk`` at the backend's edge step and ``FastChecker.slack``. Each
tree runs in a process of its own (``PYTHONPATH``), the trees alternating, ``--rounds``
rounds; a cell is the fastest round (the work is the same every round). ``digest``
hashes every walk's uncertified samples and every slack (rounded to 1e-12 m): two trees
with the same digest certified exactly the same samples, so their times compare like
for like. ``probes`` are the states the walks computed a slack for.

Needs a tree with the compiled walk (``FastChecker.edge_walk``, issue 19).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))

SCENES = ("serving", "shelf", "cabinet", "clutter", "two_tables")
SEEDS = range(5)
EDGES, STATES, REACH = 60, 300, 0.4


def worker(scene_name: str, seeds: list[int]) -> dict:
    """Walk and slack every query world of one scene with the ltlmanip on sys.path."""
    import numpy as np
    from bench_motion import _landed_only, collect, world_of

    _landed_only()
    from ltlmanip.motion import build_backend
    from ltlmanip.scene import load_scene

    queries = [q for s in seeds for q in collect(scene_name, s)]
    backend = build_backend(load_scene(ROOT / "scenes" / f"{scene_name}.toml"), seed=0)
    m = backend.model
    rng = np.random.default_rng(0)
    jobs = []
    for q in queries:
        checker = backend.world.fast_checker(world_of(q))
        start = np.asarray(q["start"])
        d = rng.normal(size=(EDGES, m.n_joints))
        ends = np.clip(start + REACH * d / np.abs(d).max(axis=1, keepdims=True), m.lower, m.upper)
        Q = np.clip(start + rng.normal(0, 0.3, (STATES, m.n_joints)), m.lower, m.upper)
        jobs.append((checker, start, ends, Q))
    for checker, start, ends, Q in jobs[:2]:  # compile or load the kernels
        checker.slack(Q)
        checker.edge_walk(start, ends[0], backend.edge_step)
    digest = hashlib.sha256()
    probes = left = 0
    t0 = time.perf_counter()
    for checker, start, ends, _ in jobs:
        before = checker.states
        for e in ends:
            samples, n = checker.edge_walk(start, e, backend.edge_step)
            digest.update(samples.tobytes())
            digest.update(n.to_bytes(4, "little", signed=True))
            left += len(samples)
        probes += checker.states - before
    walks = time.perf_counter() - t0
    t0 = time.perf_counter()
    slacks = [checker.slack(Q) for checker, _, _, Q in jobs]
    slack = time.perf_counter() - t0
    for s in slacks:
        digest.update(np.round(s, 12).tobytes())
    backend.close()
    return {
        "walks": walks,
        "slack": slack,
        "edges": len(jobs) * EDGES,
        "states": len(jobs) * STATES,
        "probes": probes,
        "left": left,
        "digest": digest.hexdigest()[:12],
    }


def run(tree: Path | None, scene_name: str, seeds: list[int]) -> dict:
    """One worker process for ``tree`` (None: this one)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    if tree is not None:
        env["PYTHONPATH"] = str(tree)
        env["LTLMANIP_BENCH_PATH"] = str(tree)
    cmd = [sys.executable, __file__, "--worker", scene_name, "--seeds", *map(str, seeds)]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenes", nargs="+", default=list(SCENES), choices=SCENES)
    ap.add_argument("--seeds", nargs="+", type=int, default=list(SEEDS))
    ap.add_argument("--landed", type=Path, help="another checkout, run in the same rounds")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        print(json.dumps(worker(args.worker, args.seeds)))
        return
    trees = {"ours": None} | ({"landed": args.landed} if args.landed else {})
    print(f"# bench_walks: seeds {args.seeds}, {args.rounds} rounds; load {os.getloadavg()}")
    print("| scene | tree | edges | probes | uncertified | walks ms | us / probe | states "
          "| slack ms | us / state | digest |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for scene_name in args.scenes:
        best: dict[str, dict] = {}
        for _ in range(args.rounds):
            for name, tree in trees.items():
                r = run(tree, scene_name, args.seeds)
                if (
                    name not in best
                    or r["walks"] + r["slack"] < best[name]["walks"] + best[name]["slack"]
                ):
                    best[name] = r
        for name, r in best.items():
            print(
                f"| {scene_name} | {name} | {r['edges']:,} | {r['probes']:,} | {r['left']:,} "
                f"| {r['walks'] * 1e3:.1f} | {r['walks'] / r['probes'] * 1e6:.2f} "
                f"| {r['states']:,} | {r['slack'] * 1e3:.1f} "
                f"| {r['slack'] / r['states'] * 1e6:.2f} | {r['digest']} |",
                flush=True,
            )
    print(f"# load at the end {os.getloadavg()}")


if __name__ == "__main__":
    main()
