"""Scenes: frozen data (``_model``) and the TOML loader (``_load``)."""

from ltlmanip.scene._load import load_scene, parse_scene
from ltlmanip.scene._model import (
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

__all__ = [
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
    "load_scene",
    "parse_scene",
]
