"""The robot as the viewer needs it: a yourdfpy model, full joint vectors and FK.

Loading is done once per view; the viewer is not a hot path, so forward
kinematics goes through yourdfpy directly.
"""

from __future__ import annotations

import numpy as np
import yourdfpy

from ltlmanip.errors import RobotError, UnknownNameError
from ltlmanip.robot import resolve_mesh
from ltlmanip.scene import RobotSpec


class ViewRobot:
    """A URDF loaded with its visual meshes, driven by planning configurations."""

    def __init__(self, spec: RobotSpec):
        self.spec = spec
        self.urdf = _load(spec)
        names = tuple(self.urdf.actuated_joint_names)
        self.actuated: tuple[str, ...] = names
        """Actuated (non-mimic, movable) joints of the URDF, in yourdfpy's order."""
        missing = [j for j in spec.joints if j not in names]
        if missing:
            raise UnknownNameError("joint", missing[0], names, where=str(spec.urdf))
        if spec.ee_link not in self.urdf.link_map:
            raise UnknownNameError("link", spec.ee_link, self.urdf.link_map, where=str(spec.urdf))
        self._column = {name: i for i, name in enumerate(names)}
        self._base = _full_config(self.urdf, spec)

    def full_config(self, config) -> np.ndarray:
        """Actuated-joint vector for a planning configuration. Shape: (n_actuated,)."""
        full = self._base.copy()
        for name, value in zip(self.spec.joints, config, strict=True):
            full[self._column[name]] = value
        return full

    def T_world_ee(self, config) -> np.ndarray:
        """World pose of the end-effector link at ``config``. Shape: (4, 4)."""
        self.urdf.update_cfg(self.full_config(config))
        return self.T_world_ee_current()

    def T_world_ee_current(self) -> np.ndarray:
        """:meth:`T_world_ee` at the configuration the URDF was last updated to (no FK)."""
        T_base_ee = self.urdf.get_transform(self.spec.ee_link, self.urdf.base_link)
        return self.spec.base.matrix() @ T_base_ee


def _load(spec: RobotSpec) -> yourdfpy.URDF:
    """The URDF with its visual meshes, found by the planner's resolver (same errors)."""
    meshes = _visual_meshes(spec)
    try:
        return yourdfpy.URDF.load(
            str(spec.urdf),
            build_scene_graph=True,
            load_meshes=True,
            build_collision_scene_graph=False,
            load_collision_meshes=False,
            filename_handler=lambda fname: meshes.get(fname, fname),
        )
    except Exception as err:  # yourdfpy raises many kinds on a bad URDF
        raise RobotError(f"{spec.urdf}: cannot parse URDF: {err}") from None


def _visual_meshes(spec: RobotSpec) -> dict[str, str]:
    """URDF mesh filename -> file, for every visual mesh; RobotError if one is missing."""
    if not spec.urdf.is_file():
        raise RobotError(f"{spec.urdf}: URDF file not found")
    try:
        bare = yourdfpy.URDF.load(
            str(spec.urdf), build_scene_graph=False, load_meshes=False, load_collision_meshes=False
        )
    except Exception as err:  # yourdfpy/lxml raise many kinds
        raise RobotError(f"{spec.urdf}: cannot parse URDF: {err}") from None
    found = {}
    for name, link in bare.link_map.items():
        for visual in link.visuals:
            mesh = visual.geometry.mesh if visual.geometry is not None else None
            if mesh is not None:
                path = resolve_mesh(
                    mesh.filename, urdf=spec.urdf, link=name, package_dirs=spec.package_dirs
                )
                found[mesh.filename] = str(path)
    return found


def _full_config(urdf: yourdfpy.URDF, spec: RobotSpec) -> np.ndarray:
    """Default actuated vector: fixed_joints values, else 0 clamped into the limits."""
    values = []
    for name, joint in zip(urdf.actuated_joint_names, urdf.actuated_joints, strict=True):
        if name in spec.fixed_joints:
            values.append(float(spec.fixed_joints[name]))
            continue
        value = 0.0
        if joint.limit is not None and joint.limit.lower is not None:
            value = max(value, float(joint.limit.lower))
        if joint.limit is not None and joint.limit.upper is not None:
            value = min(value, float(joint.limit.upper))
        values.append(value)
    return np.array(values, dtype=float)
