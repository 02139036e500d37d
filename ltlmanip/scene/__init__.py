"""Scenes: frozen data (``_model``), the TOML loader (``_load``), starter scenes (``_starter``).

A lazy face (:mod:`ltlmanip._lazy`): the starter scenes and the generators behind them are
imported at their first use (``new-scene``), not by every command that loads a scene.
"""

from typing import TYPE_CHECKING

from ltlmanip._lazy import lazy_face
from ltlmanip.scene._load import load_scene, parse_scene
from ltlmanip.scene._model import (
    DEFAULT_ACCELERATION,
    SOLE_ROBOT,
    Box,
    Cylinder,
    Geometry,
    Grasp,
    Location,
    LocationGraph,
    Mesh,
    Obstacle,
    PlannerSettings,
    RobotSpec,
    Scene,
    SceneObject,
    Sphere,
)

if TYPE_CHECKING:
    from ltlmanip.scene._starter import StarterRobot, bundled_robot, starter_scene, starter_spec

__getattr__, __dir__ = lazy_face(
    __name__, {"_starter": ("StarterRobot", "bundled_robot", "starter_scene", "starter_spec")}
)

__all__ = [
    "DEFAULT_ACCELERATION",
    "SOLE_ROBOT",
    "Box",
    "Cylinder",
    "Geometry",
    "Grasp",
    "Location",
    "LocationGraph",
    "Mesh",
    "Obstacle",
    "PlannerSettings",
    "RobotSpec",
    "Scene",
    "SceneObject",
    "Sphere",
    "StarterRobot",
    "bundled_robot",
    "load_scene",
    "parse_scene",
    "starter_scene",
    "starter_spec",
]
