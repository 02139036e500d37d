"""Motion queries of the bundled scenes' plans: ours against the landed code and mplib.

    python bench/bench_motion.py [--scenes serving shelf cabinet clutter two_tables]
        [--seeds 0 1 2 3 4] [--budget 2] [--landed /work/main] [--mplib]
        [--planners RRTConnect] [--rates] [--dump FILE] [--mplib-unsimplified]

1. The queries: every motion query the synergy loop of *this* tree issues while
   planning each scene with each seed (start, goal, resting objects, held object
   and grasp), cached under ``$LTLMANIP_CACHE_DIR/bench-motion``.
2. Each query is planned, with the same budget and OMPL's RRTConnect, by this tree
   (``OmplBackend.plan``: straight-line shortcut, then OMPL with edges checked in
   batches, then the dense re-check and repair; with the scene's clearance and with
   none), by the landed code (``--landed DIR``: the same call in a subprocess with
   ``PYTHONPATH=DIR``) and, with ``--mplib``, by mplib 0.2.1 (its OMPL RRTConnect and
   FCL, driven in a venv of its own because it needs numpy < 2; its SRDF disables the
   link pairs our self-collision check skips). Runs are interleaved scene by scene.
3. Every returned path is re-checked densely (0.002 rad, FCL, zero clearance) by this
   tree's reference checker; the table counts the paths that fail, and sums the solved
   paths' lengths in joint space (how much the simplifier shortened them).
4. ``--rates``: state checks/s (single configurations, uniform in the joint box),
   edge checks/s (edges of 0.3 rad from each query's start, as each planner checks
   them) and states/s of the free ones among those edges checked densely as one batch
   (what the broad phase clears), in each query's world, this tree against the landed
   code.

Times are wall-clock medians per query; the machine may be shared (see ``uptime``).
``--dump FILE`` writes the queries and every run's per-query results (times, paths).
``--mplib-unsimplified`` adds mplib without its path simplification (OMPL's
``simplifyMax``, its default; ours shortens with RRT-Rope instead, ``motion/_planner.py``),
to show what the choice of simplifier accounts for; the ratios stay against mplib's
default.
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
sys.path.insert(0, os.environ.get("LTLMANIP_BENCH_PATH", str(ROOT)))

import numpy as np  # noqa: E402

SPECS = {
    "serving": "serving_phi4.ltl",
    "shelf": "shelf.ltl",
    "cabinet": "cabinet.ltl",
    "clutter": "clutter.ltl",
    "two_tables": "two_tables.ltl",
}
MPLIB = "mplib==0.2.1"


def cache_dir() -> Path:
    base = os.environ.get("LTLMANIP_CACHE_DIR") or str(Path.home() / ".cache" / "ltlmanip")
    return Path(base) / "bench-motion"


# -- 1. queries ----------------------------------------------------------------------------
def collect(scene_name: str, seed: int) -> list[dict]:
    """The loop's motion queries for one plan (cached; planned in a process of its own,
    since OMPL takes only the first seed of a process)."""
    path = cache_dir() / f"queries-{scene_name}-s{seed}.json"
    if not path.is_file():
        path.parent.mkdir(parents=True, exist_ok=True)
        cmd = [sys.executable, __file__, "--worker", "collect", "--input", scene_name]
        subprocess.run([*cmd, "--seed", str(seed), "--output", str(path)], check=True)
    return json.loads(path.read_text())


def collect_worker(scene_name: str, seed: int, path: Path) -> None:
    from ltlmanip.api import PlanOptions, load_problem, open_backend, plan_problem

    problem = load_problem(
        ROOT / "scenes" / f"{scene_name}.toml", ROOT / "specs" / SPECS[scene_name]
    )
    options = PlanOptions(seed=seed)
    backend = open_backend(problem, options)
    seen: dict = {}
    inner = backend.plan

    def record(query, budget, **kw):
        seen.setdefault(query.key, query)
        return inner(query, budget, **kw)

    backend.plan = record  # type: ignore[method-assign]
    try:
        plan_problem(problem, options, backend=backend)
    finally:
        backend.close()
    out = [
        {
            "start": list(q.start),
            "goal": list(q.goal),
            "placements": [list(p) for p in q.world.placements],
            "held": q.world.held,
            "grasp": q.world.grasp,
        }
        for q in seen.values()
    ]
    path.write_text(json.dumps(out))


def _landed_only() -> None:
    """In a worker for another tree (``LTLMANIP_BENCH_PATH``), import only that tree's
    modules: the editable install's finder would otherwise supply this tree's for the
    modules that tree lacks (5c2056c, before issue 19, has no ``ltlmanip.world``)."""
    if os.environ.get("LTLMANIP_BENCH_PATH"):
        sys.meta_path[:] = [f for f in sys.meta_path if "Editable" not in type(f).__name__]


def _world_names():
    """(WorldState, MotionQuery, MotionStatus) of the tree on sys.path: ``ltlmanip.world``,
    or where 5c2056c kept them (``synergy._protocols``)."""
    try:
        from ltlmanip.world import MotionQuery, MotionStatus, WorldState
    except ImportError:
        from ltlmanip.synergy._protocols import MotionQuery, MotionStatus, WorldState
    return WorldState, MotionQuery, MotionStatus


def world_of(q: dict):
    WorldState = _world_names()[0]
    held = q["held"]
    return WorldState(
        tuple(tuple(p) for p in q["placements"]), held, q.get("grasp") if held else None
    )


# -- 2. workers ------------------------------------------------------------------------------
def worker(args) -> None:
    """Plan the queries of ``--input`` with the ltlmanip on sys.path; write ``--output``."""
    _landed_only()
    from ltlmanip.motion import build_backend
    from ltlmanip.scene import load_scene

    _, MotionQuery, MotionStatus = _world_names()

    job = json.loads(Path(args.input).read_text())
    scene = load_scene(job["scene"])
    kw = {} if job["clearance"] is None else {"clearance": job["clearance"]}
    backend = build_backend(scene, planner=job["planner"], seed=job["seed"], **kw)
    if job.get("edge_step"):
        backend.edge_step = job["edge_step"]
    results = []
    for q in [] if job.get("rates_only") else job["queries"]:
        query = MotionQuery(tuple(q["start"]), tuple(q["goal"]), world_of(q))
        t0 = time.perf_counter()
        r = backend.plan(query, job["budget"], resume=False, reuse=False)
        dt = time.perf_counter() - t0
        ok = r.status is MotionStatus.SOLVED
        results.append({"time": dt, "solved": ok, "path": [list(p) for p in r.path] if ok else []})
    out = {"results": results}
    if job.get("rates"):
        out["rates"] = rates(backend, job)
    backend.close()
    Path(args.output).write_text(json.dumps(out))


def rates(backend, job) -> dict:
    """Single-state checks/s and edge checks/s in the queries' worlds."""
    world = backend.world
    fast = hasattr(world, "fast_checker")
    rng = np.random.default_rng(0)
    m = backend.model
    states = edges = 0
    t_state = t_edge = t_free = 0.0
    edge_states = free = 0
    for q in job["queries"]:
        w = world_of(q)
        checker = world.fast_checker(w) if fast else world.checker(w)
        Q = rng.uniform(m.lower, m.upper, (200, m.n_joints))
        t0 = time.perf_counter()
        for x in Q:
            checker.valid_in_bounds(x)
        t_state += time.perf_counter() - t0
        states += len(Q)
        start = np.asarray(q["start"])
        d = rng.normal(size=(10, m.n_joints))
        ends = start + 0.3 * d / np.abs(d).max(axis=1, keepdims=True)
        ends = np.clip(ends, m.lower, m.upper)
        t0 = time.perf_counter()
        if fast:  # the planner's edge check: one batch per edge
            for e in ends:
                checker.motion_valid(start, e, backend.edge_step)
        else:  # the landed planner: OMPL's discrete validator, one callback per state
            step = backend.resolution * float(np.linalg.norm(m.upper - m.lower))
            for e in ends:
                n = max(1, int(np.ceil(np.linalg.norm(e - start) / step)))
                for t in np.linspace(0, 1, n + 1)[1:]:
                    edge_states += 1
                    if not checker.valid_in_bounds(start + t * (e - start)):
                        break
        t_edge += time.perf_counter() - t0
        edges += len(ends)
        # free dense edges (0.002 rad) as one batch each: the broad phase clears them
        dense = [np.linspace(start, e, 151) for e in ends]
        dense = [Q for Q in dense if checker.first_invalid(Q) is None]
        t0 = time.perf_counter()
        for Q in dense:
            checker.first_invalid(Q)
        t_free += time.perf_counter() - t0
        free += sum(len(Q) for Q in dense)
    return {
        "states_per_s": states / t_state,
        "edges_per_s": edges / t_edge,
        "free_batch_states_per_s": free / t_free if t_free else float("nan"),
    }


