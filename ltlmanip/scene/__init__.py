"""Scenes: frozen data (``_model``), the TOML loader (``_load``), starter scenes (``_starter``)."""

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
from ltlmanip.scene._starter import StarterRobot, bundled_robot, starter_scene, starter_spec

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
