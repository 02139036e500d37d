"""``ltlmanip new-scene``: starter scenes that ``check`` accepts and ``plan`` solves."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import pytest
from click.testing import CliRunner

from ltlmanip.cli.main import cli
from ltlmanip.errors import EXIT_BAD_INPUT, EXIT_OK
from ltlmanip.robot import bundled_urdf


def new_scene(*args: str):
    return CliRunner().invoke(cli, ["new-scene", *args])


@pytest.mark.parametrize("robot", ["panda", "panda_rail"])
@pytest.mark.parametrize(("locations", "objects"), [(2, 1), (4, 2), (7, 3), (12, 5)])
def test_starter_scenes_pass_check(tmp_path, robot, locations, objects):
    scene = tmp_path / "mine" / "start.toml"
    made = new_scene(str(scene), "--robot", robot, "--locations", str(locations),
                     "--objects", str(objects))  # fmt: skip
    assert made.exit_code == EXIT_OK, made.output
    assert (tmp_path / "mine" / "robots" / f"{robot}.urdf").read_text() == (
        bundled_urdf(robot).read_text()
    )
    text = scene.read_text()
    assert text.startswith("# start: a starter scene") and text.count("\n# ") >= 5
    checked = CliRunner().invoke(cli, ["check", str(scene), str(scene.with_suffix(".ltl"))])
    assert checked.exit_code == EXIT_OK, checked.output
    assert f"locations ({locations})" in checked.output
    assert f"objects ({objects})" in checked.output
    assert "spec " in checked.output and "F item1@goal" in checked.output


def _plan(scene) -> dict:
    out = scene.parent / "plan.json"
    proc = subprocess.run(
        [sys.executable, "-m", "ltlmanip", "plan", str(scene), str(scene.with_suffix(".ltl")),
         "-o", str(out), "-q"],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert proc.returncode == EXIT_OK, proc.stderr
    return json.loads(out.read_text())


@pytest.mark.slow
@pytest.mark.parametrize(
    ("robot", "locations", "objects"), [("panda", 3, 1), ("panda", 12, 5), ("panda_rail", 6, 2)]
)
def test_plan_solves_starter_scenes(tmp_path, robot, locations, objects):
    scene = tmp_path / "s.toml"
    made = new_scene(str(scene), "--robot", robot, "--locations", str(locations),
                     "--objects", str(objects))  # fmt: skip
    assert made.exit_code == EXIT_OK, made.output
    plan = _plan(scene)  # validated by plan itself (exit 0 only if its independent check passes)
    assert plan["status"] == "complete"
    assert [a["kind"] for a in plan["actions"]][-1] == "place"


@pytest.mark.slow
def test_own_urdf_is_referenced_and_its_arm_guessed(tmp_path):
    (tmp_path / "arm").mkdir()
    urdf = tmp_path / "arm" / "myarm.urdf"
    shutil.copy(bundled_urdf("panda"), urdf)
    scene = tmp_path / "work" / "s.toml"
    made = new_scene(str(scene), "--robot", str(urdf), "--locations", "3", "--objects", "1")
    assert made.exit_code == EXIT_OK, made.output
    text = scene.read_text()
    assert 'urdf = "../arm/myarm.urdf"' in text and 'ee_link = "panda_tcp"' in text
    assert "Guessed from the URDF" in text and not (tmp_path / "work" / "robots").exists()
    assert _plan(scene)["status"] == "complete"


def test_refuses_to_overwrite(tmp_path):
    scene = tmp_path / "s.toml"
    assert new_scene(str(scene)).exit_code == EXIT_OK
    scene.write_text("# mine\n")
    again = new_scene(str(scene), "--objects", "1")
    assert again.exit_code == EXIT_BAD_INPUT
    assert f"{scene} exists; pass --force" in again.output
    assert scene.read_text() == "# mine\n"
    forced = new_scene(str(scene), "--force")
    assert forced.exit_code == EXIT_OK and scene.read_text().startswith("# s: a starter")
    # a second scene in the same folder shares the identical robot copy
    assert new_scene(str(tmp_path / "t.toml")).exit_code == EXIT_OK
    # but an edited robot file is never replaced, and nothing is written
    (tmp_path / "robots" / "panda.urdf").write_text("<robot name='edited'/>")
    edited = new_scene(str(tmp_path / "u.toml"))
    assert edited.exit_code == EXIT_BAD_INPUT and "panda.urdf exists" in edited.output
    assert not (tmp_path / "u.toml").exists() and not (tmp_path / "u.ltl").exists()


def test_refuses_when_only_the_spec_exists(tmp_path):
    (tmp_path / "s.ltl").write_text("F a@b\n")
    result = new_scene(str(tmp_path / "s.toml"))
    assert result.exit_code == EXIT_BAD_INPUT and "s.ltl exists" in result.output
    assert not (tmp_path / "s.toml").exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--locations", "1"], "--locations must be 2 to 12, got 1"),
        (["--locations", "13"], "--locations must be 2 to 12, got 13"),
        (["--objects", "0"], "--objects must be 1 to 3"),
        (["--objects", "4"], "--objects must be 1 to 3 (fewer than the 4 locations"),
        (["--robot", "pnada"], "neither a bundled robot (panda, panda_rail) nor a URDF file"),
        (["--robot", "nope.urdf"], "nope.urdf: URDF file not found"),
        (["--robots", "0"], "--robots must be 1 to 2, got 0"),
        (["--robots", "3"], "--robots must be 1 to 2, got 3"),
        (
            ["--robots", "2", "--locations", "2"],
            "--locations must be 3 to 12 (with two arms: the left end, the middle and the "
            "right end), got 2",
        ),
        (
            ["--robots", "2", "--robot", "panda_rail"],
            "--robots 2 puts the arms side by side at one table: use --robot panda",
        ),
    ],
)
def test_bad_options_are_explained(tmp_path, args, message):
    result = new_scene(str(tmp_path / "s.toml"), *args)
    assert result.exit_code == EXIT_BAD_INPUT
    assert message in result.output and "Traceback" not in result.output
    assert list(tmp_path.iterdir()) == []


def test_the_scene_file_must_be_toml(tmp_path):
    result = new_scene(str(tmp_path / "scene.yaml"))
    assert result.exit_code == EXIT_BAD_INPUT and "must end in .toml" in result.output


@pytest.mark.parametrize(("locations", "objects"), [(3, 1), (7, 3), (12, 5)])
def test_two_arm_starter_scenes_pass_check_and_each_arm_has_its_end(tmp_path, locations, objects):
    from ltlmanip.scene._starter_two_arms import zone_sizes

    scene = tmp_path / "two.toml"
    made = new_scene(str(scene), "--robots", "2", "--locations", str(locations),
                     "--objects", str(objects))  # fmt: skip
    assert made.exit_code == EXIT_OK, made.output
    assert scene.read_text().splitlines().count("[[robots]]") == 2
    checked = CliRunner().invoke(cli, ["check", str(scene), str(scene.with_suffix(".ltl"))])
    assert checked.exit_code == EXIT_OK, checked.output
    assert checked.stderr == ""
    out = checked.stdout.splitlines()
    assert f"locations ({locations}):" in out and "robots (2):" in out
    rows = out[out.index("  location  left  right  who") + 1 :][:locations]
    who = [row.split(maxsplit=3)[3] for row in rows]
    left, middle, right = zone_sizes(locations)
    assert who == ["left only"] * left + ["both"] * middle + ["right only"] * right
    assert scene.with_suffix(".ltl").read_text().endswith("F item1@goal\n")
    assert f"objects ({objects}): item1@L1" in checked.stdout
    goals = [line.split()[0] for line in out if line.startswith("  L") and "labels: goal" in line]
    assert goals == [f"L{locations}"]