def run_worker(kind: str, path: str | None, job: dict) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        src, dst = Path(tmp) / "in.json", Path(tmp) / "out.json"
        src.write_text(json.dumps(job))
        env = dict(os.environ)
        if path is not None:
            env["PYTHONPATH"] = path
            env["LTLMANIP_BENCH_PATH"] = path
        cmd = [
            sys.executable,
            __file__,
            "--worker",
            kind,
            "--input",
            str(src),
            "--output",
            str(dst),
        ]
        subprocess.run(cmd, env=env, check=True, cwd=tmp)
        return json.loads(dst.read_text())


# -- mplib ------------------------------------------------------------------------------------
MPLIB_WORKER = r"""
import json, sys, time
import numpy as np
import mplib
from mplib.pymp import Pose
from mplib.collision_detection import fcl as mfcl

job = json.loads(open(sys.argv[1]).read())
planner = mplib.Planner(urdf=job["urdf"], srdf=job["srdf"], move_group=job["ee_link"])
world = planner.planning_world
art = planner.robot.get_name()
names = list(planner.user_joint_names)
move = list(planner.move_group_joint_indices)
order = [names.index(j) for j in job["joints"]]
assert sorted(order) == sorted(move), (job["joints"], names, move)
full = np.zeros(len(names))
for j, v in job["fixed"].items():
    if j in names:
        full[names.index(j)] = v
ee_id = planner.user_link_names.index(job["ee_link"])


def geom(g):
    if g["type"] == "box":
        return mfcl.Box(np.array(g["size"], dtype=float))
    if g["type"] == "cylinder":
        return mfcl.Cylinder(g["radius"], g["length"])
    if g["type"] == "sphere":
        return mfcl.Sphere(g["radius"])
    raise ValueError(g["type"])


def pose(T):
    return Pose(np.asarray(T, dtype=float))


def body(name, b):
    shape = mfcl.CollisionObject(geom(b["geom"]))
    return mfcl.FCLObject(name, pose(b["T"]), [shape], [Pose()])


for ob in job["obstacles"]:
    world.add_object(body(ob["name"], ob))
out = []
for q in job["queries"]:
    for name in list(world.get_object_names()):
        if name.startswith("obj:"):
            if world.is_object_attached(name):
                world.detach_object(name, True)
            else:
                world.remove_object(name)
    for o in q["resting"]:
        world.add_object(body("obj:" + o["name"], o))
    start = np.asarray(q["start"]); goal = np.asarray(q["goal"])
    full_s = full.copy(); full_s[order] = start
    planner.robot.set_qpos(full_s, True)
    if q["held"] is not None:
        h = q["held"]
        g, T = geom(h["geom"]), pose(h["T"])
        world.attach_object("obj:" + h["name"], g, art, ee_id, T, job["touch_links"])
    s = full_s[move]
    g = full.copy(); g[order] = goal; g = g[move]
    t0 = time.perf_counter()
    simplify = job["simplify"]
    status, path = planner.planner.plan(s, [g], time=job["budget"], range=0.0, simplify=simplify)
    dt = time.perf_counter() - t0
    ok = status == "Exact solution"
    P = []
    if ok:
        inv = [move.index(names.index(j)) for j in job["joints"]]
        P = [list(map(float, np.asarray(p)[inv])) for p in np.asarray(path)]
    out.append({"time": dt, "solved": ok, "path": P})
open(sys.argv[2], "w").write(json.dumps({"results": out}))
"""


