"""The bundled robots ship inside the package (a wheel install has them) and match scenes/."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from ltlmanip.errors import RobotError
from ltlmanip.robot import BUNDLED_ROBOTS, bundled_urdf, urdf_outline

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize("name", BUNDLED_ROBOTS)
def test_package_copy_and_scenes_copy_are_identical(name):
    packaged = bundled_urdf(name)
    assert packaged.parent == ROOT / "ltlmanip" / "robots"
    assert (ROOT / "scenes" / "robots" / f"{name}.urdf").read_bytes() == packaged.read_bytes()


def test_the_robots_are_package_data():
    data = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    assert "robots/*.urdf" in data["package-data"]["ltlmanip"]


def test_unknown_bundled_robot_lists_the_choices():
    with pytest.raises(
        RobotError, match="unknown bundled robot 'pr2'; choose from panda, panda_rail"
    ):
        bundled_urdf("pr2")


def test_outline_guesses_the_arm_of_the_rail_robot():
    outline = urdf_outline(bundled_urdf("panda_rail"))
    assert outline.joints == ("rail_joint", *(f"panda_joint{i}" for i in range(1, 8)))
    assert outline.ee_link == "panda_tcp" and len(outline.start) == 8
    assert outline.start[0] == 0.0  # the middle of the rail
