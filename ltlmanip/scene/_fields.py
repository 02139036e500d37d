"""Typed, key-path-aware reading of one TOML table, for the scene loader.

Every read names the file and the key path (``objects[2].grasp.rpy``) in its
error; :meth:`Table.done` rejects keys nobody read, with "did you mean".
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

from ltlmanip.errors import SceneError, did_you_mean, list_names
from ltlmanip.geometry import Pose, pose_from_matrix, quat_from_rpy

if TYPE_CHECKING:
    import numpy as np

_MISSING = object()

MAX_COORDINATE = 100.0
"""Largest |x|, |y| or |z| (m) of a position in a scene (a pose's ``xyz``, an area position):
a manipulation scene fits in a 200 m cube around the world origin."""

MAX_SIZE = 100.0
"""Largest edge length, radius or cylinder length (m) of an obstacle's or object's shape."""

MAX_MESH_SCALE = 1000.0
"""Largest factor of a mesh's ``scale`` (a mesh in kilometres is no manipulation scene's)."""


class Table:
    """A TOML table being read: ``file``, its key path, and the keys still unread."""

    def __init__(self, file: Path, key: str, data: object):
        if not isinstance(data, dict):
            raise SceneError(file, key, f"must be a table, got {_kind(data)}")
        self.file, self.key, self.data = file, key, data
        self._read: set[str] = set()

    def path(self, name: str) -> str:
        return f"{self.key}.{name}" if self.key else name

    def error(self, name: str, message: str) -> SceneError:
        return SceneError(self.file, self.path(name), message)

    def has(self, name: str) -> bool:
        return name in self.data

    def raw(self, name: str, default=_MISSING):
        self._read.add(name)
        if name not in self.data:
            if default is _MISSING:
                raise SceneError(self.file, self.key or "(top level)", f"missing key {name!r}")
            return default
        return self.data[name]

    def string(self, name: str, default=_MISSING) -> str:
        value = self.raw(name, default)
        if not isinstance(value, str) or not value:
            raise self.error(name, f"must be a non-empty string, got {_kind(value)}")
        return value

    def number(
        self,
        name: str,
        default=_MISSING,
        *,
        positive: bool = False,
        at_most: float | None = None,
        unit: str = "",
    ) -> float:
        """A finite number; ``positive``: > 0; ``at_most``: the largest allowed value."""
        value = self._finite(name, self.raw(name, default))
        if positive and value <= 0:
            raise self.error(name, f"must be > 0, got {value:g}")
        if at_most is not None and value > at_most:
            allowed = f"in (0, {at_most:g}]" if positive else f"at most {at_most:g}"
            raise self.error(name, f"must be {allowed}{unit}, got {value:g}")
        return value

    def vector(
        self, name: str, length: int | None, default=_MISSING, *, bound: float | None = None
    ) -> tuple[float, ...]:
        """A list of finite numbers (``length`` of them); ``bound``: each within +-bound m."""
        value = self.raw(name, default)
        if not isinstance(value, list) or (length is not None and len(value) != length):
            size = f"{length} numbers" if length is not None else "numbers"
            raise self.error(name, f"must be a list of {size}, got {_kind(value)}")
        numbers = tuple(self._finite(f"{name}[{i}]", v) for i, v in enumerate(value))
        for i, v in enumerate(numbers):
            if bound is not None and abs(v) > bound:
                raise self.error(f"{name}[{i}]", f"must be in [{-bound:g}, {bound:g}] m, got {v:g}")
        return numbers

    def _finite(self, name: str, value: object) -> float:
        """``value`` as a float, or a SceneError naming ``name`` if it is no finite number."""
        if isinstance(value, int | float) and not isinstance(value, bool):
            try:
                number = float(value)
            except OverflowError:  # an integer beyond any float
                number = math.inf
            if math.isfinite(number):
                return number
        raise self.error(name, f"must be a finite number, got {_kind(value)}")

    def strings(self, name: str, default=_MISSING) -> tuple[str, ...]:
        value = self.raw(name, default)
        if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
            raise self.error(name, f"must be a list of non-empty strings, got {_kind(value)}")
        return tuple(value)

    def table(self, name: str, default=_MISSING) -> Table:
        return Table(self.file, self.path(name), self.raw(name, default))

    def tables(self, name: str) -> list[Table]:
        value = self.raw(name, [])
        if not isinstance(value, list):
            raise self.error(name, f"must be an array of tables ([[{name}]]), got {_kind(value)}")
        return [Table(self.file, f"{self.path(name)}[{i}]", v) for i, v in enumerate(value)]

    def color(self, default: tuple[float, float, float]) -> tuple[float, float, float]:
        rgb = self.vector("color", 3, list(default))
        if not all(0.0 <= c <= 1.0 for c in rgb):
            raise self.error("color", f"RGB values must be in [0, 1], got {list(rgb)}")
        return rgb  # type: ignore[return-value]

    def pose(self, name: str, default=_MISSING) -> Pose:
        """``{xyz = [..], rpy = [..]}`` or ``{xyz = [..], quat = [w, x, y, z]}``."""
        if default is not _MISSING and name not in self.data:
            self._read.add(name)
            return default
        t = self.table(name)
        pose = t.own_pose()
        t.done()
        return pose

    def own_pose(self) -> Pose:
        """This table's ``xyz`` with ``rpy`` or ``quat``, or a 4x4 rigid ``matrix``.

        Leaves other keys unread (the caller reads them and calls :meth:`done`).
        """
        self._read.update(("xyz", "rpy", "quat", "matrix"))  # named in "allowed keys"
        if self.has("matrix"):
            for other in ("xyz", "rpy", "quat"):
                if self.has(other):
                    raise self.error(other, "give either matrix or xyz/rpy/quat, not both")
            return self.matrix("matrix")
        xyz = self.vector("xyz", 3, [0.0, 0.0, 0.0], bound=MAX_COORDINATE)
        if self.has("rpy") and self.has("quat"):
            raise self.error("quat", "give either rpy or quat, not both")
        if self.has("quat"):
            q = self.vector("quat", 4)
            norm = math.sqrt(sum(v * v for v in q))
            if norm < 1e-9:
                raise self.error(
                    "quat", "quaternion (w, x, y, z) must not be zero: it is no rotation"
                )
            quat = tuple(v / norm for v in q)
        else:
            quat = quat_from_rpy(*self.vector("rpy", 3, [0.0, 0.0, 0.0]))
        return Pose(xyz, quat)  # type: ignore[arg-type]

    def matrix(self, name: str) -> Pose:
        """A 4x4 homogeneous matrix (4 rows of 4 numbers) that must be a rigid transform."""
        rows = self.raw(name)
        shaped = (
            isinstance(rows, list)
            and len(rows) == 4
            and all(isinstance(r, list) and len(r) == 4 for r in rows)
        )
        if not shaped:
            raise self.error(name, f"must be 4 rows of 4 numbers (a 4x4 matrix), got {_kind(rows)}")
        import numpy as np  # here: most scenes give poses as xyz and rpy

        m = np.array(
            [
                [self._finite(f"{name}[{i}][{j}]", v) for j, v in enumerate(r)]
                for i, r in enumerate(rows)
            ]
        )
        for i in range(3):
            if abs(m[i, 3]) > MAX_COORDINATE:
                raise self.error(
                    f"{name}[{i}][3]",
                    f"must be in [{-MAX_COORDINATE:g}, {MAX_COORDINATE:g}] m, got {m[i, 3]:g}",
                )
        why = _not_rigid(m)
        if why:
            raise self.error(
                name,
                f"is not a rigid transform: {why}; allowed: a rotation (orthonormal, "
                "determinant +1) and a translation, last row [0, 0, 0, 1]",
            )
        return pose_from_matrix(m)

    def done(self) -> None:
        """Reject keys that were never read."""
        for name in self.data:
            if name not in self._read:
                allowed = sorted(self._read)
                raise SceneError(
                    self.file,
                    self.path(name),
                    f"unknown key{did_you_mean(name, allowed)}; allowed keys here: "
                    f"{list_names(allowed)}",
                )


def resolve_file(t: Table, name: str, check_files: bool) -> Path:
    """The file ``t[name]`` names, resolved against the scene file's folder; with
    ``check_files``, SceneError if it does not exist."""
    path = (t.file.parent / t.string(name)).resolve()
    if check_files and not path.is_file():
        raise t.error(name, f"file not found: {path}")
    return path


RIGID_TOLERANCE = 1e-6
"""Largest deviation of a matrix from a rigid transform that is accepted (rounding)."""


def _not_rigid(m: np.ndarray) -> str:
    """Why the 4x4 ``m`` is not a rigid transform, or "" if it is one."""
    import numpy as np

    if np.abs(m[3] - [0.0, 0.0, 0.0, 1.0]).max() > RIGID_TOLERANCE:
        return f"the last row is {m[3].tolist()}, not [0, 0, 0, 1]"
    R = m[:3, :3]
    off = float(np.abs(R.T @ R - np.eye(3)).max())
    if off > RIGID_TOLERANCE:
        return f"the rotation part is not orthonormal (R^T R differs from I by {off:.3g})"
    if np.linalg.det(R) < 0:
        return "the rotation part is a reflection (determinant -1)"
    return ""


def _kind(value: object) -> str:
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    return f"{type(value).__name__} {value!r}"
