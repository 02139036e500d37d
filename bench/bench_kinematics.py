"""Kinematics and IK speed, ours against the landed code (and pinocchio if installed); a table.

    python bench/bench_kinematics.py [--baseline 5c2056c] [--configs 20000] [--no-preimages]

The baseline is the numpy FK and scipy ``least_squares`` IK of a git revision
(``git show <rev>:ltlmanip/robot/_fk.py`` / ``_ik.py``, loaded as temporary
modules over today's :class:`RobotModel`). Rows:

- FK, configurations per CPU second: one at a time (``frames``) and batched
  (``frames_batch``, ``--configs`` random configurations of the Panda);
- Jacobians per CPU second (the baseline's is the residual Jacobian inside
  its ``solve_ik``, copied here verbatim);
- IK on the pre-image targets of the bundled scenes (every object, grasp and
  location: the contact pose and the pre-image above it, each distinct
  target once): one seed from the robot's start (``seeds=1``), and the
  pre-images' own call (``seeds=16, enough=4``, no collision filter);
  median milliseconds per call and targets solved;
- pinocchio (``--pin-site`` or installed): FK and Jacobians per second from
  Python, and its documented CLIK loop on the Panda's targets;
- the bundled scenes' pre-images themselves (``OmplBackend.preimage`` of every
  object, location and grasp, with collision checks), with either IK plugged
  in: how many are feasible, and the CPU time of computing them all.

Ratios compare two columns measured in this run; the machine may be shared
(the load average is printed).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
import types
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ltlmanip.motion import _backend, _preimage, build_backend  # noqa: E402
from ltlmanip.robot import (  # noqa: E402
    frames,
    frames_batch,
    jacobian,
    jacobians_batch,
    link_pose,
    load_robot_spec,
    solve_ik,
)
from ltlmanip.robot._ik import POS_TOL, ROT_TOL, rotation_error  # noqa: E402
from ltlmanip.scene import load_scene  # noqa: E402

PANDA_SCENE = ROOT / "scenes" / "serving.toml"


def baseline_modules(rev: str) -> tuple[types.ModuleType, types.ModuleType]:
    """The FK and IK modules of git revision ``rev``, importable without touching today's."""

    def load(name: str, path: str, replace: tuple[str, str] | None = None) -> types.ModuleType:
        src = subprocess.run(
            ["git", "show", f"{rev}:{path}"], cwd=ROOT, check=True, capture_output=True, text=True
        ).stdout
        if replace:
            src = src.replace(*replace)
        mod = types.ModuleType(name)
        mod.__file__ = f"<{rev}:{path}>"
        sys.modules[name] = mod
        exec(compile(src, mod.__file__, "exec"), mod.__dict__)
        return mod

    fk = load(
        "_baseline_fk",
        "ltlmanip/robot/_fk.py",
        ("model.fk_table", "_fk_table(model)"),  # a RobotModel property then, gone since
    )
    fk._fk_table = _fk_table
    ik = load(
        "_baseline_ik",
        "ltlmanip/robot/_ik.py",
        ("from ltlmanip.robot._fk import frames", "from _baseline_fk import frames"),
    )
    return fk, ik


_TABLES: dict[int, list] = {}


def _fk_table(model) -> list[tuple[int, float, float, bool]]:
    """The baseline's ``RobotModel.fk_table``: (qindex, multiplier, offset, prismatic) of
    frames 1.. as Python scalars."""
    table = _TABLES.get(id(model))
    if table is None:
        table = _TABLES[id(model)] = [
            (int(i), float(m), float(o), bool(p))
            for i, m, o, p in zip(
                model.qindex[1:],
                model.multiplier[1:],
                model.offset[1:],
                model.prismatic[1:],
                strict=True,
            )
        ]
    return table


