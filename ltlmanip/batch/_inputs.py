"""The files a run opens, read once on the client and laid out again on a worker without them.

:class:`InputReader` finds every file a run loads (its scene, its spec, the
scene's URDF and mesh geometries, the URDF's collision meshes through the
robot loader's own ``package://`` resolver, an OBJ's material files), reads
each distinct file once and keys its bytes by SHA-256. A run's
:class:`RunInputs` names its files relative to their deepest common folder;
:func:`lay_out` writes them under a scratch folder in that same relative
layout, so relative references between the files (``urdf = "robots/x.urdf"``,
``package_dirs``) resolve there as they did on the client.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from ltlmanip.batch._manifest import RunSpec
from ltlmanip.errors import InputError, LtlManipError


@dataclass(frozen=True)
class RunInputs:
    """Where a run's files sit relative to each other, and what each holds."""

    files: tuple[tuple[str, str], ...]
    """(path relative to the common folder, in ``/`` form; SHA-256 hex of its bytes), sorted."""
    scene: str
    """The scene's entry in ``files``."""
    spec: str
    """The spec's entry in ``files``."""
    root: str
    """The common folder on the client; the worker writes it for its scratch folder in the
    row's messages, so they name the user's files."""

    def to_dict(self) -> dict:
        return {
            "files": [list(f) for f in self.files],
            "scene": self.scene,
            "spec": self.spec,
            "root": self.root,
        }

    @classmethod
    def from_dict(cls, doc: dict) -> RunInputs:
        return cls(tuple((a, b) for a, b in doc["files"]), doc["scene"], doc["spec"], doc["root"])

    @property
    def digest(self) -> str:
        """16 hex digits naming these exact contents (a changed file changes it)."""
        text = "\n".join(f"{rel} {sha}" for rel, sha in self.files)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


class InputReader:
    """Reads run inputs, each distinct file once; ``blobs`` maps SHA-256 to bytes."""

    def __init__(self) -> None:
        self.blobs: dict[str, bytes] = {}
        self._sha: dict[Path, str] = {}
        self._scene_files: dict[Path, tuple[Path, ...]] = {}

    def inputs(self, spec: RunSpec) -> RunInputs:
        """The run's files (read now, if not read before) in their relative layout."""
        scene, ltl = Path(spec.scene_path).resolve(), Path(spec.spec_path).resolve()
        paths = list(dict.fromkeys([scene, ltl, *self._scene_deps(scene)]))
        root = Path(os.path.commonpath([p.parent for p in paths]))
        files = tuple(sorted((p.relative_to(root).as_posix(), self._read(p)) for p in paths))
        rel_scene, rel_spec = scene.relative_to(root).as_posix(), ltl.relative_to(root).as_posix()
        return RunInputs(files, rel_scene, rel_spec, str(root))

    def _read(self, path: Path) -> str:
        if path not in self._sha:
            try:
                data = path.read_bytes()
            except OSError as err:
                raise InputError(f"{path}: cannot read a batch input: {err.strerror}") from None
            sha = hashlib.sha256(data).hexdigest()
            self.blobs.setdefault(sha, data)
            self._sha[path] = sha
        return self._sha[path]

    def _scene_deps(self, scene: Path) -> tuple[Path, ...]:
        if scene not in self._scene_files:
            self._scene_files[scene] = scene_dependencies(scene)
        return self._scene_files[scene]


def scene_dependencies(scene_path: Path) -> tuple[Path, ...]:
    """Files besides the scene that loading and planning it open (those that exist)."""
    from ltlmanip.robot import mesh_files, urdf_files
    from ltlmanip.scene import Mesh, load_scene

    try:
        scene = load_scene(scene_path, check_files=False)
    except LtlManipError:  # the run reports the scene's error itself
        return ()
    found: list[Path] = []
    if scene.robot is not None:
        found.extend(urdf_files(scene.robot.urdf, scene.robot.package_dirs))
    geometries = [o.geometry for o in scene.obstacles] + [o.geometry for o in scene.objects]
    for geometry in geometries:
        if isinstance(geometry, Mesh):
            found.extend(mesh_files(geometry.path))
    return tuple(dict.fromkeys(p.resolve() for p in found))


def lay_out(inputs: RunInputs, blobs: Mapping[str, bytes], folder: Path) -> tuple[Path, Path]:
    """Write the run's files under ``folder``; returns the scene and spec paths there."""
    for rel, sha in inputs.files:
        target = folder / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(blobs[sha])
    return folder / inputs.scene, folder / inputs.spec
