"""URDF -> :class:`RobotModel`: parsed by :mod:`ltlmanip.robot._urdf_xml`; trimesh reads meshes."""

from __future__ import annotations

import hashlib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ltlmanip.errors import RobotError, UnknownRobotPartError, not_utf8
from ltlmanip.robot._mesh_uri import resolve_mesh
from ltlmanip.robot._model import LinkShape, RobotModel
from ltlmanip.robot._urdf_xml import parse_urdf

if TYPE_CHECKING:
    from ltlmanip.scene import RobotSpec

MOVABLE = ("revolute", "continuous", "prismatic")


def load_robot(
    urdf: Path | str,
    *,
    ee_link: str,
    joints: Sequence[str],
    T_world_base: np.ndarray | None = None,
    package_dirs: Sequence[Path | str] = (),
    fixed_joints: Mapping[str, float] | None = None,
) -> RobotModel:
    """Load a URDF into plain arrays over the planning ``joints``.

    Raises :class:`RobotError` for a missing or malformed file, an unknown
    end-effector link or joint, a non-movable planning joint, or a mesh that
    cannot be found.
    """
    path = Path(urdf)
    text = _urdf_text(path)
    try:
        robot = parse_urdf(path)
    except Exception as err:  # the XML parser and float() raise many kinds
        raise RobotError(f"{path}: cannot parse URDF: {err}") from err
    links = robot.link_map
    if ee_link not in links:
        raise UnknownRobotPartError("link", ee_link, links, where=f"{path}: ee_link")
    movable = [n for n, j in robot.joint_map.items() if j.type in MOVABLE]
    for name in joints:
        if name not in robot.joint_map:
            raise UnknownRobotPartError("joint", name, movable, where=f"{path}: robot.joints")
        if robot.joint_map[name].type not in MOVABLE:
            kind = robot.joint_map[name].type
            raise RobotError(
                f"{path}: robot.joints: joint {name!r} is {kind}, not movable;"
                f" movable joints: {', '.join(movable)}"
            )
        if robot.joint_map[name].mimic is not None:
            raise RobotError(f"{path}: robot.joints: joint {name!r} mimics another joint")
    if len(set(joints)) != len(joints):
        raise RobotError(f"{path}: robot.joints: a joint is listed twice: {list(joints)}")
    fixed = dict(fixed_joints or {})
    for name in fixed:
        if name not in movable or name in joints:
            raise UnknownRobotPartError(
                "fixed joint", name, set(movable) - set(joints), where=f"{path}: robot.fixed_joints"
            )
    builder = _Builder(robot, path, list(joints), fixed, [Path(p) for p in package_dirs])
    return builder.build(text, ee_link, np.eye(4) if T_world_base is None else T_world_base)


def load_robot_spec(spec: RobotSpec) -> RobotModel:
    """:func:`load_robot` for a scene's ``[robot]``: its URDF, end effector, planning joints,
    base pose, package dirs and fixed joints."""
    return load_robot(
        spec.urdf,
        ee_link=spec.ee_link,
        joints=spec.joints,
        T_world_base=spec.base.matrix(),
        package_dirs=spec.package_dirs,
        fixed_joints=spec.fixed_joints,
    )


@dataclass(frozen=True)
class UrdfOutline:
    """A first guess at a URDF's arm, for writing a scene around it (``new-scene``)."""

    joints: tuple[str, ...]
    """Movable, non-mimic joints from the root to :attr:`ee_link`, root first."""
    ee_link: str
    """A leaf link named like a tool frame (tcp, tool, ee_link, ...), else the leaf with the
    most joints above it (the tip of the longest chain)."""
    start: tuple[float, ...]
    """The middle of each joint's range (0 for a continuous joint), rad or m: a neutral pose
    for most arms, where 0 is often folded into itself."""


def urdf_outline(urdf: Path | str) -> UrdfOutline:
    """Guess the planning joints, gripper link and a start of the URDF at ``urdf``."""
    path = Path(urdf)
    _urdf_text(path)
    try:
        robot = parse_urdf(path)
    except Exception as err:  # the XML parser and float() raise many kinds
        raise RobotError(f"{path}: cannot parse URDF: {err}") from err
    above = {j.child: j for j in robot.joint_map.values()}
    leaves = [n for n in robot.link_map if all(j.parent != n for j in robot.joint_map.values())]

    def chain(link: str) -> list:
        out = []
        while link in above:
            out.append(above[link])
            link = above[link].parent
        return out[::-1]

    def toolish(name: str) -> bool:
        return any(k in name.lower() for k in ("tcp", "tool", "ee_link", "end_effector", "grasp"))

    tip = max(leaves, key=lambda n: (toolish(n), len(chain(n)), n), default=None)
    joints = [j for j in chain(tip) if j.type in MOVABLE and j.mimic is None] if tip else []
    if tip is None or not joints:
        raise RobotError(f"{path}: no movable joint to plan with")
    start = tuple(round((lo + hi) / 2, 4) for lo, hi, _ in map(_limits, joints))
    return UrdfOutline(tuple(j.name for j in joints), tip, start)