def mplib_python() -> Path:
    """The venv with mplib (created on first use); raises with the reason if it cannot be."""
    venv = cache_dir().parent / "mplib-venv"
    py = venv / "bin" / "python"
    ok = (
        py.is_file()
        and subprocess.run([py, "-c", "import mplib"], capture_output=True).returncode == 0
    )
    if not ok:
        subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
        r = subprocess.run(
            [venv / "bin" / "pip", "install", "-q", MPLIB, "numpy<2"],
            capture_output=True,
            text=True,
        )
        if r.returncode:
            raise RuntimeError(f"pip install {MPLIB} 'numpy<2' failed: {r.stderr.strip()[-800:]}")
    return py


def geometry_json(geometry) -> dict:
    from ltlmanip.scene import Box, Cylinder, Sphere

    if isinstance(geometry, Box):
        return {"type": "box", "size": list(geometry.size)}
    if isinstance(geometry, Cylinder):
        return {"type": "cylinder", "radius": geometry.radius, "length": geometry.length}
    if isinstance(geometry, Sphere):
        return {"type": "sphere", "radius": geometry.radius}
    raise ValueError(f"the mplib worker takes primitives only, not {geometry!r}")


def mplib_job(scene, model, queries, budget: float, tmp: Path) -> dict:
    """The mplib worker's input: URDF, an SRDF from our checked pairs, world, queries."""
    from ltlmanip.collision import CollisionWorld, checked_pairs

    checked = {frozenset(p) for p in checked_pairs(model)}
    links = sorted({s.link for s in model.shapes})
    lines = ['<?xml version="1.0"?>', f'<robot name="{model.name}">']
    for i, a in enumerate(links):
        for b in links[i + 1 :]:
            if frozenset((a, b)) not in checked:
                lines.append(f'  <disable_collisions link1="{a}" link2="{b}" reason="Never"/>')
    lines.append("</robot>")
    srdf = tmp / "robot.srdf"
    srdf.write_text("\n".join(lines))
    urdf = Path(scene.robot.urdf)
    world = CollisionWorld(scene, model, ())
    ee_frame = model.link_frame[model.ee_link][0]
    touch = sorted({s.link for s in model.shapes if s.frame == ee_frame})
    fixed = dict(scene.robot.fixed_joints)
    if "panda_finger_joint1" in fixed:  # the mimic finger
        fixed.setdefault("panda_finger_joint2", fixed["panda_finger_joint1"])
    jobs = []
    for q in queries:
        resting = [
            {
                "name": o,
                "geom": geometry_json(scene.object(o).geometry),
                "T": scene.location(loc).pose.matrix().tolist(),
            }
            for o, loc in q["placements"]
        ]
        held = None
        if q["held"]:
            T = world.held_transform(q["held"], q.get("grasp"))
            held = {
                "name": q["held"],
                "geom": geometry_json(scene.object(q["held"]).geometry),
                "T": T.tolist(),
            }
        jobs.append({"start": q["start"], "goal": q["goal"], "resting": resting, "held": held})
    return {
        "urdf": str(urdf),
        "srdf": str(srdf),
        "ee_link": model.ee_link,
        "joints": list(model.joint_names),
        "fixed": fixed,
        "touch_links": touch,
        "budget": budget,
        "obstacles": [
            {"name": o.name, "geom": geometry_json(o.geometry), "T": o.pose.matrix().tolist()}
            for o in scene.obstacles
        ],
        "queries": jobs,
    }