def baseline_jacobian(fk, model):
    """The residual Jacobian of the baseline's ``solve_ik`` (verbatim), for the EE."""
    frame, T_fl = model.link_frame[model.ee_link]
    chain = []
    f = frame
    while f > 0:
        chain.append(f)
        f = int(model.parent[f])
    chain = np.asarray(chain, dtype=int)
    cols = np.asarray([model.qindex[k] for k in chain], dtype=int)
    mult = np.asarray([model.multiplier[k] for k in chain], dtype=float)
    prism = np.asarray([bool(model.prismatic[k]) for k in chain])
    axes = np.asarray([model.axis[k] for k in chain], dtype=float)
    W_ROT = 0.3

    def jac(q):
        F = fk.frames(model, q)
        T = F[frame] @ T_fl
        p, R = T[:3, 3], T[:3, :3]
        A = np.einsum("kij,kj->ki", F[chain, :3, :3], axes)
        lin = np.where(prism[:, None], A, np.cross(A, p - F[chain, :3, 3]))
        rot = np.cross(A[:, None, :], R.T[None, :, :]).transpose(0, 2, 1).reshape(-1, 9)
        rot[prism] = 0.0
        block = np.concatenate([lin, W_ROT * rot], axis=1) * mult[:, None]
        J = np.zeros((12, model.n_joints))
        np.add.at(J.T, cols, block)
        return J

    return jac


def per_second(fn, items) -> float:
    t = time.process_time()
    for x in items:
        fn(x)
    return len(items) / (time.process_time() - t)


def batch_rate(fn, Q, repeats: int = 3) -> float:
    best = np.inf
    for _ in range(repeats):
        t = time.process_time()
        fn(Q)
        best = min(best, time.process_time() - t)
    return len(Q) / best


def robot_key(r) -> tuple:
    return (r.urdf, r.base, r.joints, tuple(sorted(r.fixed_joints.items())))


def bundled_targets(models: dict) -> list[tuple[str, object, np.ndarray, tuple]]:
    """(scene name, model, target, reference) of every distinct pre-image target; ``models``
    (by :func:`robot_key`) is filled with the robots loaded."""
    out, seen = [], set()
    for path in sorted((ROOT / "scenes").glob("*.toml")):
        scene = load_scene(path)
        r = scene.robot
        if r is None:
            continue
        key = robot_key(r)
        if key not in models:
            models[key] = load_robot_spec(r)
        for obj in scene.objects:
            for g in obj.grasps:
                for loc in scene.locations:
                    T = loc.pose.matrix() @ g.pose.matrix()
                    T_pre = T.copy()
                    if g.retreat == "back":
                        T_pre[:3, 3] -= r.approach * T[:3, 2]
                        T_pre[2, 3] += _preimage.BACK_LIFT
                    else:
                        T_pre[2, 3] += r.approach
                    for X in (T, T_pre):
                        k = (key, r.start, tuple(np.round(X, 9).ravel()))
                        if k not in seen:
                            seen.add(k)
                            out.append((scene.name, models[key], X, r.start))
    return out


def ik_row(solver, targets, **kw) -> tuple[float, int]:
    """Median CPU ms per call and how many targets got a solution."""
    times, ok = [], 0
    for _, model, T, ref in targets:
        t = time.process_time()
        r = solver(model, T, reference=ref, **kw)
        times.append(time.process_time() - t)
        ok += r.config is not None
    return 1000 * statistics.median(times), ok


def preimages(solver) -> tuple[int, int, float]:
    """Feasible pre-images, pairs tried and CPU seconds over the bundled scenes, with ``solver``."""
    saved = _preimage.solve_ik, _backend.solve_ik
    _preimage.solve_ik = _backend.solve_ik = solver
    ok = n = 0
    cpu = 0.0
    try:
        for path in sorted((ROOT / "scenes").glob("*.toml")):
            scene = load_scene(path)
            if scene.robot is None:
                continue
            with build_backend(scene) as b:
                t = time.process_time()
                for obj in scene.objects:
                    for g in obj.grasps:
                        for loc in scene.locations:
                            n += 1
                            ok += b.preimage(obj.name, loc.name, g.name).config is not None
                cpu += time.process_time() - t
    finally:
        _preimage.solve_ik, _backend.solve_ik = saved
    return ok, n, cpu


