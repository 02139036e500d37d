"""The robots shipped with ltlmanip (package data, so a wheel install has them too).

``ltlmanip/robots/*.urdf`` are the canonical files; ``scenes/robots/`` in the
repository holds identical copies for the bundled scenes
(``tests/test_robot_bundled.py`` keeps them in sync).
"""

from __future__ import annotations

from pathlib import Path

from ltlmanip.errors import RobotError

BUNDLED_ROBOTS = ("panda", "panda_rail")
"""Names of the bundled robots: ``<name>.urdf`` under ``ltlmanip/robots/``."""


def bundled_urdf(name: str) -> Path:
    """Path of a bundled robot's URDF (primitive geometry only, no meshes)."""
    if name not in BUNDLED_ROBOTS:
        raise RobotError(f"unknown bundled robot {name!r}; choose from {', '.join(BUNDLED_ROBOTS)}")
    from importlib import resources  # here: it imports tempfile, which most runs never use

    path = Path(str(resources.files("ltlmanip") / "robots" / f"{name}.urdf"))
    if not path.is_file():  # a broken install, not a user mistake
        raise FileNotFoundError(f"bundled robot file missing from the installation: {path}")
    return path
