"""The compiled sphere broad phase clears exactly the states the numpy one clears, and never
one FCL rejects: every bundled scene (nothing held, objects held, a grasp's allowed touch),
the mesh robot, a robot beside a parked one; margins 0 and 5 mm."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from _two_arm_scene import SIDEWAYS, tcp_config, two_arm_scene
from test_collision_fast import SCENES, near_contact, near_contact_from, worlds
from test_robot_urdf import mesh_robot_spec, write_mesh_robot

from ltlmanip.collision import CollisionWorld, checked_pairs
from ltlmanip.geometry import Pose
from ltlmanip.robot import frames_batch, load_robot_spec
from ltlmanip.scene import (
    Box,
    Cylinder,
    Grasp,
    Location,
    LocationGraph,
    Obstacle,
    Scene,
    SceneObject,
    Sphere,
    load_scene,
)
from ltlmanip.world import Parked, WorldState


def assert_kernel_matches(world: CollisionWorld, state, allow, Q: np.ndarray, margin: float):
    """Kernel and numpy masks and candidate pairs equal on ``Q``; every cleared state valid
    under FCL."""
    ref = world.checker(state, allow, margin=margin)
    fast = world.fast_checker(state, allow, margin=margin)
    slack = fast.slack(Q)
    cleared = slack >= 0.0
    assert np.all((slack >= 0.0) | (slack == -1.0))
    np.testing.assert_array_equal(cleared, fast.numpy_clears(Q))
    np.testing.assert_array_equal(cleared, fast.clears(Q))
    rows = fast.candidates(frames_batch(world.model, Q))
    mine, _ = fast.kernel_candidates(Q)
    for i, c in enumerate(mine):
        expect = [sorted(r.get(i, [])) for r in rows]
        assert [sorted(x) for x in c] == expect + [[]] * (4 - len(expect)), i
    for q in Q[cleared]:
        assert ref.first_invalid(q[None]) is None, f"kernel cleared {list(q)}: {ref.explain(q)}"
    assert fast.first_invalid(Q) == ref.first_invalid(Q)
    return int(cleared.sum())


def near_and_random(world, state, allow, rng, n: int) -> np.ndarray:
    m = world.model
    ref = world.checker(state, allow, margin=0.0)
    Q = near_contact(ref, m.lower, m.upper, rng, n)
    return np.vstack([Q.reshape(-1, m.n_joints), rng.uniform(m.lower, m.upper, (n, m.n_joints))])


@pytest.mark.parametrize("path", SCENES, ids=[p.stem for p in SCENES])
def test_kernel_clears_what_numpy_clears_in_bundled_scenes(path):
    scene = load_scene(path)
    if scene.robot is None:
        pytest.skip("task-only scene")
    model = load_robot_spec(scene.robot)
    world = CollisionWorld(scene, model, checked_pairs(model))
    rng = np.random.default_rng(abs(hash(path.stem)) % 2**32)
    cleared = 0
    for state, allow in worlds(scene):
        Q = near_and_random(world, state, allow, rng, 10)
        for margin in (0.0, 0.005):
            cleared += assert_kernel_matches(world, state, allow, Q, margin)
    assert cleared > 0


def mesh_scene(tmp_path):
    urdf, pkgs = write_mesh_robot(tmp_path)
    spec = mesh_robot_spec(urdf, pkgs)
    obstacles = (
        Obstacle("wall", Box((0.02, 0.02, 0.4)), Pose((0.2, 0.2, 0.2))),
        Obstacle("post", Cylinder(0.02, 0.3), Pose((-0.15, 0.1, 0.3), (0.9239, 0.3827, 0, 0))),
        Obstacle("ball", Sphere(0.03), Pose((0.0, -0.25, 0.35))),
    )
    locs = (Location("a", Pose((0.3, 0, 0.3)), frozenset()),)
    cube = SceneObject("cube", Box((0.04, 0.04, 0.04)), "a", (Grasp("top", Pose((0, 0, 0.03))),))
    return Scene(
        "mesh", "", None, spec, obstacles, locs, (cube,), LocationGraph(("I",), (("I", "a"),)), "I"
    )


def test_kernel_clears_what_numpy_clears_on_a_mesh_robot(tmp_path, monkeypatch):
    monkeypatch.setenv("LTLMANIP_CACHE_DIR", str(tmp_path / "cache"))
    scene = mesh_scene(tmp_path)
    model = load_robot_spec(scene.robot)
    world = CollisionWorld(scene, model, checked_pairs(model))
    rng = np.random.default_rng(7)
    cleared = 0
    for state, allow in worlds(scene):
        Q = near_and_random(world, state, allow, rng, 30)
        for margin in (0.0, 0.005):
            cleared += assert_kernel_matches(world, state, allow, Q, margin)
    assert cleared > 20


@pytest.mark.parametrize("case", ["beside", "holding a cup beside"])
def test_kernel_clears_what_numpy_clears_beside_a_parked_robot(case):
    scene = two_arm_scene()
    left, right = (load_robot_spec(s) for s in scene.robots)
    world = CollisionWorld(scene, right, checked_pairs(right), name="right", others={"left": left})
    q_left = tcp_config(left, (0.5, 0.2, 0.3), rotation=SIDEWAYS)
    mine = "cup_r" if case.startswith("holding") else None
    placed = tuple(sorted((o.name, o.initial) for o in scene.objects if o.name != mine))
    state = WorldState(placed, mine, None, (Parked("left", q_left),))
    blocked = np.array(tcp_config(right, (0.5, 0.15, 0.3)))  # into the left gripper
    rng = np.random.default_rng(23)
    ref = world.checker(state, margin=0.0)
    Q = near_contact_from(ref, blocked, right.lower, right.upper, rng, 30)
    for margin in (0.0, 0.005):
        assert_kernel_matches(world, state, None, Q, margin)


def test_a_margin_lowers_the_slack_by_at_most_itself():
    scene = load_scene(SCENES[0].parent / "shelf.toml")
    model = load_robot_spec(scene.robot)
    world = CollisionWorld(scene, model, checked_pairs(model))
    state = WorldState(tuple(sorted((o.name, o.initial) for o in scene.objects)), None)
    start = np.asarray(scene.robot.start)[None]
    s0 = world.fast_checker(state, margin=0.0).slack(start)[0]
    s5 = world.fast_checker(state, margin=0.005).slack(start)[0]
    assert s0 > 0.0
    assert s0 - 0.005 - 1e-12 <= s5 <= s0
    big = world.fast_checker(state, margin=0.3).slack(start)[0]
    assert big < s0  # a body within reach of the margin: cleared no more, or closer


@pytest.mark.slow
def test_kernel_compiles_for_the_run_when_numba_has_nowhere_to_cache_it(tmp_path):
    """A read-only install and an unwritable home: a warning, then the same slacks."""
    import shutil

    import ltlmanip

    site = tmp_path / "site"
    shutil.copytree(
        Path(ltlmanip.__file__).parent, site / "ltlmanip", ignore=shutil.ignore_patterns("*.py[co]")
    )
    for sub in ("robot", "collision"):
        shutil.rmtree(site / "ltlmanip" / sub / "__pycache__", ignore_errors=True)
        (site / "ltlmanip" / sub / "__pycache__").write_text("")  # numba cannot write here
    (tmp_path / "home").write_text("")  # nor under $HOME/.cache
    shelf = SCENES[0].parent / "shelf.toml"
    code = (
        "from ltlmanip.collision import CollisionWorld, checked_pairs\n"
        "from ltlmanip.robot import load_robot_spec\n"
        "from ltlmanip.scene import load_scene\n"
        "from ltlmanip.world import WorldState\n"
        f"s = load_scene({str(shelf)!r})\n"
        "m = load_robot_spec(s.robot)\n"
        "w = CollisionWorld(s, m, checked_pairs(m, use_cache=False))\n"
        "st = WorldState(tuple(sorted((o.name, o.initial) for o in s.objects)), None)\n"
        "print(w.fast_checker(st).slack([list(s.robot.start)]).tolist())\n"
    )
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "XDG_"))}
    env.update(PYTHONPATH=str(site), HOME=str(tmp_path / "home" / "nowhere"))
    proc = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=600
    )
    assert proc.returncode == 0, proc.stderr
    assert "NUMBA_CACHE_DIR" in proc.stderr
    scene = load_scene(shelf)
    model = load_robot_spec(scene.robot)
    world = CollisionWorld(scene, model, checked_pairs(model))
    state = WorldState(tuple(sorted((o.name, o.initial) for o in scene.objects)), None)
    here = world.fast_checker(state).slack([list(scene.robot.start)]).tolist()
    assert json.loads(proc.stdout) == here


SIGNATURES = """
import json, sys
import numba
from ltlmanip.cli._lifetime import ProcessOwner
from ltlmanip.cli.main import cli
code = cli.main(sys.argv[1:], standalone_mode=False, obj=ProcessOwner())
from ltlmanip.collision import _sphere_kernel
from ltlmanip.robot import _kernels
out = {}
for mod in (_kernels, _sphere_kernel):
    for name, f in vars(mod).items():
        if isinstance(f, numba.core.registry.CPUDispatcher):
            out[f"{mod.__name__}.{name}"] = [str(s) for s in f.signatures]
