"""A URDF's links, joints and collision geometry read with the standard library's XML parser.

Only what :mod:`ltlmanip.robot._urdf` needs, with yourdfpy's attribute names
and defaults (so either can feed the builder), and without importing
yourdfpy or trimesh: loading the bundled robots then costs no mesh library.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class Limit:
    lower: float | None
    """Lower position limit (rad or m), None when not given."""
    upper: float | None
    """Upper position limit (rad or m), None when not given."""
    velocity: float | None
    """Velocity limit (rad/s or m/s), None when not given."""


@dataclass(frozen=True)
class Mimic:
    joint: str
    """Name of the joint mimicked."""
    multiplier: float
    """Factor on the mimicked joint's value."""
    offset: float
    """Added to the product."""


@dataclass(frozen=True)
class Joint:
    name: str
    """Joint name."""
    type: str
    """URDF joint type (revolute, continuous, prismatic, fixed, ...)."""
    parent: str
    """Parent link name."""
    child: str
    """Child link name."""
    origin: np.ndarray | None
    """``T_parent_joint`` (4, 4), None when the URDF gives no ``<origin>``."""
    axis: np.ndarray
    """Joint axis in the joint frame (not normalised); (1, 0, 0) when not given."""
    limit: Limit | None
    """The ``<limit>`` element, None when absent."""
    mimic: Mimic | None
    """The ``<mimic>`` element, None when absent."""


@dataclass(frozen=True)
class Box:
    size: np.ndarray
    """Edge lengths (x, y, z), m."""


@dataclass(frozen=True)
class Cylinder:
    radius: float
    """m."""
    length: float
    """m, along the cylinder's z axis."""


@dataclass(frozen=True)
class Sphere:
    radius: float
    """m."""


@dataclass(frozen=True)
class Mesh:
    filename: str
    """The mesh URI as written in the URDF."""
    scale: float | np.ndarray | None
    """One factor or one per axis; None when not given."""


@dataclass(frozen=True)
class Geometry:
    box: Box | None = None
    """Set for a ``<box>``."""
    cylinder: Cylinder | None = None
    """Set for a ``<cylinder>``."""
    sphere: Sphere | None = None
    """Set for a ``<sphere>``."""
    mesh: Mesh | None = None
    """Set for a ``<mesh>``."""


@dataclass(frozen=True)
class Collision:
    origin: np.ndarray | None
    """``T_link_geometry`` (4, 4), None when not given."""
    geometry: Geometry
    """The one shape of the element."""


@dataclass(frozen=True)
class Link:
    name: str
    """Link name."""
    collisions: list[Collision] = field(default_factory=list)
    """Its ``<collision>`` elements, in file order."""


@dataclass(frozen=True)
class RobotName:
    name: str
    """The ``<robot name=...>``."""


@dataclass(frozen=True)
class UrdfTree:
    robot: RobotName
    """The robot element's name."""
    link_map: dict[str, Link]
    """Links by name, in file order."""
    joint_map: dict[str, Joint]
    """Joints by name, in file order."""


def parse_urdf(path: Path | str) -> UrdfTree:
    """Parse the URDF at ``path``; ValueError / ParseError / KeyError for a malformed file."""
    root = ET.parse(str(path)).getroot()
    if root.tag != "robot":
        raise ValueError(f"the root element is <{root.tag}>, not <robot>")
    links = {}
    for el in root.findall("link"):
        name = _required(el, "name", "link")
        links[name] = Link(name, [_collision(c) for c in el.findall("collision")])
    joints = {}
    for el in root.findall("joint"):
        joint = _joint(el)
        joints[joint.name] = joint
    return UrdfTree(RobotName(root.get("name", "")), links, joints)


def _required(el: ET.Element, key: str, what: str) -> str:
    value = el.get(key)
    if value is None:
        raise ValueError(f"a <{what}> has no {key!r} attribute")
    return value


def _floats(text: str) -> list[float]:
    return [float(v) for v in text.replace(",", " ").split()]


def _float(text: str | None) -> float | None:
    return None if text is None else float(text)


def _origin(el: ET.Element | None) -> np.ndarray | None:
    """``<origin xyz rpy>`` as a matrix; rpy are fixed-axis x, y, z rotations (Rz Ry Rx)."""
    if el is None:
        return None
    x, y, z = _floats(el.get("xyz", "0 0 0"))
    r, p, w = _floats(el.get("rpy", "0 0 0"))
    cr, sr, cp, sp, cw, sw = (
        math.cos(r),
        math.sin(r),
        math.cos(p),
        math.sin(p),
        math.cos(w),
        math.sin(w),
    )
    return np.array(
        [
            [cw * cp, cw * sp * sr - sw * cr, cw * sp * cr + sw * sr, x],
            [sw * cp, sw * sp * sr + cw * cr, sw * sp * cr - cw * sr, y],
            [-sp, cp * sr, cp * cr, z],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def _joint(el: ET.Element) -> Joint:
    name = _required(el, "name", "joint")
    parent, child = el.find("parent"), el.find("child")
    if parent is None or child is None:
        raise ValueError(f"joint {name!r} has no <parent> or <child>")
    axis_el = el.find("axis")
    axis = np.array(_floats(axis_el.get("xyz", "1 0 0")) if axis_el is not None else [1.0, 0, 0])
    lim = el.find("limit")
    limit = None
    if lim is not None:
        limit = Limit(
            _float(lim.get("lower")), _float(lim.get("upper")), _float(lim.get("velocity"))
        )
    mim = el.find("mimic")
    mimic = None
    if mim is not None:
        mimic = Mimic(
            _required(mim, "joint", "mimic"),
            float(mim.get("multiplier", 1.0)),
            float(mim.get("offset", 0.0)),
        )
    return Joint(
        name=name,
        type=el.get("type", ""),
        parent=_required(parent, "link", "parent"),
        child=_required(child, "link", "child"),
        origin=_origin(el.find("origin")),
        axis=axis,
        limit=limit,
        mimic=mimic,
    )


def _collision(el: ET.Element) -> Collision:
    geo = el.find("geometry")
    if geo is None or len(geo) == 0:
        raise ValueError("a <collision> has no geometry")
    g = geo[0]
    if g.tag == "box":
        shape = Geometry(box=Box(np.array(_floats(_required(g, "size", "box")))))
    elif g.tag == "cylinder":
        r, length = _required(g, "radius", "cylinder"), _required(g, "length", "cylinder")
        shape = Geometry(cylinder=Cylinder(float(r), float(length)))
    elif g.tag == "sphere":
        shape = Geometry(sphere=Sphere(float(_required(g, "radius", "sphere"))))
    elif g.tag == "mesh":
        s = _floats(g.get("scale", ""))
        scale = None if not s else (s[0] if len(s) == 1 else np.array(s))
        shape = Geometry(mesh=Mesh(_required(g, "filename", "mesh"), scale))
    else:
        raise ValueError(f"unknown geometry <{g.tag}>")
    return Collision(_origin(el.find("origin")), shape)