def pinocchio_rows(spec, model, Q, targets) -> tuple[float, float, float, int] | None:
    """pinocchio driven from Python: FK/s, frame Jacobians/s, and its classic CLIK example
    (DLS on the SE(3) log, 1000 steps at most) from the start on ``targets``: median CPU ms
    and how many it solved (checked with our FK to our tolerances). None if not installed."""
    try:
        import pinocchio as pin
    except ImportError:
        return None
    pm = pin.buildModelFromUrdf(str(spec.urdf))
    data = pm.createData()
    fid = pm.getFrameId(spec.ee_link)
    extra = [spec.fixed_joints.get(pm.names[i], 0.0) for i in range(model.n_joints + 1, pm.njoints)]
    Qp = [np.r_[q, extra] for q in Q]

    def fk(q):
        pin.forwardKinematics(pm, data, q)
        pin.updateFramePlacement(pm, data, fid)

    def jac(q):
        pin.computeFrameJacobian(pm, data, q, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)

    fk_rate, jac_rate = per_second(fk, Qp), per_second(jac, Qp)
    n = model.n_joints
    lo, hi = np.r_[model.lower, extra], np.r_[model.upper, extra]

    def clik(T, q0) -> np.ndarray | None:
        goal = pin.SE3(T[:3, :3].copy(), T[:3, 3].copy())
        q = np.r_[q0, extra]
        for _ in range(1000):
            fk(q)
            iMd = data.oMf[fid].actInv(goal)
            err = pin.log(iMd).vector
            if np.linalg.norm(err[:3]) < POS_TOL and np.linalg.norm(err[3:]) < ROT_TOL:
                return q[:n]
            J = pin.computeFrameJacobian(pm, data, q, fid)
            J = -pin.Jlog6(iMd.inverse()) @ J
            J[:, n:] = 0.0
            v = -J.T @ np.linalg.solve(J @ J.T + 1e-12 * np.eye(6), err)
            q = np.clip(pin.integrate(pm, q, 0.1 * v), lo, hi)
        return None

    times, ok = [], 0
    for _, m, T, ref in targets:
        if m is not model:
            continue
        t = time.process_time()
        q = clik(T, np.asarray(ref, dtype=float))
        times.append(time.process_time() - t)
        if q is not None:
            A = link_pose(model, q)
            ok += bool(
                np.linalg.norm(A[:3, 3] - T[:3, 3]) <= 2 * POS_TOL
                and np.linalg.norm(rotation_error(T[:3, :3], A[:3, :3])) <= 2 * ROT_TOL
            )
    return fk_rate, jac_rate, 1000 * statistics.median(times), ok


