"""Where a URDF's mesh ``filename`` points: the one resolver for planning and the viewer.

A URDF that the viewer can display is one the planner can load, and a mesh
neither can find fails both with the same message.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ltlmanip.errors import RobotError


def resolve_mesh(
    uri: str, *, urdf: Path, link: str, package_dirs: Sequence[Path | str] = ()
) -> Path:
    """The mesh file a URDF ``filename`` names.

    ``package://PKG/REST`` is looked up as ``DIR/PKG/REST`` for each of
    ``package_dirs`` and the URDF's own directory, and as ``DIR/REST`` when
    DIR itself is named PKG; ``file://PATH`` and plain paths are taken
    relative to the URDF. Raises :class:`RobotError` naming the URDF, the link
    and every place tried.
    """
    urdf = Path(urdf)
    if uri.startswith("package://"):
        pkg, _, rest = uri[len("package://") :].partition("/")
        tried = []
        for d in [*(Path(p) for p in package_dirs), urdf.parent]:
            for cand in (d / pkg / rest, d / rest if d.name == pkg else None):
                if cand is not None:
                    tried.append(str(cand))
                    if cand.is_file():
                        return cand
        raise RobotError(
            f"{urdf}: link {link!r}: mesh {uri!r} not found; looked in: "
            f"{', '.join(tried)}; name package directories with robot.package_dirs"
        )
    p = Path(uri[len("file://") :] if uri.startswith("file://") else uri)
    p = p if p.is_absolute() else urdf.parent / p
    if not p.is_file():
        raise RobotError(f"{urdf}: link {link!r}: mesh file {p} not found")
    return p
