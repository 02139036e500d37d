"""``[robot]`` and ``[[robots]]``: several named robots, each with its own start area."""

from __future__ import annotations

from pathlib import Path

import pytest

from ltlmanip.errors import SceneError, UnknownNameError
from ltlmanip.scene import SOLE_ROBOT, load_scene

BASE = """
name = "two"

[[locations]]
name = "T1"
pose = { xyz = [0.5, 0.3, 0.06] }

[[locations]]
name = "T2"
pose = { xyz = [0.5, -0.3, 0.06] }

[[objects]]
name = "can"
geometry = { type = "cylinder", radius = 0.03, length = 0.12 }
initial = "T1"

[graph]
areas = ["IL", "IR"]
edges = [["IL", "T1"], ["IL", "T2"], ["IR", "T2"]]
"""

ARM = 'urdf = "x.urdf"\nee_link = "tcp"\njoints = ["panda_joint1", "panda_joint2"]\n'


def robots(*entries: str) -> str:
    return "".join(f"\n[[robots]]\n{entry}{ARM}" for entry in entries)


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "scene.toml"
    path.write_text(text)
    return path


def load(tmp_path: Path, text: str):
    return load_scene(write(tmp_path, text), check_files=False)


def test_two_named_robots_with_their_own_start_areas(tmp_path):
    text = BASE + robots(
        'name = "left"\nstart_area = "IL"\nbase = { xyz = [0, 0.4, 0] }\n',
        'name = "right"\nstart_area = "IR"\napproach = 0.1\nvelocity_scale = 0.8\n',
    )
    scene = load(tmp_path, text)
    assert scene.robot_names == ("left", "right")
    assert scene.robot is scene.robots[0]
    left, right = scene.robots
    assert left.base.xyz == (0.0, 0.4, 0.0) and right.approach == 0.1
    assert right.velocity_scale == 0.8 and right.joint_accelerations() == (15.0, 7.5)
    assert scene.start_area_of(left) == "IL" and scene.start_area_of(right) == "IR"
    assert scene.robot_named("right") is right


def test_start_area_defaults_to_the_graph_start_and_may_be_a_location(tmp_path):
    text = BASE.replace('areas = ["IL", "IR"]', 'areas = ["IL", "IR"]\nstart = "IR"')
    scene = load(tmp_path, text + robots('name = "a"\n', 'name = "b"\nstart_area = "T2"\n'))
    a, b = scene.robots
    assert a.start_area is None and scene.start_area_of(a) == "IR"
    assert scene.start_area_of(b) == "T2"


def test_one_robot_section_is_the_sole_robot(tmp_path):
    scene = load(tmp_path, BASE + "\n[robot]\n" + ARM)
    assert scene.robot_names == (SOLE_ROBOT,) and scene.robots == (scene.robot,)
    assert scene.start_area_of(scene.robot) == "IL"


def test_a_task_only_scene_has_no_robots(tmp_path):
    scene = load(tmp_path, BASE)
    assert scene.robot is None and scene.robots == ()


def test_the_urdf_of_each_robot_is_resolved_and_checked(tmp_path):
    (tmp_path / "x.urdf").write_text("<robot/>")
    text = BASE + robots('name = "a"\n') + '\n[[robots]]\nname = "b"\n'
    text += ARM.replace("x.urdf", "y.urdf")
    with pytest.raises(SceneError) as err:
        load_scene(write(tmp_path, text))
    assert f"robots[1].urdf: file not found: {tmp_path.resolve() / 'y.urdf'}" in str(err.value)


BAD = [
    # (what, scene text, key path, words of the message)
    (
        "both sections",
        BASE + "\n[robot]\n" + ARM + robots('name = "a"\n'),
        "robots",
        "give either [robot] (one robot) or [[robots]] entries (several robots), not both",
    ),
    ("empty list", "robots = []\n" + BASE, "robots", "must list at least one robot"),
    (
        "a table, not a list",
        BASE + "\n[robots]\n" + ARM,
        "robots",
        "must be an array of tables ([[robots]]), got a table",
    ),
    ("no name", BASE + robots(""), "robots[0]", "missing key 'name'"),
    ("empty name", BASE + robots('name = ""\n'), "robots[0].name", "must be a non-empty string"),
    ("number name", BASE + robots("name = 3\n"), "robots[0].name", "letters, digits, _ or -"),
    (
        "name with a space",
        BASE + robots('name = "left arm"\n'),
        "robots[0].name",
        "robot name 'left arm' must be letters, digits, _ or -",
    ),
    (
        "duplicate name",
        BASE + robots('name = "left"\n', 'name = "left"\n'),
        "robots[1].name",
        "duplicate robot name 'left' (names must be unique)",
    ),
    (
        "unknown key",
        BASE + robots('name = "a"\nstart_aera = "IL"\n'),
        "robots[0].start_aera",
        "unknown key (did you mean 'start_area'?); allowed keys here:",
    ),
    (
        "start_area in [robot]",
        BASE + '\n[robot]\nstart_area = "IL"\n' + ARM,
        "robot.start_area",
        "unknown key",
    ),
    (
        "bad limits",
        BASE + robots('name = "a"\nacceleration_scale = 2\n'),
        "robots[0].acceleration_scale",
        "must be in (0, 1], got 2",
    ),
    (
        "start of the wrong length",
        BASE + robots('name = "a"\nstart = [0]\n'),
        "robots[0].start",
        "must be a list of 2 numbers",
    ),
]


@pytest.mark.parametrize(("what", "text", "key", "message"), BAD, ids=[c[0] for c in BAD])
def test_bad_robots_get_a_clear_error(tmp_path, what, text, key, message):
    path = write(tmp_path, text)
    with pytest.raises(SceneError) as err:
        load_scene(path, check_files=False)
    assert f"{path.resolve()}: {key}: " in str(err.value), str(err.value)
    assert message in str(err.value), str(err.value)


def test_start_area_must_be_a_graph_node(tmp_path):
    path = write(tmp_path, BASE + robots('name = "a"\n', 'name = "b"\nstart_area = "IRR"\n'))
    with pytest.raises(UnknownNameError) as err:
        load_scene(path, check_files=False)
    shown = str(err.value)
    assert f"{path.resolve()}: robots[1].start_area: unknown graph node 'IRR'" in shown
    assert "(did you mean 'IR'?); valid graph nodes: IL, IR, T1, T2" in shown


def test_start_area_must_be_a_non_empty_string(tmp_path):
    path = write(tmp_path, BASE + robots('name = "a"\nstart_area = 1\n'))
    with pytest.raises(SceneError, match=r"robots\[0\].start_area: must be a non-empty string"):
        load_scene(path, check_files=False)
