"""``ltlmanip check SCENE [SPEC]``."""

from __future__ import annotations

import re
from pathlib import Path

from click.testing import CliRunner

from ltlmanip.cli.main import cli
from ltlmanip.errors import EXIT_BAD_INPUT

ROOT = Path(__file__).resolve().parent.parent


def test_scene_summary():
    result = CliRunner().invoke(cli, ["check", str(ROOT / "scenes" / "serving.toml")])
    assert result.exit_code == 0, result.output
    out = result.output
    assert "objects (3): can@T4, snack@T5, tipjar@T6" in out
    assert "T3       labels: trash" in out
    assert "robot starts at I" in out
    assert "reachable manip abstraction: about 2,730 nodes" in out  # 13 * P(7, 3)
    assert "reachable naive abstraction: about 1,261 nodes" in out  # 6 * P(7, 3) + 1
    assert "|Aφ|" not in out


def test_with_spec_prints_the_dfa_size():
    args = ["check", str(ROOT / "scenes" / "bar_k4.toml"), str(ROOT / "specs" / "bar_phi3_k4.ltl")]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 0, result.output
    assert "|Aφ| = 16 DFA states" in result.output


def test_bad_scene_is_exit_2_with_key_path(tmp_path):
    text = (
        (ROOT / "scenes" / "serving.toml").read_text().replace('initial = "T4"', 'initial = "T44"')
    )
    text = text.replace('"robots/panda.urdf"', f'"{ROOT / "scenes" / "robots" / "panda.urdf"}"')
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    result = CliRunner().invoke(cli, ["check", str(bad)])
    assert result.exit_code == EXIT_BAD_INPUT
    assert "objects[0].initial: unknown location 'T44'" in result.output
    assert "Traceback" not in result.output


def test_spec_with_unknown_label(tmp_path):
    spec = tmp_path / "s.ltl"
    spec.write_text("F can@trsh\n")
    result = CliRunner().invoke(cli, ["check", str(ROOT / "scenes" / "serving.toml"), str(spec)])
    assert result.exit_code == EXIT_BAD_INPUT and "trash" in result.output


SERVING = ROOT / "scenes" / "serving.toml"
PANDA = ROOT / "scenes" / "robots" / "panda.urdf"


def _serving(tmp_path: Path, *, urdf: Path = PANDA, edit=lambda text: text) -> Path:
    """serving.toml in ``tmp_path`` with its URDF at ``urdf``, after ``edit`` of its text."""
    text = SERVING.read_text().replace('"robots/panda.urdf"', f'"{urdf}"')
    path = tmp_path / "scene.toml"
    path.write_text(edit(text))
    return path


def _without_obstacle(name: str):
    def edit(text: str) -> str:
        head, *blocks = text.split("[[obstacles]]")
        kept = [b for b in blocks if f'name = "{name}"' not in b]
        assert len(kept) == len(blocks) - 1, f"no obstacle {name!r}"
        return "[[obstacles]]".join([head, *kept])

    return edit


def test_the_robot_is_loaded_and_a_bundled_scene_has_no_warning():
    result = CliRunner().invoke(cli, ["check", str(SERVING)])
    assert result.exit_code == 0, result.output
    assert "robot model panda: 17 collision shapes (0 meshes) on 11 links" in result.stdout
    assert "start within the joint limits and collision-free" in result.stdout
    assert "  acceleration limits: 15, 7.5, 10, 12.5, 15, 20, 20 (rad/s² or m/s²)" in result.stdout
    assert result.stderr == ""


def test_an_object_as_wide_as_the_open_gripper_is_a_warning(tmp_path):
    # the open Panda hand's finger pads are 80 mm apart: a tip jar of radius 40 mm fills it
    scene = _serving(tmp_path, edit=lambda t: t.replace("radius = 0.035", "radius = 0.04"))
    result = CliRunner().invoke(cli, ["check", str(scene)])
    assert result.exit_code == 0, result.output
    assert result.stderr.splitlines() == [
        "warning: object 'tipjar', grasp 'grasp': the open gripper's panda_leftfinger touches "
        "it (keep 3 mm): the object is as wide as the open gripper, so in the physics replay "
        "the fingers press on it and carry it off; make it narrower or open the gripper wider"
    ]
    assert "reachable manip abstraction" in result.stdout  # the summary is all there