def run_mplib(py: Path, job: dict, tmp: Path) -> dict:
    src, dst, script = tmp / "mplib-in.json", tmp / "mplib-out.json", tmp / "mplib_worker.py"
    src.write_text(json.dumps(job))
    script.write_text(MPLIB_WORKER)
    subprocess.run([str(py), str(script), str(src), str(dst)], check=True, cwd=tmp)
    return json.loads(dst.read_text())


# -- 3. the table ------------------------------------------------------------------------------
def path_length(path: list) -> float:
    """A path's length in joint space (the sum of its edges' Euclidean lengths)."""
    p = np.asarray(path, dtype=float)
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum()) if len(p) > 1 else 0.0


def dense_failures(scene, model, queries, results) -> int:
    from ltlmanip.collision import CollisionWorld, checked_pairs

    world = CollisionWorld(scene, model, checked_pairs(model))
    bad = 0
    for q, r in zip(queries, results, strict=True):
        if r["solved"] and world.checker(world_of(q), margin=0.0).check_path(r["path"]):
            bad += 1
    return bad


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", nargs="+", default=list(SPECS))
    ap.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2, 3, 4])
    ap.add_argument("--budget", type=float, default=2.0)
    ap.add_argument(
        "--landed", default=None, help="a checkout of the landed code (e.g. /work/main)"
    )
    ap.add_argument("--mplib", action="store_true", help=f"also run {MPLIB} (venv of its own)")
    ap.add_argument(
        "--mplib-unsimplified",
        action="store_true",
        help="with --mplib, also a run without mplib's simplification (simplifyMax)",
    )
    ap.add_argument("--planners", nargs="+", default=["RRTConnect"], help="our planners")
    ap.add_argument("--rates", action="store_true", help="state and edge checks/s")
    ap.add_argument(
        "--edge-steps", nargs="+", type=float, default=[None], help="our edge steps (rad)"
    )
    ap.add_argument("--no-zero", action="store_true", help="skip our runs without clearance")
    ap.add_argument("--rates-only", action="store_true", help="only the check rates")
    ap.add_argument("--dump", help="write every run's per-query results to this JSON file")
    ap.add_argument("--worker", choices=["ours", "landed", "collect"], help=argparse.SUPPRESS)
    ap.add_argument("--seed", type=int, default=0, help=argparse.SUPPRESS)
    ap.add_argument("--input", help=argparse.SUPPRESS)
    ap.add_argument("--output", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker == "collect":
        collect_worker(args.input, args.seed, Path(args.output))
        return
    if args.worker:
        worker(args)
        return
    from ltlmanip.robot import load_robot_spec
    from ltlmanip.scene import load_scene

    print(
        f"# bench_motion: budget {args.budget:g} s, seeds {args.seeds}; uptime: {os.getloadavg()}"
    )
    py = None
    if args.mplib:
        try:
            py = mplib_python()
        except (RuntimeError, subprocess.CalledProcessError, OSError) as err:
            print(f"# mplib not run: {err}")
    rows, rate_rows = [], []
    dumped: dict[str, dict] = {}
    for name in args.scenes:
        path = ROOT / "scenes" / f"{name}.toml"
        queries = [q for s in args.seeds for q in collect(name, s)]
        scene = load_scene(path)
        model = load_robot_spec(scene.robot)
        runs: dict[str, dict] = {}
        if args.rates_only:
            job = {"scene": str(path), "seed": 0, "budget": 0, "queries": queries}
            job.update(planner="RRTConnect", clearance=None, rates=True, rates_only=True)
            for label, where in (("ours", None), ("landed", args.landed)):
                if label == "ours" or where:
                    r = run_worker(label, where, job)["rates"]
                    rate_rows.append((name, label, *r.values()))
            continue
        with tempfile.TemporaryDirectory() as t:
            tmp = Path(t)
            base = {"scene": str(path), "seed": 0, "budget": args.budget, "queries": queries}
            variants = [(None, "")] if args.no_zero else [(None, ""), (0.0, " c=0")]
            for planner in args.planners:
                for step in args.edge_steps:
                    for clearance, tag in variants:
                        label = f"ours {planner}{tag}" + (f" step {step:g}" if step else "")
                        job = {**base, "planner": planner, "clearance": clearance}
                        job["edge_step"] = step
                        job["rates"] = args.rates and not runs
                        runs[label] = run_worker("ours", None, job)
            if args.landed:
                job = {**base, "planner": "RRTConnect", "clearance": None, "rates": args.rates}
                runs["landed RRTConnect"] = run_worker("landed", args.landed, job)
            if py is not None:
                mjob = mplib_job(scene, model, queries, args.budget, tmp)
                variants = [("mplib RRTConnect", True)]
                if args.mplib_unsimplified:
                    variants.append(("mplib RRTConnect unsimplified", False))
                for label, simplify in variants:
                    try:
                        runs[label] = run_mplib(py, {**mjob, "simplify": simplify}, tmp)
                    except (subprocess.CalledProcessError, ValueError) as err:
                        print(f"# {label} failed on {name}: {err}")
        ref = runs.get("mplib RRTConnect")
        dumped[name] = {"queries": queries, "runs": runs}
        for label, out in runs.items():
            res = out["results"]
            times = [r["time"] for r in res]
            med = statistics.median(times)
            ratio = ""
            if ref is not None:
                ratio = f"{med / statistics.median(r['time'] for r in ref['results']):.2f}"
            rows.append(
                (
                    name,
                    label,
                    len(res),
                    sum(r["solved"] for r in res),
                    dense_failures(scene, model, queries, res),
                    med * 1000,
                    sum(times),
                    ratio,
                    sum(path_length(r["path"]) for r in res if r["solved"]),
                )
            )
            if "rates" in out:
                got = out["rates"]
                rate_rows.append(
                    (
                        name,
                        label,
                        got["states_per_s"],
                        got["edges_per_s"],
                        got.get("free_batch_states_per_s", float("nan")),
                    )
                )
    if args.dump:
        Path(args.dump).write_text(json.dumps(dumped))
    head = ("scene", "run", "queries", "solved", "dense fail", "median ms", "total s", "x mplib")
    head += ("path length (rad)",)
    if rows:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
    for r in rows:
        cells = f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} | {r[4]} | {r[5]:.1f} | {r[6]:.2f} | {r[7]} |"
        print(f"{cells} {r[8]:.1f} |")
    if rate_rows:
        print()
        print("| scene | run | state checks/s | edge checks/s | free-edge batch states/s |")
        print("|---|---|---|---|---|")
        for r in rate_rows:
            print(f"| {r[0]} | {r[1]} | {r[2]:.0f} | {r[3]:.0f} | {r[4]:.0f} |")
    print(f"# uptime at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
