"""Draw a scene into a viser server and move it to a :class:`Moment`."""

from __future__ import annotations

import numpy as np
import trimesh
import viser
from viser.extras import ViserUrdf

from ltlmanip.errors import SceneError
from ltlmanip.geometry import Pose, pose_from_matrix
from ltlmanip.scene import Box, Cylinder, Geometry, Mesh, Scene, Sphere
from ltlmanip.view._robot import ViewRobot
from ltlmanip.view._timeline import Moment

LOCATION_COLOR = (40, 120, 220)
AREA_COLOR = (150, 150, 150)
REACH_HEIGHT = 0.9
"""Metres above the robot base the camera keeps in view (an arm's height)."""


CAMERA = (1.0, -0.6, 0.55)
"""Default direction from the workspace centre to the camera: in front of the robot."""


class SceneDrawing:
    """Handles of everything drawn for one scene; :meth:`show` poses the moving parts."""

    def __init__(self, server: viser.ViserServer, scene: Scene, *, camera=None):
        self.scene = scene
        self.server = server
        sc = server.scene
        sc.set_up_direction("+z")
        # Shadows cost a lot in software WebGL (headless browsers, VMs) and add little here.
        sc.configure_default_lights(enabled=True, cast_shadow=False)
        sc.add_grid("/ground", width=4.0, height=4.0, cell_size=0.1, plane="xy")
        for obs in scene.obstacles:
            _add_geometry(sc, f"/obstacles/{obs.name}", obs.geometry, obs.pose, obs.color)
        for loc in scene.locations:
            _add_location(sc, loc.name, loc.pose, loc.labels)
        for area, xyz in scene.graph.area_positions.items():
            sc.add_icosphere(f"/areas/{area}", radius=0.015, color=AREA_COLOR, position=xyz)
            sc.add_label(f"/areas/{area}/label", f"{area} (area)", position=(0, 0, 0.03))
        self.objects = {}
        for obj in scene.objects:
            frame = sc.add_frame(f"/objects/{obj.name}", show_axes=False)
            _add_geometry(sc, f"/objects/{obj.name}/shape", obj.geometry, Pose(), obj.color)
            sc.add_label(f"/objects/{obj.name}/label", obj.name, position=(0, 0, 0.06))
            self.objects[obj.name] = frame
        self.robots: list[tuple[ViewRobot, ViserUrdf]] = []
        """Each robot of the scene, in scene order, and its node (``/robot`` for one robot,
        ``/robots/NAME`` for several), at its base."""
        for spec in scene.robots:
            robot = ViewRobot(spec)
            node = "/robot" if len(scene.robots) == 1 else f"/robots/{spec.name}"
            sc.add_frame(node, show_axes=False, wxyz=spec.base.quat, position=spec.base.xyz)
            self.robots.append((robot, ViserUrdf(server, robot.urdf, root_node_name=node)))
        _aim_camera(server, scene, CAMERA if camera is None else camera)

    @property
    def robot(self) -> ViewRobot | None:
        """The first robot (the only one of a one-robot scene), or None."""
        return self.robots[0][0] if self.robots else None

    def show(self, moment: Moment) -> None:
        """Pose the robots and the objects as they are at ``moment``."""
        carried = {}  # held object -> (T_world_ee of its robot, grasp name)
        for (robot, urdf), config, held, grasp in zip(
            self.robots, moment.configs, moment.held_by, moment.grasps, strict=False
        ):
            # ViserUrdf updates robot.urdf (the same yourdfpy model): one FK per moment
            urdf.update_cfg(robot.full_config(config))
            if held is not None:
                carried[held] = (robot.T_world_ee_current(), grasp)
        resting = dict(moment.resting)
        for name, frame in self.objects.items():
            if name in carried:
                T_world_ee, grasp = carried[name]
                T_object_gripper = _held_grasp(self.scene.object(name), grasp).matrix()
                pose = pose_from_matrix(T_world_ee @ np.linalg.inv(T_object_gripper))
            elif name in resting:
                pose = self.scene.location(resting[name]).pose
            else:
                frame.visible = False
                continue
            frame.visible = True
            frame.position = pose.xyz
            frame.wxyz = pose.quat


def _held_grasp(obj, grasp: str | None):
    """``T_object_gripper`` of ``grasp`` (the first grasp if the name is unknown or None)."""
    try:
        return obj.grasp_named(grasp).pose
    except KeyError:
        return obj.grasp


def _add_geometry(sc, name: str, geometry: Geometry, pose: Pose, color) -> None:
    rgb = tuple(float(c) for c in color)
    common = {"color": rgb, "wxyz": pose.quat, "position": pose.xyz}
    if isinstance(geometry, Box):
        sc.add_box(name, dimensions=geometry.size, **common)
    elif isinstance(geometry, Cylinder):
        sc.add_cylinder(name, radius=geometry.radius, height=geometry.length, **common)
    elif isinstance(geometry, Sphere):
        sc.add_icosphere(name, radius=geometry.radius, **common)
    elif isinstance(geometry, Mesh):
        try:
            mesh = trimesh.load(geometry.path, force="mesh")
        except (OSError, ValueError) as err:
            raise SceneError(geometry.path, "", f"cannot read mesh: {err}") from None
        if not isinstance(mesh, trimesh.Trimesh):
            raise SceneError(geometry.path, "", "cannot read mesh: not a triangle mesh")
        mesh.apply_scale(geometry.scale)
        sc.add_mesh_simple(name, mesh.vertices, mesh.faces, **common)
    else:  # pragma: no cover - Geometry is a closed union
        raise TypeError(f"unknown geometry {geometry!r}")


def _add_location(sc, name: str, pose: Pose, labels: frozenset[str]) -> None:
    """A thin disc under the rest pose of an object, and the location's name and labels."""
    frame = f"/locations/{name}"
    sc.add_frame(frame, show_axes=False, position=pose.xyz)
    sc.add_cylinder(
        f"{frame}/marker", radius=0.045, height=0.004, color=LOCATION_COLOR, opacity=0.55
    )
    text = f"{name} [{', '.join(sorted(labels))}]" if labels else name
    sc.add_label(f"{frame}/label", text, position=(0, 0, -0.03), anchor="top-center")


def _aim_camera(server: viser.ViserServer, scene: Scene, direction) -> None:
    """Look at the middle of the workspace from in front of the robots, seeing all of it."""
    points = [loc.pose.xyz for loc in scene.locations]
    points += [obs.pose.xyz for obs in scene.obstacles]
    for robot in scene.robots:
        base = np.array(robot.base.xyz, dtype=float)
        points += [tuple(base), tuple(base + np.array([0.0, 0.0, REACH_HEIGHT]))]
    if not points:
        return
    pts = np.array(points, dtype=float)
    centre = (pts.min(axis=0) + pts.max(axis=0)) / 2
    radius = max(float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0))) / 2, 0.4)
    direction = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    server.initial_camera.look_at = tuple(centre)
    server.initial_camera.position = tuple(centre + 2.4 * radius * direction)