def test_a_gap_under_the_clearance_is_a_warning_with_its_size(tmp_path):
    scene = _serving(tmp_path, edit=lambda t: t.replace("radius = 0.035", "radius = 0.0385"))
    result = CliRunner().invoke(cli, ["check", str(scene)])
    assert result.exit_code == 0, result.output
    (line,) = result.stderr.splitlines()
    # the two fingers are equally near, to rounding
    assert re.search(
        r"grasp 'grasp': the open gripper's panda_(left|right)finger is only 1.5 mm", line
    )


def test_objects_resting_on_nothing_are_warnings(tmp_path):
    scene = _serving(tmp_path, edit=_without_obstacle("table"))
    result = CliRunner().invoke(cli, ["check", str(scene)])
    assert result.exit_code == 0, result.output
    warned = result.stderr.splitlines()
    for obj, loc in [("can", "T4"), ("snack", "T5"), ("tipjar", "T6")]:
        assert (
            f"warning: object {obj!r} at {loc!r} rests on nothing: no obstacle is within 2 mm "
            "of it there, so in the physics replay it falls; put a table or another obstacle "
            "under it"
        ) in warned
    for loc in ["T1", "T2", "T3"]:
        assert any(line.startswith(f"warning: location {loc!r} is on nothing") for line in warned)
    assert len(warned) == 6, warned


def test_a_robot_error_plan_would_raise_is_exit_2(tmp_path):
    scene = _serving(tmp_path, edit=lambda t: t.replace("start = [0, ", "start = [9, "))
    result = CliRunner().invoke(cli, ["check", str(scene)])
    assert result.exit_code == EXIT_BAD_INPUT, result.output
    assert "robot.start: panda_joint1 = 9.0 is outside its limits" in result.stderr


def test_a_urdf_that_is_not_utf8_is_exit_2_in_check_and_plan(tmp_path):
    urdf = tmp_path / "panda.urdf"
    urdf.write_bytes(PANDA.read_bytes().replace(b'name="panda"', b'name="p\xe9nda"', 1))
    scene = _serving(tmp_path, urdf=urdf)
    spec = ROOT / "specs" / "serving_phi4.ltl"
    line = PANDA.read_bytes().split(b'name="panda"', 1)[0].count(b"\n") + 1
    message = f"error: {urdf}: not a URDF: byte 0xe9 on line {line} (offset "
    out = tmp_path / "plan.json"
    for args in (["check", str(scene)], ["plan", str(scene), str(spec), "-o", str(out)]):
        result = CliRunner().invoke(cli, args)
        assert result.exit_code == EXIT_BAD_INPUT, result.output
        assert message in result.stderr and "is not UTF-8 text" in result.stderr, result.stderr
        assert "internal error" not in result.output
    assert not out.exists()


STICK = """<?xml version="1.0"?>
<robot name="stick">
  <link name="base"/>
  <link name="arm"><collision><origin xyz="0 0 0.5"/>
    <geometry><box size="0.02 0.02 0.1"/></geometry></collision></link>
  <link name="tcp"/>
  <joint name="elbow" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="tip" type="fixed"><parent link="arm"/><child link="tcp"/>
    <origin xyz="0 0 0.6"/></joint>
</robot>
"""


def test_a_joint_without_an_acceleration_limit_is_exit_2_as_in_plan(tmp_path):
    urdf = tmp_path / "stick.urdf"
    urdf.write_text(STICK)

    def stick(text: str) -> str:
        robot = text[text.index("[robot]") : text.index("[planner]")]
        new = f'[robot]\nurdf = "{urdf}"\nee_link = "tcp"\njoints = ["elbow"]\nstart = [0]\n\n'
        return text.replace(robot, new)

    result = CliRunner().invoke(cli, ["check", str(_serving(tmp_path, edit=stick))])
    assert result.exit_code == EXIT_BAD_INPUT, result.output
    assert (
        "robot.acceleration_limits: not given, and there is no default for joint(s) elbow"
        in result.stderr
    )


SERVING_TWO_ARMS = ROOT / "scenes" / "serving_two_arms.toml"


