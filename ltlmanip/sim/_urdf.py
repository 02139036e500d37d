"""The robot's URDF made ready for MuJoCo's URDF compiler.

MuJoCo resolves neither ``package://`` URIs nor meshes relative to a URDF read
from a string, strips mesh paths by default and fuses static bodies (the
end-effector link would disappear). :func:`prepare_urdf` rewrites the URDF
text so that none of this happens: visuals dropped (only collision geometry
is simulated), every mesh an absolute path, compiler options fixed.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import NamedTuple

from ltlmanip.errors import RobotError
from ltlmanip.robot import resolve_mesh
from ltlmanip.scene import RobotSpec

NATIVE_MESHES = (".stl", ".obj", ".msh")
"""Mesh formats MuJoCo decodes itself; others are converted by :mod:`ltlmanip.robot`."""

COMPILER = {
    "strippath": "false",
    "fusestatic": "false",
    "discardvisual": "true",
    "balanceinertia": "true",
    "boundmass": "0.001",
    "boundinertia": "1e-6",
}
"""MuJoCo compiler options for the robot (``boundmass``: URDF links without an inertial)."""


class PreparedUrdf(NamedTuple):
    text: str
    """URDF for ``MjSpec.from_string``."""
    mimic: dict[str, tuple[str, float, float]]
    """Mimic joints: joint -> (source joint, multiplier, offset), read from the URDF (MuJoCo
    versions differ in whether they turn them into equalities)."""


def prepare_urdf(robot: RobotSpec) -> PreparedUrdf:
    """``robot``'s URDF ready for MuJoCo; :class:`RobotError` if unusable."""
    path = Path(robot.urdf)
    try:
        root = ET.fromstring(path.read_text())
    except FileNotFoundError:
        raise RobotError(f"{path}: URDF file not found") from None
    except (OSError, ET.ParseError) as err:
        raise RobotError(f"{path}: cannot parse URDF: {err}") from None
    for link in root.iter("link"):
        for visual in link.findall("visual"):
            link.remove(visual)
        for i, col in enumerate(link.findall("collision")):
            col.set("name", col.get("name") or f"{link.get('name')}:{i}")
        for mesh in link.iter("mesh"):
            uri = mesh.get("filename", "")
            found = resolve_mesh(
                uri, urdf=path, link=link.get("name", ""), package_dirs=robot.package_dirs
            )
            mesh.set("filename", str(found.resolve()))
    ext = root.find("mujoco")
    if ext is None:
        ext = ET.SubElement(root, "mujoco")
    compiler = ext.find("compiler")
    if compiler is None:
        compiler = ET.SubElement(ext, "compiler")
    for key, value in COMPILER.items():
        compiler.set(key, value)
    mimic = {}
    for joint in root.iter("joint"):
        m = joint.find("mimic")
        if m is not None and joint.get("name"):
            scale, offset = float(m.get("multiplier", 1.0)), float(m.get("offset", 0.0))
            mimic[joint.get("name", "")] = (m.get("joint", ""), scale, offset)
    return PreparedUrdf(ET.tostring(root, encoding="unicode"), mimic)