print(json.dumps({"code": code or 0, "signatures": out}))
"""
"""Runs ``ltlmanip`` (the arguments) in a process, then prints every kernel's signatures."""

ENTRY_POINTS = (
    "ltlmanip.robot._kernels.fk_into",
    "ltlmanip.robot._kernels.ik_solve",
    "ltlmanip.collision._sphere_kernel.batch_candidates",
    "ltlmanip.collision._sphere_kernel.walk_edge",
)
"""Kernels every plan with a pick and place calls from Python."""


def plan_signatures(tmp_path, env: dict[str, str]) -> dict[str, list[str]]:
    """Every kernel's compiled signatures after a serving plan (grasp, hold, place)."""
    import ltlmanip

    spec = tmp_path / "trash.ltl"
    spec.write_text("F can@trash\n")
    serving = SCENES[0].parent / "serving.toml"
    argv = ["plan", str(serving), str(spec), "-o", str(tmp_path / "p.json"), "-q"]
    env = dict(os.environ, PYTHONPATH=str(Path(ltlmanip.__file__).parents[1]), **env)
    proc = subprocess.run(
        [sys.executable, "-c", SIGNATURES, *argv],
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    got = json.loads(proc.stdout.splitlines()[-1])
    assert got["code"] == 0
    return got["signatures"]


@pytest.mark.slow
def test_a_plan_calls_each_kernel_with_one_argument_layout(tmp_path):
    """Every kernel a plan calls from Python is compiled (or loaded) for one signature: a
    second argument layout (a strided view, a read-only array, an int for a float) would
    compile the kernel and everything it calls a second time."""
    sigs = plan_signatures(tmp_path, {})
    for name in ENTRY_POINTS:
        assert len(sigs[name]) == 1, (name, sigs[name])
    assert all(len(s) <= 1 for s in sigs.values()), {k: s for k, s in sigs.items() if len(s) > 1}


@pytest.mark.slow
def test_a_cold_plan_compiles_each_kernel_once(tmp_path):
    """With an empty cache every kernel a plan needs is compiled for one signature, the
    ones only kernels call included (a literal argument, e.g. ``True`` or ``0``, would
    compile a second one), and the kernels only tests and benchmarks call are not."""
    sigs = plan_signatures(tmp_path, {"NUMBA_CACHE_DIR": str(tmp_path / "numba")})
    compiled = {k for k, s in sigs.items() if s}
    assert {k for k, s in sigs.items() if len(s) > 1} == set()
    inner = ("_candidates_at", "_slack_at", "_pair_lows", "_spheres_to_body", "_unpack")
    assert {f"ltlmanip.collision._sphere_kernel.{k}" for k in inner} <= compiled
    assert set(ENTRY_POINTS) <= compiled
    assert "ltlmanip.collision._sphere_kernel.batch_slack" not in compiled