def test_a_two_arm_scene_lists_each_robot_and_who_reaches_each_location():
    result = CliRunner().invoke(cli, ["check", str(SERVING_TWO_ARMS)])
    assert result.exit_code == 0, result.output
    out = result.stdout.splitlines()
    assert "robots (2):" in out
    assert any(line.startswith("  left: panda.urdf, ee panda_tcp, 7 joints") for line in out)
    assert any(line.endswith("base at (0, -0.4, 0), starts at IR") for line in out)
    assert "location graph: areas IL, IR, 14 edges, left starts at IL, right at IR" in out
    for name in ("left", "right"):
        assert f"robot {name}: model panda: 17 collision shapes (0 meshes) on 11 links; " in (
            result.stdout
        )
    table = out[out.index("  location  left  right  who") :]
    assert table[1:3] == [
        "  T1        all   -      left only",
        "  T2        all   -      left only",
    ]
    assert table[3:9] == [f"  T{i}        all   all    both" for i in range(3, 9)]
    assert result.stderr == ""


def test_a_robot_error_names_the_robots_entry(tmp_path):
    text = SERVING_TWO_ARMS.read_text().replace('"robots/panda.urdf"', f'"{PANDA}"')
    head, right = text.split('name = "right"')
    scene = tmp_path / "two.toml"
    scene.write_text(head + 'name = "right"' + right.replace("start = [0, ", "start = [9, ", 1))
    result = CliRunner().invoke(cli, ["check", str(scene)])
    assert result.exit_code == EXIT_BAD_INPUT, result.output
    assert f"{scene.resolve()}: robots[1] (right): start: panda_joint1 = 9.0 is outside" in (
        result.stderr
    )


def test_two_arms_starting_in_collision_are_exit_2(tmp_path):
    text = SERVING_TWO_ARMS.read_text().replace('"robots/panda.urdf"', f'"{PANDA}"')
    scene = tmp_path / "two.toml"
    scene.write_text(text.replace("xyz = [0.0, -0.4, 0.0]", "xyz = [0.0, 0.1, 0.0]"))
    result = CliRunner().invoke(cli, ["check", str(scene)])
    assert result.exit_code == EXIT_BAD_INPUT, result.output
    assert f"{scene.resolve()}: robots 'left' and 'right' start in collision: left/" in (
        result.stderr
    )
    assert "come within 5 mm ([planner] clearance)" in result.stderr


def test_robot_and_robots_together_are_exit_2(tmp_path):
    robot = SERVING.read_text().split("[robot]", 1)[1].split("[planner]", 1)[0]
    text = _serving(tmp_path).read_text() + f'\n[[robots]]\nname = "extra"{robot}'
    (tmp_path / "scene.toml").write_text(text)
    result = CliRunner().invoke(cli, ["check", str(tmp_path / "scene.toml")])
    assert result.exit_code == EXIT_BAD_INPUT, result.output
    assert "robots: give either [robot] (one robot) or [[robots]] entries" in result.stderr
    assert "Traceback" not in result.output


def test_one_robots_entry_is_shown_by_name_with_its_start_area(tmp_path):
    text = SERVING_TWO_ARMS.read_text().replace('"robots/panda.urdf"', f'"{PANDA}"')
    head, _ = text.split('[[robots]]\nname = "right"')
    rest = text[text.index("[planner]") :]
    scene = tmp_path / "one.toml"
    scene.write_text(head.replace('name = "left"', 'name = "robot"') + rest)
    result = CliRunner().invoke(cli, ["check", str(scene)])
    assert result.exit_code == 0, result.output
    assert "robots (1):" in result.stdout and "robot starts at IL" in result.stdout
    assert "  T1        all    robot" in result.stdout.splitlines()


def test_the_reach_table_names_the_objects_a_robot_reaches_where_not_all():
    from ltlmanip.cli._check_robots import reach_table
    from ltlmanip.scene import load_scene

    scene = load_scene(SERVING_TWO_ARMS, check_files=False)
    every = frozenset({"can", "snack", "tipjar"})
    reached = {
        "left": {loc.name: every for loc in scene.locations} | {"T8": frozenset()},
        "right": {loc.name: frozenset() for loc in scene.locations} | {"T3": frozenset({"can"})},
    }
    lines = reach_table(scene, reached)
    assert lines[1] == "  location  left  right  who"
    assert lines[2:5] == [
        "  T1        all   -      left only",
        "  T2        all   -      left only",
        "  T3        all   can    both",
    ]
    assert lines[-1] == "  T8        -     -      no robot"
