"""Collision and motion-planning speed on the serving scene; prints a table.

    python bench/bench_collision.py [--scene scenes/serving.toml] [--queries 12] [--budget 10]

Rows: state validity checks per second (FK + FCL, single configurations),
edge validation states per second (batch FK + FCL), naive yourdfpy FK + FCL
for comparison, and the median motion-query time of the scene's grasp/place
queries (start -> pre-image, pre-image -> pre-image with the object held),
all queries and those that needed OMPL (not solved by a straight-path shortcut).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from ltlmanip.collision import interpolate
from ltlmanip.motion import build_backend
from ltlmanip.scene import load_scene
from ltlmanip.world import MotionQuery, MotionStatus, WorldState


def rate(fn, items) -> float:
    """Items per CPU second of this process (the machine may be shared; see the header)."""
    t = time.process_time()
    for x in items:
        fn(x)
    return len(items) / (time.process_time() - t)


def naive_rate(backend, checker, Q) -> float:
    """yourdfpy FK per configuration, then the same FCL checks."""
    import yourdfpy

    urdf = yourdfpy.URDF.load(str(backend.scene.robot.urdf))
    m = backend.model
    extra = np.zeros(len(urdf.actuated_joint_names) - m.n_joints)
    frame_of = {f: n for n, (f, T) in m.link_frame.items() if np.allclose(T, np.eye(4))}

    def check(q):
        urdf.update_cfg(np.r_[q, extra])
        F = np.stack(
            [
                m.T_world_base @ urdf.get_transform(frame_of[f], urdf.base_link)
                for f in range(len(m.A))
            ]
        )
        return checker._valid_frames(F)

    return rate(check, list(Q))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", default="scenes/serving.toml")
    ap.add_argument("--queries", type=int, default=12)
    ap.add_argument("--budget", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    scene = load_scene(args.scene)
    backend = build_backend(scene, seed=args.seed)
    m = backend.model
    initial = WorldState(tuple(sorted((o.name, o.initial) for o in scene.objects)), None)
    checker = backend.world.checker(initial)
    rng = np.random.default_rng(args.seed)
    Q = list(rng.uniform(m.lower, m.upper, (20000, m.n_joints)))
    single = max(rate(checker.valid_in_bounds, Q[i::4]) for i in range(4))
    valid_frac = float(np.mean([checker.valid(q) for q in Q[:2000]]))
    naive = naive_rate(backend, checker, Q[:1000])
    # edges: straight lines between collision-free random states, densely interpolated
    free = [q for q in Q[:4000] if checker.valid(q)]
    edges = [interpolate(free[i], free[i + 1]) for i in range(0, 400, 2)]
    states = sum(len(e) for e in edges)
    # first_invalid stops at the first collision, so count only the states actually checked
    edge_rate = 0.0
    for _ in range(3):
        checked = 0
        t = time.process_time()
        for e in edges:
            i = checker.first_invalid(e)
            checked += len(e) if i is None else i + 1
        edge_rate = max(edge_rate, checked / (time.process_time() - t))

    # grasp/place queries
    objs = scene.objects
    queries = []
    for o in objs:
        pre = backend.preimage(o.name, o.initial)
        if pre.config is None:
            continue
        others = tuple(sorted((x.name, x.initial) for x in objs if x.name != o.name))
        queries.append(
            MotionQuery(
                backend.start_config,
                pre.config,
                WorldState(tuple(sorted(initial.placements)), None),
            )
        )
        occupied = {x.initial for x in objs}
        for loc in scene.locations:
            if loc.name in occupied:
                continue
            goal = backend.preimage(o.name, loc.name)
            if goal.config is not None:
                queries.append(MotionQuery(pre.config, goal.config, WorldState(others, o.name)))
    queries = queries[: args.queries]
    times, sampled, solved = [], [], 0
    for q in queries:
        r = backend.plan(q, args.budget)
        times.append(r.total_time)
        if r.message != "shortcut":  # straight joint-space path found: no OMPL call
            sampled.append(r.total_time)
        solved += r.status is MotionStatus.SOLVED
    backend.close()

    rows = [
        (
            "state validity, FK(numpy)+FCL, single",
            f"{single:,.0f} checks/s",
            f"{valid_frac:.0%} of random states valid",
        ),
        (
            "edge validation, batch FK+FCL",
            f"{edge_rate:,.0f} states/s",
            f"{len(edges)} edges at 0.002 rad, {checked} of {states} states checked",
        ),
        ("naive yourdfpy FK + same FCL", f"{naive:,.0f} checks/s", "for comparison"),
        (
            "motion query (shortcut or OMPL), median",
            f"{statistics.median(times):.3f} s",
            f"{solved}/{len(queries)} solved within {args.budget:g} s; max {max(times):.3f} s",
        ),
        (
            f"  of which OMPL {backend.planner_name}, median",
            f"{statistics.median(sampled):.3f} s" if sampled else "-",
            f"{len(sampled)} of {len(queries)} queries needed sampling",
        ),
    ]
    w = max(len(r[0]) for r in rows)
    print(
        f"rates per CPU second of this process (load average {os.getloadavg()[0]:.1f} on "
        f"{os.cpu_count()} cores); solve times are wall clock"
    )
    print(
        f"{scene.name}: {m.n_joints} joints, {len(m.shapes)} robot shapes, "
        f"{len(backend.world.self_pairs)} self-collision shape pairs, "
        f"{len(scene.obstacles)} obstacles + {len(scene.objects)} objects"
    )
    print(f"{'measure'.ljust(w)}  {'value':>18}  notes")
    for name, value, note in rows:
        print(f"{name.ljust(w)}  {value:>18}  {note}")


if __name__ == "__main__":
    main()
