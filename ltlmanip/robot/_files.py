"""The files loading a URDF opens: the URDF and its collision meshes, by the loader's resolver.

A batch client ships these to cluster workers that cannot see its disk
(``docs/batch.md``). Files that cannot be found are left out: the run that
needs them fails on the worker with the loader's own error.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ltlmanip.errors import RobotError
from ltlmanip.robot._urdf import _Builder

_OBJ_TEXTURE_KEYS = ("map_ka", "map_kd", "map_ks", "map_d", "map_bump", "bump", "norm")


def urdf_files(urdf: Path | str, package_dirs: Sequence[Path | str] = ()) -> tuple[Path, ...]:
    """The URDF and every collision mesh :func:`load_robot` would read (with their side files)."""
    import yourdfpy

    path = Path(urdf).resolve()
    if not path.is_file():
        return ()
    try:
        robot = yourdfpy.URDF.load(
            str(path), build_scene_graph=False, load_meshes=False, load_collision_meshes=False
        )
    except Exception:  # the run reports the parse error itself
        return (path,)
    builder = _Builder(robot, path, [], {}, [Path(p) for p in package_dirs])
    found = [path]
    for link in robot.link_map.values():
        for col in link.collisions:
            if col.geometry.mesh is None:
                continue
            try:
                found.extend(mesh_files(builder.resolve(link.name, col.geometry.mesh.filename)))
            except RobotError:
                continue
    return tuple(dict.fromkeys(found))


def mesh_files(path: Path | str) -> tuple[Path, ...]:
    """A mesh file and the files trimesh opens beside it (an OBJ's material libraries, textures)."""
    path = Path(path).resolve()
    found = [path]
    if path.suffix.lower() == ".obj":
        for mtl in _references(path, ("mtllib",)):
            found.append(mtl)
            found.extend(_references(mtl, _OBJ_TEXTURE_KEYS))
    return tuple(p for p in dict.fromkeys(found) if p.is_file())


def _references(path: Path, keys: tuple[str, ...]) -> list[Path]:
    """Files named after one of ``keys`` at the start of a line of a text file."""
    try:
        text = path.read_text(errors="replace")
    except OSError:
        return []
    out = []
    for line in text.splitlines():
        key, _, rest = line.strip().partition(" ")
        if key.lower() in keys and rest.strip():
            out.append((path.parent / rest.strip().split()[-1]).resolve())
    return out