def _urdf_text(path: Path) -> str:
    """The URDF at ``path`` as text; RobotError if it is missing, unreadable or not UTF-8."""
    if not path.is_file():
        raise RobotError(f"{path}: URDF file not found")
    try:
        return path.read_text(encoding="utf-8")
    except OSError as err:
        raise RobotError(f"{path}: cannot read URDF: {err.strerror or err}") from None
    except UnicodeDecodeError as err:
        raise RobotError(
            f"{path}: not a URDF: {not_utf8(err)}; a URDF is an XML file in UTF-8"
        ) from None


def _limits(joint) -> tuple[float, float, float]:
    lim = joint.limit
    vel = float(lim.velocity) if lim is not None and lim.velocity else 1.0
    if joint.type == "continuous" or lim is None or lim.lower is None or lim.upper is None:
        return -math.pi, math.pi, vel
    return float(lim.lower), float(lim.upper), vel


def _skew(a: np.ndarray) -> np.ndarray:
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


class _Builder:
    def __init__(self, robot, path: Path, joints: list[str], fixed: dict, package_dirs: list[Path]):
        self.robot, self.path, self.joints = robot, path, joints
        self.fixed, self.package_dirs = fixed, package_dirs
        self.mesh_bytes = hashlib.sha256()

    def joint_value(self, joint) -> tuple[int, float, float]:
        """(planning index or -1, multiplier, offset) of a movable joint's value."""
        if joint.name in self.joints:
            return self.joints.index(joint.name), 1.0, 0.0
        if joint.mimic is not None:
            src = self.robot.joint_map[joint.mimic.joint]
            idx, m, o = self.joint_value(src)
            mm = float(joint.mimic.multiplier if joint.mimic.multiplier is not None else 1.0)
            oo = float(joint.mimic.offset or 0.0)
            return idx, mm * m, mm * o + oo
        lo, hi, _ = _limits(joint)
        value = self.fixed.get(joint.name, 0.0 if lo <= 0.0 <= hi else lo)
        return -1, 0.0, float(value)

    def axis(self, joint) -> np.ndarray:
        """Unit axis of a movable joint; fixed joints' axes (often ``0 0 0``) are unused."""
        if joint.type not in MOVABLE:
            return np.zeros(3)
        axis = np.asarray(joint.axis if joint.axis is not None else (1, 0, 0), dtype=float)
        norm = float(np.linalg.norm(axis))
        if not norm > 1e-12:
            raise RobotError(
                f"{self.path}: joint {joint.name!r} ({joint.type}): axis is {axis.tolist()}; "
                "a movable joint needs a non-zero axis"
            )
        return axis / norm

    def build(self, text: str, ee_link: str, T_world_base: np.ndarray) -> RobotModel:
        robot = self.robot
        children: dict[str, list] = {}
        for j in robot.joint_map.values():
            children.setdefault(j.parent, []).append(j)
        child_links = {j.child for j in robot.joint_map.values()}
        roots = [name for name in robot.link_map if name not in child_links]
        if len(roots) != 1:
            raise RobotError(f"{self.path}: expected one root link, found {roots}")
        root = roots[0]
        link_frame = {root: (0, np.eye(4))}
        parent_link: dict[str, str | None] = {root: None}
        parent, qindex, mult, off, pris, A = (
            [-1],
            [-1],
            [0.0],
            [0.0],
            [False],
            [np.zeros((3, 4, 4))],
        )
        axes = [np.zeros(3)]
        queue = [root]
        while queue:
            plink = queue.pop(0)
            pframe, T_fp = link_frame[plink]
            for j in children.get(plink, []):
                origin = np.eye(4) if j.origin is None else np.asarray(j.origin, dtype=float)
                A0 = T_fp @ origin
                parent_link[j.child] = plink
                queue.append(j.child)
                idx, m, o = self.joint_value(j) if j.type in MOVABLE else (-1, 0.0, 0.0)
                axis = self.axis(j)
                if idx < 0:
                    link_frame[j.child] = (pframe, A0 @ _motion(j.type, axis, o))
                    continue
                K = np.zeros((4, 4))
                K2 = np.zeros((4, 4))
                if j.type == "prismatic":
                    K[:3, 3] = axis
                else:
                    K[:3, :3] = _skew(axis)
                    K2[:3, :3] = K[:3, :3] @ K[:3, :3]
                parent.append(pframe)
                qindex.append(idx)
                mult.append(m)
                off.append(o)
                pris.append(j.type == "prismatic")
                axes.append(axis)
                A.append(np.stack([A0, A0 @ K, A0 @ K2]))
                link_frame[j.child] = (len(parent) - 1, np.eye(4))
        shapes = tuple(s for name in link_frame for s in self.link_shapes(name, link_frame[name]))
        lims = [_limits(robot.joint_map[n]) for n in self.joints]
        sha = hashlib.sha256(text.encode())
        sha.update(repr((self.joints, sorted(self.fixed.items()))).encode())
        sha.update(self.mesh_bytes.digest())
        return RobotModel(
            name=robot.robot.name,
            urdf_sha=sha.hexdigest(),
            joint_names=tuple(self.joints),
            lower=np.array([lo for lo, _, _ in lims]),
            upper=np.array([hi for _, hi, _ in lims]),
            velocity=np.array([v for _, _, v in lims]),
            revolute=np.array([robot.joint_map[n].type != "prismatic" for n in self.joints]),
            T_world_base=np.asarray(T_world_base, dtype=float),
            parent=np.array(parent),
            qindex=np.array(qindex),
            multiplier=np.array(mult),
            offset=np.array(off),
            prismatic=np.array(pris),
            A=np.array(A),
            axis=np.array(axes),
            link_frame=link_frame,
            shapes=shapes,
            ee_link=ee_link,
            parent_link=parent_link,
        )

    def link_shapes(self, name: str, frame_info) -> list[LinkShape]:
        frame, T_fl = frame_info
        out = []
        for col in self.robot.link_map[name].collisions:
            origin = np.eye(4) if col.origin is None else np.asarray(col.origin, dtype=float)
            g = col.geometry
            T = T_fl @ origin
            if g.box is not None:
                size = tuple(float(v) for v in g.box.size)
                radius = 0.5 * float(np.linalg.norm(size))
                out.append(_shape(name, "box", size, frame, T, radius))
            elif g.cylinder is not None:
                r, length = float(g.cylinder.radius), float(g.cylinder.length)
                radius = math.hypot(r, length / 2)
                out.append(_shape(name, "cylinder", (r, length), frame, T, radius))
            elif g.sphere is not None:
                r = float(g.sphere.radius)
                out.append(_shape(name, "sphere", (r,), frame, T, r))
            elif g.mesh is not None:
                verts, faces = self.load_mesh(name, g.mesh)
                radius = float(np.linalg.norm(verts, axis=1).max())
                out.append(_shape(name, "mesh", (), frame, T, radius, verts, faces))
        return out

    def resolve(self, link: str, uri: str) -> Path:
        return resolve_mesh(uri, urdf=self.path, link=link, package_dirs=self.package_dirs)

    def load_mesh(self, link: str, mesh) -> tuple[np.ndarray, np.ndarray]:
        p = self.resolve(link, mesh.filename)
        self.mesh_bytes.update(p.read_bytes())
        scale = (1.0, 1.0, 1.0) if mesh.scale is None else tuple(np.broadcast_to(mesh.scale, 3))
        try:
            return read_mesh(p, scale)
        except RobotError as err:
            raise RobotError(f"{self.path}: link {link!r}: {err}") from err


