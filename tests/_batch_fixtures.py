"""Tiny task-only scenes, specs and manifests written into a temporary folder for batch tests."""

from __future__ import annotations

from pathlib import Path


def write_scene(folder: Path, name: str, n_objects: int, n_locations: int) -> Path:
    """A geometry-free serving-like scene: objects on the first locations, labels on the last."""
    lines = [f'name = "{name}"', ""]
    for i in range(n_locations):
        labels = {n_locations - 1: '["cus1"]', n_locations - 2: '["trash"]'}.get(i, "[]")
        lines += [
            "[[locations]]",
            f'name = "L{i}"',
            f"pose = {{ xyz = [{0.1 * i:.1f}, 0.5, 0.0] }}",
            f"labels = {labels}",
            "",
        ]
    for j in range(n_objects):
        lines += [
            "[[objects]]",
            f'name = "o{j}"',
            f'initial = "L{j}"',
            'geometry = { type = "box", size = [0.05, 0.05, 0.1] }',
            "",
        ]
    path = folder / f"{name}.toml"
    path.write_text("\n".join(lines))
    return path


def write_spec(folder: Path, name: str, formula: str) -> Path:
    path = folder / f"{name}.ltl"
    path.write_text(f"# {name}\n{formula}\n")
    return path


def write_manifest(folder: Path, body: str, name: str = "m.toml") -> Path:
    path = folder / name
    path.write_text(body)
    return path


def small_problem(folder: Path) -> tuple[Path, Path]:
    """A 2-object, 4-location scene and a two-step spec: fast task-only runs."""
    scene = write_scene(folder, "small", 2, 4)
    spec = write_spec(folder, "serve", "F (o0@cus1 & F o1@trash)")
    return scene, spec


SMALL_MANIFEST = """
[batch]
output = "res.jsonl"
task_only = true
time_limit = 60

[[sweep]]
name = "small"
scenes = "small.toml"
specs = {specs}
abstractions = ["manip", "naive"]
searches = "astar"
runs = {runs}
"""


def small_manifest(folder: Path, runs: int = 2, specs: str = '"serve.ltl"') -> Path:
    """The small problem and a manifest of it: both abstractions x ``runs`` seeds, res.jsonl."""
    small_problem(folder)
    return write_manifest(folder, SMALL_MANIFEST.format(runs=runs, specs=specs))


def result_row(run_id: str, seed: int, **fields) -> dict:
    """A finished run's row in one group of a sweep (``fields`` add to or override it)."""
    return {
        "run_id": run_id,
        "sweep": "s",
        "scene": "a.toml",
        "spec": "b.ltl",
        "abstraction": "manip",
        "search": "dijkstra",
        "planner": None,
        "task_only": True,
        "seed": seed,
        "status": "task_only",
        **fields,
    }


MESH_SCENE = """name = "meshbot"

[robot]
urdf = "../robots/pkgs/meshbot/meshbot.urdf"
package_dirs = ["../robots/pkgs"]
ee_link = "tip"
joints = ["j1", "j2"]
acceleration_limits = [5.0, 5.0]
start = [0.0, 0.0]

[planner]
planner = "RRTConnect"
query_time = 0.5

[[obstacles]]
name = "post"
geometry = { type = "mesh", path = "meshes/post.stl" }
pose = { xyz = [0.2, 0.2, 0.2] }

[[locations]]
name = "a"
pose = { xyz = [0.0, -0.3, 0.3] }

[[locations]]
name = "b"
pose = { xyz = [0.0, 0.3, 0.3] }
labels = ["goal"]

[[objects]]
name = "o0"
initial = "a"
geometry = { type = "box", size = [0.03, 0.03, 0.03] }
"""


def mesh_problem(folder: Path) -> tuple[Path, Path]:
    """A scene with a mesh obstacle and a mesh URDF found through package://, in sibling folders.

    ``scenes/meshbot.toml`` names ``../robots/pkgs/meshbot/meshbot.urdf``, whose
    meshes are a ``package://`` URI and a path relative to the URDF.
    """
    import trimesh
    from test_robot_urdf import write_mesh_robot

    write_mesh_robot(folder / "robots")
    scenes = folder / "scenes"
    (scenes / "meshes").mkdir(parents=True)
    trimesh.creation.box((0.02, 0.02, 0.4)).export(scenes / "meshes" / "post.stl")
    scene = scenes / "meshbot.toml"
    scene.write_text(MESH_SCENE)
    spec = write_spec(folder, "carry", "F o0@goal")
    return scene, spec