def pin_version() -> str:
    import pinocchio as pin

    return pin.__version__


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default="5c2056c", help="git revision of the landed code")
    ap.add_argument("--configs", type=int, default=20000)
    ap.add_argument("--no-preimages", action="store_true", help="skip the pre-image rows")
    ap.add_argument("--pin-site", help="a directory pinocchio was pip-installed into (--target)")
    args = ap.parse_args()
    if args.pin_site:
        import site

        site.addsitedir(args.pin_site)

    old_fk, old_ik = baseline_modules(args.baseline)
    spec = load_scene(PANDA_SCENE).robot
    model = load_robot_spec(spec)
    rng = np.random.default_rng(0)
    Q = rng.uniform(model.lower, model.upper, (args.configs, model.n_joints))
    few = list(Q[:3000])
    # warm up (numba loads its cached kernels, or compiles them on a first run)
    frames(model, Q[0]), frames_batch(model, Q[:2]), jacobian(model, Q[0])
    jacobians_batch(model, Q[:2]), solve_ik(model, np.eye(4), reference=Q[0], seeds=1)
    old_jac = baseline_jacobian(old_fk, model)

    rows: list[tuple[str, str, str, str]] = []

    def row(name, new, old, unit, fmt="{:,.0f}"):
        ratio = f"{new / old:.1f}x" if unit.endswith("/s") else f"{old / new:.1f}x faster"
        rows.append((name, fmt.format(new) + f" {unit}", fmt.format(old) + f" {unit}", ratio))

    row(
        "FK, one configuration",
        per_second(lambda q: frames(model, q), few),
        per_second(lambda q: old_fk.frames(model, q), few),
        "/s",
    )
    row(
        f"FK, batch of {len(Q)}",
        batch_rate(lambda X: frames_batch(model, X), Q),
        batch_rate(lambda X: old_fk.frames_batch(model, X), Q),
        "/s",
    )
    row(
        "Jacobian, one configuration",
        per_second(lambda q: jacobian(model, q), few),
        per_second(old_jac, few),
        "/s",
    )
    row(
        f"Jacobian, batch of {len(Q)} (baseline: loop)",
        batch_rate(lambda X: jacobians_batch(model, X), Q),
        per_second(old_jac, few),
        "/s",
    )
    targets = bundled_targets({robot_key(spec): model})
    n = len(targets)
    for label, kw in (("seeds=1", {"seeds": 1}), ("seeds=16, enough=4", {"seeds": 16})):
        new_ms, new_ok = ik_row(solve_ik, targets, **kw)
        old_ms, old_ok = ik_row(old_ik.solve_ik, targets, **kw)
        row(f"IK {label}, median per call", new_ms, old_ms, "ms", "{:.3f}")
        rows.append((f"IK {label}, targets solved", f"{new_ok}/{n}", f"{old_ok}/{n}", ""))
    if not args.no_preimages:
        new_ok, pairs, new_cpu = preimages(solve_ik)
        old_ok, _, old_cpu = preimages(old_ik.solve_ik)
        row("pre-images of the bundled scenes, CPU", new_cpu, old_cpu, "s", "{:.2f}")
        rows.append(("pre-images feasible", f"{new_ok}/{pairs}", f"{old_ok}/{pairs}", ""))
    panda_targets = [t for t in targets if t[1] is model]
    ours_ms, ours_ok = ik_row(solve_ik, panda_targets, seeds=1)
    pin_rows = pinocchio_rows(spec, model, few, panda_targets)

    load = os.getloadavg()[0]
    print(
        f"kinematics on {PANDA_SCENE.name}'s Panda; ours vs the code of {args.baseline};"
        f" CPU time of this process (load average {load:.1f} on {os.cpu_count()} cores)\n"
    )
    w = [max(len(r[i]) for r in [("", "ours", args.baseline, "ratio"), *rows]) for i in range(4)]
    print(f"{'':<{w[0]}}  {'ours':>{w[1]}}  {args.baseline:>{w[2]}}  {'ratio':>{w[3]}}")
    for r in rows:
        print(f"{r[0]:<{w[0]}}  {r[1]:>{w[1]}}  {r[2]:>{w[2]}}  {r[3]:>{w[3]}}")
    if pin_rows is None:
        print("\npinocchio: not installed (pip install pin; or --pin-site DIR) - no comparison")
    else:
        fk_rate, jac_rate, pin_ms, pin_ok = pin_rows
        k = len(panda_targets)
        print(
            f"\npinocchio {pin_version()} from Python, one configuration at a time:"
            f" FK {fk_rate:,.0f}/s (ours {rows[0][1]}),"
            f" frame Jacobian {jac_rate:,.0f}/s (ours {rows[2][1]});"
            f"\n  its CLIK example from the start on the {k} Panda targets: median"
            f" {pin_ms:.3f} ms, {pin_ok}/{k} solved (ours, seeds=1: {ours_ms:.3f} ms,"
            f" {ours_ok}/{k}; {pin_ms / ours_ms:.1f}x)"
        )


if __name__ == "__main__":
    main()