def read_mesh(path: Path, scale=(1.0, 1.0, 1.0)) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (n, 3) and triangles (m, 3) of any mesh file trimesh reads, scaled."""
    import trimesh

    try:
        tm = trimesh.load(str(path), force="mesh")
    except Exception as err:
        raise RobotError(f"cannot read mesh {path}: {err}") from err
    if not isinstance(tm, trimesh.Trimesh) or len(tm.faces) == 0:
        raise RobotError(f"mesh {path} has no triangles")
    verts = np.asarray(tm.vertices, dtype=float) * np.asarray(scale, dtype=float)
    return verts, np.asarray(tm.faces, dtype=np.int64)


def _motion(kind: str, axis: np.ndarray, value: float) -> np.ndarray:
    T = np.eye(4)
    if kind == "prismatic":
        T[:3, 3] = axis * value
    elif kind in ("revolute", "continuous"):
        K = _skew(axis)
        T[:3, :3] = np.eye(3) + math.sin(value) * K + (1 - math.cos(value)) * K @ K
    return T


def _shape(link, kind, params, frame, T, radius, vertices=None, faces=None) -> LinkShape:
    """A :class:`LinkShape` (built by keyword: it has eight fields)."""
    return LinkShape(
        link=link,
        kind=kind,
        params=params,
        frame=frame,
        T_frame_shape=T,
        radius=radius,
        vertices=vertices,
        faces=faces,
    )
